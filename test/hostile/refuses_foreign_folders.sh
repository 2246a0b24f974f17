#!/usr/bin/env bash
# make_inputs.sh deletes its two folders: called with folders that are not the suite's
# own (here a stand-in for the shared data) it must refuse, exit 2 and delete nothing.
set -uo pipefail
make=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/data" "$tmp/scratch"
echo keep > "$tmp/data/scan.pcd"
echo keep > "$tmp/scratch/result.txt"
check() {
  bash "$make" "$@" 2> "$tmp/err"
  local rc=$?
  if [ $rc -ne 2 ] || ! grep -q "refusing to delete" "$tmp/err" \
    || [ ! -f "$tmp/data/scan.pcd" ] || [ ! -f "$tmp/scratch/result.txt" ]; then
    echo "FAIL: make_inputs.sh $* exited $rc: $(cat "$tmp/err")" >&2
    exit 1
  fi
}
check "$tmp/scratch" "$tmp/data" "$tmp/data"          # arguments swapped
check "$tmp/data" "$tmp/scratch"                      # not a build tree
mkdir -p "$tmp/build/inputs" && touch "$tmp/build/CTestTestfile.cmake"
check "$tmp/build/inputs" "$tmp/scratch"              # scratch outside <build>/out
check "$tmp/build/inputs" "$tmp/build/out"            # the whole out folder
echo "make_inputs.sh refused every foreign folder"
