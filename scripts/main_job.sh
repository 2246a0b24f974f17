#!/usr/bin/env bash
# The README's main-job command: install packages, build, then run the mapper on the
# built-in simulated `mini` forest (penalty configuration). Writes PCD maps, the
# trajectory and a report under ./out/mini (or $OUT). Extra arguments go to
# penalty_mapper (e.g. --mode baseline).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/install_deps.sh"
JOBS=${JOBS:-$(nproc)} bash "$here/scripts/build.sh"
out=${OUT:-$here/out/mini}
mkdir -p "$out"
# One simulated scan in 4 keeps the demo to a few minutes on 2 cores (--every 1 maps all).
"${BUILD_DIR:-$here/build}/examples/penalty_mapper" --out "$out" --every 4 "$@"
echo "main job done: open the map with  pcl_viewer $out/map.pcd"
