#!/usr/bin/env bash
# scripts/plot-run (the main job's learning curve): a committed run's curve is a PNG; a folder
# that is not a run, or a run without evaluations, gets one line naming it and exit 1, and
# leaves no file behind.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run=$root/examples/results/benchmark/runs/sac__HalfCheetah-v4__seed0
out=$(/usr/bin/python3 "$root/scripts/plot-run" "$run" "$work/curve.png")
[[ $out == "$work/curve.png" ]]
[[ $(head -c 8 "$work/curve.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]  # PNG
fail() {  # fail DIR EXPECTED: exit 1, one line containing EXPECTED
  local err status=0
  err=$(/usr/bin/python3 "$root/scripts/plot-run" "$1" "$work/bad.png" 2>&1) || status=$?
  [[ $status == 1 && $(wc -l <<< "$err") == 1 && $err == *"$2"* ]] || {
    echo "plot-run $1: status $status, '$err'"
    exit 1
  }
  [[ ! -e $work/bad.png ]]
}
fail "$work/none" "is not a run folder"
mkdir "$work/empty" && cp "$run/config.json" "$work/empty/"
echo "env_step,return_mean,return_std" > "$work/empty/eval.csv"
fail "$work/empty" "has no evaluation yet"
echo "plot-run: ok"
