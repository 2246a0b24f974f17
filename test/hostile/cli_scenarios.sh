#!/usr/bin/env bash
# Runs of penalty_mapper on a tiny simulated dataset, for cases_cli.cmake: what a run
# leaves in its output folder when it is signalled, repeated or finds a killed run's
# leftovers.  cli_scenarios.sh SCENARIO SIMULATE_FOREST PENALTY_MAPPER SCRATCH
# Prints what it checked; exits with penalty_mapper's status, or 3 when a check fails.
set -uo pipefail
scenario=$1 sim=$2 mapper=$3 dir=$4
fail() { echo "CHECK FAILED: $*"; exit 3; }
scans=12
# Long enough (~4 s of mapping on an idle machine) that the signal lands mid-run.
[ "$scenario" = sigterm ] || [ "$scenario" = sigint ] && scans=300
"$sim" --preset mini --max-scans "$scans" --out "$dir/ds" -q > /dev/null || fail "simulate_forest"
out=$dir/out
case $scenario in
  sigterm|sigint)
    sig=TERM; [ "$scenario" = sigint ] && sig=INT
    "$mapper" --dataset "$dir/ds" --out "$out" -q > "$dir/log" 2>&1 &
    pid=$!
    # Signal once the run has started writing (its temporary folder exists), not
    # after a fixed delay that a fast or a loaded machine would get wrong.
    for _ in $(seq 600); do
      [ -d "$out.tmp-$pid" ] && break
      sleep 0.05
    done
    sleep 0.5
    kill -s "$sig" "$pid"
    wait "$pid"; rc=$?
    cat "$dir/log"
    grep -q '^complete *no (interrupted at scan index' "$out/summary.txt" \
      || fail "$out/summary.txt is not marked interrupted"
    [ -f "$out/trajectory.tum" ] && [ -f "$out/scans.csv" ] || fail "outputs missing"
    ls -d "$out".tmp-* 2> /dev/null && fail "temporary folder left"
    echo "summary.txt: $(grep '^complete' "$out/summary.txt")"
    exit $rc ;;
  old_output)
    "$mapper" --dataset "$dir/ds" --out "$out" -q --max-scans 4 > /dev/null 2>&1 || fail "first run"
    [ -f "$out/map.pcd" ] || fail "first run wrote no map.pcd"
    "$mapper" --dataset "$dir/ds" --out "$out" -q --max-scans 2 --no-map > "$dir/log" 2>&1
    rc=$?
    [ -f "$out/map.pcd" ] && fail "the old map.pcd is left beside the new summary.txt"
    grep -q '^scans processed *2$' "$out/summary.txt" || fail "summary.txt is not the new run's"
    echo "old output folder $out replaced as a whole: no map.pcd, 2 scans"
    exit $rc ;;
  stale)
    mkdir -p "$out" "$out.tmp-2147483646"
    touch "$out/.map.pcd.tmp2147483646_7" "$out.tmp-2147483646/map.pcd"
    "$mapper" --dataset "$dir/ds" --out "$out" -q --max-scans 2 > "$dir/log" 2>&1
    rc=$?
    cat "$dir/log"
    [ -e "$out.tmp-2147483646" ] && fail "stale temporary folder kept"
    [ -e "$out/.map.pcd.tmp2147483646_7" ] && fail "stale temporary file kept"
    exit $rc ;;
  dataset_in_out)
    "$mapper" --dataset "$dir/ds" --out "$dir" -q --max-scans 2 2>&1
    rc=$?
    [ -d "$dir/ds" ] || fail "the dataset was deleted"
    exit $rc ;;
  *) fail "unknown scenario $scenario" ;;
esac
