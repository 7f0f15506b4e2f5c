#!/usr/bin/env bash
# An experiment's include with a commit copies the runs as that commit holds them, not as the
# folder holds them now: sac-anchor-settings took SAC Hopper seed 0 from the benchmark at 300k
# (commit fafb84b), and the benchmark's run has since gone to 1M. A run the commit lacks is an
# error of one line; a bad commit is refused when the file is read. Skipped (77) in a clone
# without that commit (a shallow one). An aggregate step that fails leaves its file as it was.
#   tests/sweep/test_include.sh WORK
set -euo pipefail
source "$(dirname "$0")/common.sh" "" "$1"
at=fafb84bfb80190d03775df6a9dca1ec166020392
git -C "$root" cat-file -e "$at^{commit}" 2> /dev/null || { echo "no commit $at here"; exit 77; }
run=examples/results/benchmark/runs/sac__Hopper-v4__seed0
exp=$work/inc.json
cat > "$exp" <<JSON
{"sweep": "tests/sweep/tiny.json", "commit": "$(printf '%040d' 7)", "results": "$work/results",
 "include": [{"from": "examples/results/benchmark/runs", "prefix": "sac__Hopper-v4",
              "commit": "$at"}], "aggregate": []}
JSON
export MDPO_EXPERIMENTS=$work/machine
x() { "$root/scripts/experiment" "$@"; }
mkdir -p "$work/results/runs/sac__Hopper-v4__seed0"
echo stale > "$work/results/runs/sac__Hopper-v4__seed0/failed"  # not in the commit: removed
x aggregate "$exp" > /dev/null
got=$work/results/runs/sac__Hopper-v4__seed0
for f in config.json progress.csv eval.csv cpu.csv; do
  cmp -s "$got/$f" <(git -C "$root" show "$at:$run/$f") || fail "$f is not the one of $at"
done
[[ ! -e $got/failed ]] || fail "a file the commit lacks stayed in the copy"
copied=$(ls "$work/results/runs")
[[ $copied == sac__Hopper-v4__seed0 ]] || fail "copied $copied"
last=$(tail -1 "$got/eval.csv" | cut -d, -f1)
[[ $last == 300000 ]] || fail "eval.csv ends at $last"
ls "$work/results/runs"/*/.tmp.* > /dev/null 2>&1 && fail "a temporary file was left"

sed "s/\"sac__Hopper-v4\"/\"none__\"/" "$exp" > "$work/none.json"
out=$(x aggregate "$work/none.json" 2>&1) && fail "an include with no run was taken"
want="experiment: include examples/results/benchmark/runs at fafb84bfb801:"
[[ $out == "$want no run folder starts with 'none__'" ]] || fail "no run: [$out]"
sed "s/$at/fafb84b/" "$exp" > "$work/short.json"
out=$(x aggregate "$work/short.json" 2>&1) && fail "a short commit was taken"
grep -q "an include's 'commit' must be a full 40-hex commit" <<< "$out" ||
  fail "short commit: [$out]"

# A script step that fails leaves the file it writes as it was, with one line and exit 2.
echo before > "$work/out.md"
sed 's|"aggregate": \[\]|"aggregate": [{"script": ["/bin/sh", "-c", "echo part; echo bad >\&2; exit 3"], "stdout": "'"$work"'/out.md"}]|' \
  "$exp" > "$work/step.json"
grep -q '"script"' "$work/step.json" || fail "no script step in the test's experiment"
status=0
out=$(x aggregate "$work/step.json" 2>&1) || status=$?
[[ $status == 2 && $out == "experiment: /bin/sh -c "*"failed (exit 3): bad" ]] ||
  fail "a failed step: status $status, [$out]"
[[ $(cat "$work/out.md") == before ]] || fail "a failed step changed its file: $(cat "$work/out.md")"
echo "include at a commit: the runs as committed then, a missing run and a bad commit refused;" \
  "a failed step changes no file"
