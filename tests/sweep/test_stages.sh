#!/usr/bin/env bash
# Staged sweeps: `--until STEP` pauses every run at STEP (status "paused STEP", a checkpoint, no
# policy.bin), a second call of the same stage has nothing to do, and the next call without
# --until takes every run on to its end. An algorithm's own seeds replace the sweep's.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh" "$@"
d=$work/sweep

printf '%s' '{"algorithms": {"sac": {"flag": []}}, "envs": ["Hopper-v4"], "seeds": [0]}' > "$work/bad.json"
out=$(sweep plan "$work/bad.json" --dir "$work/bad" 2>&1) && fail "a bad algorithm entry was accepted"
[[ $out == "sweep: $work/bad.json: algorithm 'sac' must be a list of flags or"* ]] || fail "[$out]"

sweep plan "$here/stages.json" --dir "$d" > /dev/null
[[ $(wc -l < "$d/manifest.txt") -eq 3 ]] || fail "expected 3 runs: $(cat "$d/manifest.txt")"
grep -q "mdpo-auto__InvertedPendulum-v4__seed5" "$d/manifest.txt" || fail "no mdpo-auto seed 5 run"
grep -q "mdpo-auto__InvertedPendulum-v4__seed0" "$d/manifest.txt" && fail "mdpo-auto ran the sweep's seeds"

sweep local "$here/stages.json" --dir "$d" --jobs 2 --until 2000 > "$work/stage1.log" 2>&1 ||
  fail "stage 1 exited $?: $(tail -3 "$work/stage1.log")"
for i in 0 1 2; do
  [[ $(cat "$d/status/$i") == "paused 2000" ]] || fail "status/$i = $(cat "$d/status/$i")"
done
for run in "$d"/runs/*/; do
  [[ -s $run/checkpoint.bin && ! -e $run/policy.bin ]] || fail "$run: a paused run needs a checkpoint and no policy"
  [[ $(tail -n 1 "$run/progress.csv" | cut -d, -f1) == 2000 ]] || fail "$run did not stop at 2000"
done
[[ $(sweep status "$here/stages.json" --dir "$d" | grep -c "paused 2000") -eq 3 ]] || fail "status"

sweep local "$here/stages.json" --dir "$d" --jobs 2 --until 2000 > "$work/again.log" 2>&1
grep -q "3 of 3 runs already done to step 2000; running 0" "$work/again.log" || fail "$(cat "$work/again.log")"

sweep local "$here/stages.json" --dir "$d" --jobs 2 > "$work/stage2.log" 2>&1 ||
  fail "stage 2 exited $?: $(tail -3 "$work/stage2.log")"
for i in 0 1 2; do [[ $(cat "$d/status/$i") == 0 ]] || fail "status/$i = $(cat "$d/status/$i")"; done
for run in "$d"/runs/*/; do
  [[ -s $run/policy.bin ]] || fail "$run has no policy.bin"
  [[ $(tail -n 1 "$run/progress.csv" | cut -d, -f1) == 4000 ]] || fail "$run did not reach 4000"
  [[ $(wc -l < "$run/eval.csv") -eq 5 ]] || fail "$run: $(wc -l < "$run/eval.csv") lines in eval.csv"
done
for i in 0 1 2; do grep -q "resuming" "$d/logs/$i.log" || fail "run $i did not resume"; done
sweep slurm "$here/stages.json" --dir "$work/slurm" --until 3000 --dry-run | grep -q -- "--until 3000" ||
  fail "the Slurm job does not carry the stage"
echo "staged sweep: paused at 2000, nothing to redo, then finished at 4000"
