#!/usr/bin/env bash
# Fuzzes every target of a fuzzing build for SECONDS each, on a copy of its committed
# corpus (the corpus in the source tree is left as it is). Fails on the first crash,
# leak, timeout or out-of-memory; the input that did it is kept in ARTIFACT_DIR.
#   run_fuzz.sh BUILD_DIR SECONDS [ARTIFACT_DIR]
set -euo pipefail
build=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
artifacts=${3:-$build/fuzz-artifacts}
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
found=0
for exe in "$build"/test/fuzz/fuzz_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  name=${name#fuzz_}
  found=$((found + 1))
  mkdir -p "$work/$name"
  cp -r "$here/corpus/$name/." "$work/$name/" 2>/dev/null || true
  echo "== fuzz_$name for ${seconds}s"
  if ! "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$name-" \
      "$work/$name" > "$work/$name.log" 2>&1; then
    tail -n 60 "$work/$name.log"
    echo "fuzz_$name FAILED; the input is in $artifacts" >&2
    exit 1
  fi
  grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" \
    "$work/$name.log" || true
done
if [ "$found" -eq 0 ]; then
  echo "no fuzz_* targets in $build/test/fuzz (configure with CXX=clang++)" >&2
  exit 1
fi
echo "all $found fuzz targets ran ${seconds}s without a crash"
