#!/usr/bin/env bash
# Configures and builds everything (library, examples, tests, benchmarks) in ./build.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
jobs=${JOBS:-$(nproc)}
# /usr/bin/python3 for ament's templates in find_package(rosbag): a pyenv python3 on PATH breaks them.
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DPCL_PENALTY_ICP_BUILD_TESTS=ON -DPCL_PENALTY_ICP_BUILD_EXAMPLES=ON \
  -DPCL_PENALTY_ICP_BUILD_BENCHMARKS=ON "$@"
cmake --build "$build" -j "$jobs"
