#!/usr/bin/env bash
# bench_wait_policy: penalty_mapper's time per scan under each OpenMP wait policy, on
# an idle machine and beside CPU-bound processes, in one run (README, "Threads wait
# passively").
# Policies: libgomp's default (GOMP_SPINCOUNT=300000: idle threads spin ~0.3 M turns,
# then sleep) and PASSIVE (the programs' default: they sleep at once). Rounds alternate
# the policies. Datasets: the simulated `mini` (one scan in 4, penalty) and the shared
# KITTI-360 scans (baseline). Prints a table of medians and writes CSV.
#   bench_wait_policy.sh [--build DIR] [--rounds 2] [--load 2] [--csv bench_wait_policy.csv]
#                        [--work DIR]   (keeps the simulated dataset; default: a
#                                         temporary folder, deleted at the end)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build rounds=2 load=2 csv=bench_wait_policy.csv work=
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2 ;; --rounds) rounds=$2 ;; --load) load=$2 ;; --csv) csv=$2 ;;
    --work) work=$2 ;;
    *) echo "bench_wait_policy: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $rounds =~ ^[1-9][0-9]?$ ]] || { echo "bench_wait_policy: --rounds '$rounds' must be 1-99" >&2; exit 2; }
[[ $load =~ ^[0-9]$ ]] || { echo "bench_wait_policy: --load '$load' must be 0-9" >&2; exit 2; }
mapper=$build/examples/penalty_mapper sim=$build/examples/simulate_forest
[ -x "$mapper" ] && [ -x "$sim" ] || { echo "bench_wait_policy: no $mapper (build first)" >&2; exit 2; }
kitti=$here/../shared/data/kitti360_0000_3000-3029
own_work=0
[ -n "$work" ] || { work=$(mktemp -d); own_work=1; } # a temporary one goes at the end
mkdir -p "$work"
busy=()
cleanup() { [ ${#busy[@]} -eq 0 ] || kill "${busy[@]}" 2> /dev/null || true; }
trap 'cleanup; [ $own_work = 0 ] || rm -rf "$work"' EXIT
[ -d "$work/mini" ] || "$sim" --preset mini --every 4 --out "$work/mini" -q > /dev/null
median() { sed -n 's/^time per scan *median \([0-9.]*\) ms.*/\1/p' "$1/summary.txt"; }
run() { # policy dataset-name -> median ms
  local envs=(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u KMP_BLOCKTIME)
  [ "$1" = default ] && envs+=(GOMP_SPINCOUNT=300000) || envs+=(OMP_WAIT_POLICY=PASSIVE)
  local out=$work/out_$1_$2
  rm -rf "$out"
  if [ "$2" = mini ]; then
    "${envs[@]}" "$mapper" --dataset "$work/mini" --out "$out" -q > "$out.log" 2>&1
  else
    "${envs[@]}" "$mapper" --dataset "$kitti" --mode baseline --out "$out" -q \
      > "$out.log" 2>&1
  fi
  median "$out"
}
datasets=(mini)
[ -d "$kitti" ] && datasets+=(kitti360)
echo "condition,busy_processes,policy,dataset,round,median_ms" > "$csv.tmp"
for condition in idle loaded; do
  n=0
  if [ $condition = loaded ]; then
    n=$load
    [ "$load" -gt 0 ] || continue
    for _ in $(seq "$load"); do
      bash -c 'while :; do :; done' &
      busy+=($!)
    done
  fi
  for r in $(seq "$rounds"); do
    for policy in default passive; do
      for d in "${datasets[@]}"; do
        ms=$(run $policy "$d")
        echo "$condition,$n,$policy,$d,$r,$ms" >> "$csv.tmp"
      done
    done
  done
  cleanup; busy=()
done
mv "$csv.tmp" "$csv"
# Table: per condition and dataset, the median over rounds of each policy's median.
python3 - "$csv" << 'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
keys = sorted({(r["condition"], r["dataset"]) for r in rows}, key=lambda k: (k[0] != "idle", k[1]))
print(f"{'condition':<10}{'dataset':<10}{'default ms':>12}{'passive ms':>12}{'passive/default':>17}")
for c, d in keys:
    m = {p: statistics.median(float(r["median_ms"]) for r in rows
                               if (r["condition"], r["dataset"], r["policy"]) == (c, d, p))
         for p in ("default", "passive")}
    print(f"{c:<10}{d:<10}{m['default']:>12.1f}{m['passive']:>12.1f}{m['passive'] / m['default']:>17.2f}")
PY
echo "wrote $csv"
