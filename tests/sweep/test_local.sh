#!/usr/bin/env bash
# The local runner: a sweep stopped by SIGTERM mid-way and started again finishes every run,
# leaves the finished ones alone (their policy.bin untouched) and resumes the stopped ones from
# their checkpoints; then the aggregation writes both figures and the table.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export MDPO=$1
work=$2
source "$here/check_outputs.sh"
rm -rf "$work" && mkdir -p "$work"
d=$work/sweep

# Bad sweep files: one line naming the problem, exit status 2.
expect_error() {  # file content, expected message
  printf '%s' "$1" > "$work/bad.json"
  set +e
  out=$("$root/scripts/sweep" plan "$work/bad.json" --dir "$work/bad" 2>&1)
  status=$?
  set -e
  [[ $status -eq 2 && $out == "sweep: $work/bad.json: $2"* && $(wc -l <<< "$out") -eq 1 ]] ||
    { echo "FAIL: for $1 got status $status and [$out], expected 2 and [$2...]"; exit 1; }
}
expect_error '{"algorithms": {"sac": []}, "envs": ["Hopper-v4"]}' "'seeds' must be a non-empty list"
expect_error '{"algorithms": {"sac": []}, "envs": [], "seeds": [0]}' "'envs' must be a non-empty list"
expect_error '{"algorithms": {"sac": []}, "envs": ["Hopper-v4"], "seeds": [0], "sedes": 1}' "unknown key 'sedes'"
expect_error '{"algorithms": ' "Expecting value"
for first in '["Walker2d-v4"]' '"Reacher-v4"' '["Reacher-v4", "Reacher-v4"]' '[["Reacher"]]'; do
  expect_error "{\"algorithms\": {\"sac\": []}, \"envs\": [\"Reacher-v4\"], \"seeds\": [0], \
\"first\": $first}" "'first' must list distinct task ids of the sweep"
done

"$root/scripts/sweep" local "$here/tiny.json" --dir "$d" --jobs 2 > "$work/first.log" 2>&1 &
runner=$!
# A run that has a checkpoint, no policy.bin (written at its end) and is still in its first half:
# stopping now leaves it far from finishing, so it must resume (a run about to finish could reach
# its end between this check and the SIGTERM, and then nothing would be left to resume).
early_run() {
  local r last
  for r in "$d"/runs/*/; do
    [[ -f $r/checkpoint.bin && ! -f $r/policy.bin && -f $r/progress.csv ]] || continue
    last=$(tail -n 1 "$r/progress.csv" | cut -d, -f1)
    [[ $last =~ ^[0-9]+$ ]] && (( last <= 2000 )) && return 0
  done
  return 1
}
# Stop once a run finished and another is early in its run with a checkpoint.
for _ in $(seq 1200); do
  statuses=$( (ls "$d/status" 2> /dev/null || true) | wc -l)
  if (( statuses >= 1 )) && early_run; then break; fi
  sleep 0.05
done
started=$(ls "$d/runs")
kill -TERM "$runner"
wait "$runner" && { echo "FAIL: the stopped sweep reported success"; exit 1; }
[[ $(ls "$d/runs") == "$started" ]] || { echo "FAIL: runs started after the stop"; exit 1; }
finished=$(cd "$d" && for i in 0 1 2 3; do [[ $(cat status/$i 2>/dev/null) == 0 ]] && echo $i; done || true)
[[ -n $finished ]] || { echo "FAIL: no run finished before the stop"; exit 1; }
stat -c '%Y %n' "$d"/runs/*/policy.bin > "$work/policies_before" 2>/dev/null || true
# status says what is left: each unfinished run's 4000 steps less its last logged step if it has a
# checkpoint to resume from (the estimate's step, within one log interval of the checkpoint's).
want=0
for i in 0 1 2 3; do
  [[ $(cat "$d/status/$i" 2> /dev/null) == 0 ]] && continue
  r=$(sed -n "$((i + 1))p" "$d/manifest.txt" | grep -o -- '--run-dir [^ ]*' | cut -d' ' -f2)
  at=0
  [[ -f $r/checkpoint.bin ]] &&
    at=$(awk -F, 'NR > 1 { s = $1 } END { print s + 0 }' "$r/progress.csv")
  want=$((want + 4000 - at))
done
left=$("$root/scripts/sweep" status "$here/tiny.json" --dir "$d" | tail -n 1)
[[ $left =~ ^left:\ $want\ env\ steps,\ about\ [0-9.]+\ CPU\ hours ]] && (( want > 0 )) ||
  { echo "FAIL: status says [$left], expected $want env steps left"; exit 1; }

"$root/scripts/sweep" local "$here/tiny.json" --dir "$d" --jobs 2 > "$work/second.log" 2>&1
check_outputs "$d"
left=$("$root/scripts/sweep" status "$here/tiny.json" --dir "$d" | tail -n 1)
[[ $left == "left: 0 env steps, about 0.0 CPU hours at the rates of cpu.csv" ]] ||
  { echo "FAIL: all finished, status says [$left]"; exit 1; }
grep -q "runs already done" "$work/second.log"
while read -r mtime path; do
  [[ $(stat -c '%Y' "$path") == "$mtime" ]] || { echo "FAIL: finished run redone: $path"; exit 1; }
done < "$work/policies_before"
grep -lq "resuming" "$d"/logs/*.log || { echo "FAIL: no run resumed from a checkpoint"; exit 1; }
# A stopped run's cpu.csv has a row for each process, the second from where the first stopped.
awk -F, 'FNR == 3 && $1 > 0 { found = 1 } END { exit !found }' "$d"/runs/*/cpu.csv ||
  { echo "FAIL: no cpu.csv row of a resumed process"; exit 1; }

"$root/scripts/aggregate" "$d" --budgets 2000,4000 > "$work/aggregate.log"
for f in returns.png coef.png results.md; do [[ -s $d/figures/$f ]] || { echo "FAIL: $f"; exit 1; }; done
[[ $(grep -c "InvertedPendulum-v4 | 2 |" "$d/figures/results.md") -eq 2 ]]
echo "local sweep: stopped, resumed, finished; figures and table written"
