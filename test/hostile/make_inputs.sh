#!/usr/bin/env bash
# Writes the hostile-input suite's bad inputs into IN_DIR (once: a stamp file marks a
# complete set, holding the checksum of the makers so that a changed maker writes the
# set anew) and gives a case a fresh, empty SCRATCH_DIR.
#   make_inputs.sh IN_DIR SCRATCH_DIR SHARED_DATA_DIR
set -euo pipefail
in=$1
scratch=$2
shared=${3:-}
here=$(cd "$(dirname "$0")" && pwd)
# Both folders are deleted and written anew: refuse any but the suite's own in a build
# tree (IN_DIR = <build>/test/hostile/inputs, SCRATCH_DIR = <build>/test/hostile/out/<case>),
# so that a mistyped call cannot delete, say, the shared data.
root=$(dirname "$in")
if [ "$(basename "$in")" != inputs ] || [ ! -f "$root/CTestTestfile.cmake" ] \
  || [ "$(dirname "$scratch")" != "$root/out" ] || [ "$(basename "$scratch")" = out ]; then
  echo "make_inputs.sh: refusing to delete '$in' and '$scratch': not the hostile" \
    "suite's folders (<build>/test/hostile/inputs, <build>/test/hostile/out/<case>)" >&2
  exit 2
fi
rm -rf "$scratch"
mkdir -p "$scratch"
sum=$(cat "$here"/make_inputs_*.sh | cksum)
[ "$(cat "$in/.complete" 2>/dev/null)" = "$sum" ] && exit 0
# Several cases may start at once (ctest -j): one writer, the others wait for it.
mkdir -p "$(dirname "$in")"
exec 9> "$in.lock"
flock 9
[ "$(cat "$in/.complete" 2>/dev/null)" = "$sum" ] && exit 0
rm -rf "$in"
mkdir -p "$in"
for maker in "$here"/make_inputs_*.sh; do
  bash "$maker" "$in" "$shared"
done
printf '%s\n' "$sum" > "$in/.complete"
