#!/usr/bin/env bash
# CI's second build: clang with AddressSanitizer and UndefinedBehaviorSanitizer (plus
# libFuzzer's coverage hooks, so the fuzz targets build in the same tree). Runs the
# unit tests without the long mapper suites, then each fuzz target for FUZZ_SECONDS
# (default 15; the long campaigns are in test/fuzz/CAMPAIGN.md) on a copy of its corpus. Needs the packages of install_deps.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${SANITIZE_BUILD_DIR:-$here/build-sanitize}
jobs=${JOBS:-$(nproc)}
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# Line tables only (-gline-tables-only, not -g): the sanitizers' stack traces keep their
# files and lines, and the build tree is a fraction of the size (disk is short on some CI
# machines).
dbg="-O2 -gline-tables-only -DNDEBUG"
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="$dbg" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$dbg" \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DPCL_PENALTY_ICP_BUILD_TESTS=ON \
  -DPCL_PENALTY_ICP_LONG_TESTS=OFF \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san"
cmake --build "$build" -j "$jobs"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The long mapper suites (minutes each even without sanitizers; not built here) and the
# install test run in the main build only; so do the two that simulate whole datasets
# (minutes each under the sanitizers) and the test that needs a huge allocation to
# throw std::bad_alloc (AddressSanitizer reports it as an error instead).
(cd "$build" && ctest --output-on-failure --timeout 900 \
  -E '^(install_and_consume|SimDataset\..*|OmpExceptions\.AbsurdNeighbourCountIsBadAllocNotTerminate)$')
if [ -f "$here/test/fuzz/run_fuzz.sh" ]; then
  bash "$here/test/fuzz/run_fuzz.sh" "$build" "${FUZZ_SECONDS:-15}"
fi
