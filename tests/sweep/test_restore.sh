#!/usr/bin/env bash
# `sweep restore` takes runs that finished elsewhere (here: a first sweep's small outputs, as
# committed results keep them) as finished in a new sweep folder, the way a new machine resumes
# a sweep whose folder is gone: a restored run is not run again, a run that had not finished
# runs from step 0 (with a stage it reached there: paused at it, then from step 0 past it), one
# that failed for good there (a file `failed`) is settled here, --commit
# leaves out another binary's runs, and a run of other settings is an error that restores
# nothing.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$@"
cat > "$work/two.json" << 'JSON'
{
  "name": "two",
  "algorithms": {"sac": ["--algo", "sac"]},
  "envs": ["InvertedPendulum-v4"],
  "seeds": [0, 1],
  "args": ["--total-timesteps", "1500", "--learning-starts", "500", "--eval-freq", "500",
           "--eval-episodes", "1", "--hidden", "16,16"]
}
JSON
sweep local "$work/two.json" --dir "$work/first" --jobs 2 > "$work/first.log" 2>&1 ||
  fail "first sweep: $(cat "$work/first.log")"
# What a commit keeps: the small outputs; seed 1 as it was before it finished.
kept=$work/kept
for s in 0 1; do
  mkdir -p "$kept/sac__InvertedPendulum-v4__seed$s"
  cp "$work/first/runs/sac__InvertedPendulum-v4__seed$s/"{config.json,progress.csv,eval.csv} \
    "$kept/sac__InvertedPendulum-v4__seed$s/"
done
cp "$work/first/runs/sac__InvertedPendulum-v4__seed0/cpu.csv" "$kept/sac__InvertedPendulum-v4__seed0/"
for f in progress.csv eval.csv; do sed -i '$d' "$kept/sac__InvertedPendulum-v4__seed1/$f"; done
printf 'start_step,end_step,cpu_s,wall_s\n0,1000,2.5,3\n' > "$kept/sac__InvertedPendulum-v4__seed1/cpu.csv"
commit=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mdpo']['git_commit'])" \
  "$kept/sac__InvertedPendulum-v4__seed0/config.json")

d=$work/second
sweep restore "$work/two.json" --dir "$d" --from "$kept" --commit "other$commit" > "$work/r0.log"
grep -q "seed0: made by .* not restored" "$work/r0.log" || fail "--commit: $(cat "$work/r0.log")"
[[ ! -e $d/runs/sac__InvertedPendulum-v4__seed0 ]] || fail "--commit restored another's run"
# A list: the runs of any of its commits (an experiment's pin and the earlier pins it equals).
sweep restore "$work/two.json" --dir "$d" --from "$kept" --commit "0123456789ab,$commit" > "$work/r1.log"
grep -q "1 runs restored" "$work/r1.log" || fail "restore: $(cat "$work/r1.log")"
st=$(sweep status "$work/two.json" --dir "$d")
grep -q "^ *0  finished  *1000 " <<< "$st" || fail "status: $st"
grep -q "^ *1  new " <<< "$st" || fail "status: $st"
for f in config.json progress.csv eval.csv cpu.csv; do
  cmp -s "$kept/sac__InvertedPendulum-v4__seed0/$f" "$d/runs/sac__InvertedPendulum-v4__seed0/$f" ||
    fail "$f not copied as it was"
done
sweep local "$work/two.json" --dir "$d" --jobs 2 > "$work/second.log" 2>&1 ||
  fail "second sweep: $(cat "$work/second.log")"
grep -q "1 of 2 runs already done; running 1" "$work/second.log" || fail "$(cat "$work/second.log")"
[[ ! -e $d/logs/0.log ]] || fail "the restored run ran again"
cmp -s "$work/first/runs/sac__InvertedPendulum-v4__seed1/eval.csv" \
  "$d/runs/sac__InvertedPendulum-v4__seed1/eval.csv" || fail "seed 1 rerun differs from the first"
# Again: nothing more to restore, the folders here are kept.
sweep restore "$work/two.json" --dir "$d" --from "$kept" > "$work/r2.log"
grep -q "0 runs restored; 2/2 finished" "$work/r2.log" || fail "again: $(cat "$work/r2.log")"

# A stage: a run that reached it there is restored as paused at it, without a checkpoint; the
# stage runs nothing, and the next one runs it again from step 0 to the same rows.
d=$work/staged
sweep restore "$work/two.json" --dir "$d" --from "$kept" --until 1000 > "$work/r5.log"
grep -q "seed1: paused 1000 in .*restored" "$work/r5.log" || fail "stage: $(cat "$work/r5.log")"
grep -q "^ *1  paused 1000 " <<< "$(sweep status "$work/two.json" --dir "$d")" || fail "not paused"
sweep local "$work/two.json" --dir "$d" --jobs 2 --until 1000 > "$work/s1.log" 2>&1 ||
  fail "stage sweep: $(cat "$work/s1.log")"
grep -q "2 of 2 runs already done to step 1000; running 0" "$work/s1.log" || fail "$(cat "$work/s1.log")"
sweep local "$work/two.json" --dir "$d" --jobs 2 > "$work/s2.log" 2>&1 ||
  fail "after the stage: $(cat "$work/s2.log")"
grep -q "1 of 2 runs already done; running 1" "$work/s2.log" || fail "$(cat "$work/s2.log")"
cmp -s "$work/first/runs/sac__InvertedPendulum-v4__seed1/eval.csv" \
  "$d/runs/sac__InvertedPendulum-v4__seed1/eval.csv" || fail "seed 1 from step 0: eval.csv differs"
# Without the last two columns, the timings.
untimed() { rev "$1/runs/sac__InvertedPendulum-v4__seed1/progress.csv" | cut -d, -f3- | rev; }
[[ $(untimed "$work/first") == $(untimed "$d") ]] || fail "seed 1 from step 0: progress.csv differs"
[[ ! -e $d/runs/sac__InvertedPendulum-v4__seed1/restored ]] || fail "the rerun kept 'restored'"
# Its cpu.csv keeps the committed rows (what the stage cost there), then the rerun's from step 0.
rows=$(wc -l < "$kept/sac__InvertedPendulum-v4__seed1/cpu.csv")
cmp -s "$kept/sac__InvertedPendulum-v4__seed1/cpu.csv" \
  <(head -n "$rows" "$d/runs/sac__InvertedPendulum-v4__seed1/cpu.csv") &&
  sed -n "$((rows + 1))p" "$d/runs/sac__InvertedPendulum-v4__seed1/cpu.csv" | grep -q '^0,[1-9]' ||
  fail "the rerun's cpu.csv: $(cat "$d/runs/sac__InvertedPendulum-v4__seed1/cpu.csv")"

# A run restored as paused at the stage that the next stage ran again from step 0 and stopped
# short of it (a checkpoint at 500 and status 143, as a SIGTERM leaves it): its stage's rows are
# committed, so the stage does not bring it back to 1000 while the other cores wait. restore
# marks the stage done for it (D/reached), also when D holds its folder already.
d=$work/short
sweep restore "$work/two.json" --dir "$d" --from "$kept" --until 1000 > "$work/r6.log"
rm -r "$d/runs/sac__InvertedPendulum-v4__seed1"
eval "$(sed -n 2p "$d/manifest.txt") --pause-at 500" > "$work/short.log" 2>&1 ||
  fail "the run to 500: $(tail -3 "$work/short.log")"
echo 143 > "$d/status/1"
grep -q "^ *1  unfinished " <<< "$(sweep status "$work/two.json" --dir "$d")" || fail "not unfinished"
sweep local "$work/two.json" --dir "$d" --jobs 2 --until 1000 > "$work/s3.log" 2>&1 ||
  fail "the stage: $(cat "$work/s3.log")"
grep -q "2 of 2 runs already done to step 1000; running 0" "$work/s3.log" || fail "$(cat "$work/s3.log")"
rm -r "$d/reached"  # a folder from before the mark: the stage would run it; restore marks it
sweep restore "$work/two.json" --dir "$d" --from "$kept" --until 1000 > "$work/r7.log"
grep -q "0 runs restored" "$work/r7.log" || fail "restored over a kept folder: $(cat "$work/r7.log")"
sweep local "$work/two.json" --dir "$d" --jobs 2 --until 1000 > "$work/s4.log" 2>&1 ||
  fail "the stage: $(cat "$work/s4.log")"
grep -q "2 of 2 runs already done to step 1000; running 0" "$work/s4.log" || fail "$(cat "$work/s4.log")"
sweep local "$work/two.json" --dir "$d" --jobs 2 > "$work/s5.log" 2>&1 || fail "$(cat "$work/s5.log")"
grep -q "1 of 2 runs already done; running 1" "$work/s5.log" || fail "$(cat "$work/s5.log")"
cmp -s "$work/first/runs/sac__InvertedPendulum-v4__seed1/eval.csv" \
  "$d/runs/sac__InvertedPendulum-v4__seed1/eval.csv" || fail "seed 1 resumed at 500: eval.csv differs"

# A run that failed there for good (diverged: its folder holds mdpo's last line) is settled here.
echo "mdpo: step 900: the critic loss is infinite; stopped (the last checkpoint is intact)" \
  > "$kept/sac__InvertedPendulum-v4__seed1/failed"
d=$work/fourth
sweep restore "$work/two.json" --dir "$d" --from "$kept" > "$work/r4.log"
grep -q "seed1: failed (settled) in" "$work/r4.log" || fail "failed: $(cat "$work/r4.log")"
grep -q "^ *1  failed 2 " <<< "$(sweep status "$work/two.json" --dir "$d")" || fail "not settled"
sweep local "$work/two.json" --dir "$d" --jobs 2 > "$work/fourth.log" 2>&1 && fail "exit 0"
grep -q "run 1 failed with exit status 2 .*not run again" "$work/fourth.log" ||
  fail "the settled run: $(cat "$work/fourth.log")"
[[ $(grep -c '^\$ ' "$d/logs/1.log") -eq 0 ]] || fail "the settled run ran"

# Settings that are not this sweep's: an error, nothing restored.
sed -i 's/"seed": 0,/"seed": 7,/' "$kept/sac__InvertedPendulum-v4__seed0/config.json"
sweep restore "$work/two.json" --dir "$work/third" --from "$kept" > "$work/r3.log" 2>&1 &&
  fail "a run of seed 7 restored as seed 0"
grep -q "sweep: .*seed0: seed 7, but this sweep's run has 0" "$work/r3.log" || fail "$(cat "$work/r3.log")"
[[ ! -e $work/third/runs/sac__InvertedPendulum-v4__seed0 ]] || fail "restored on an error"
echo "restore: finished runs taken, unfinished ones run, another commit's and other settings' not"
