#!/usr/bin/env bash
# scripts/experiment, the one runner of long experiments, on a small one (tests/sweep/tiny.json
# in a stage to 2000 steps, then to 4000): start runs it in the background; pause freezes and
# continue thaws its processes; stop (SIGTERM) checkpoints every run and start resumes them;
# aggregate copies the runs' small files and draws the figures into its results folder; on a
# "new machine" (its folder gone) start restores the committed runs as finished and runs nothing.
#   tests/sweep/test_experiment.sh MDPO WORK
set -euo pipefail
source "$(dirname "$0")/common.sh"
export MDPO_EXPERIMENTS=$work/machine MDPO_EXPERIMENT_BINARY=$MDPO
exp=$work/tiny-exp.json
cat > "$exp" <<JSON
{"sweep": "tests/sweep/tiny.json", "commit": "$(git -C "$root" rev-parse HEAD)",
 "results": "$work/results", "stage": 2000,
 "aggregate": [{"out": "figures", "budgets": [2000, 4000]}]}
JSON
x() { "$root/scripts/experiment" "$@"; }
d=$MDPO_EXPERIMENTS/mdpo-tiny-exp
trap 'x stop "$exp" > /dev/null 2>&1 || true' EXIT  # a failed test leaves nothing running
alive() { [[ -f $d/pgid ]] && kill -0 -- "-$(cat "$d/pgid")" 2> /dev/null; }

bad=$work/bad-exp.json
sed 's/"stage"/"same_as": ["abc"], "stage"/' "$exp" > "$bad"
out=$(x status "$bad" 2>&1) && fail "a bad same_as was taken"
grep -q "'same_as' must be a list of full 40-hex commits" <<< "$out" || fail "bad same_as: $out"

x start "$exp" --jobs 2 > "$work/start1.log"
for _ in $(seq 600); do ls "$d"/sweep/runs/*/checkpoint.bin > /dev/null 2>&1 && break; sleep 0.05; done
x pause "$exp" > /dev/null
sleep 0.5
states=$(ps -o stat= -p "$(pgrep -d, -g "$(cat "$d/pgid")")" | cut -c1 | sort -u | tr -d '\n')
[[ $states == T ]] || fail "paused, its processes are in states [$states]"
x continue "$exp" > /dev/null
x stop "$exp" | grep -q "every run checkpointed" || fail "stop did not say it stopped"
alive && fail "still running after stop"
x status "$exp" > "$work/status1.log"
grep -Eq "unfinished|paused|finished" "$work/status1.log" || fail "status: $(cat "$work/status1.log")"
# aggregate copies the runs that are done (finished, or paused at the stage) and leaves a run
# under way out (the same experiment under the same name, with no aggregate steps).
mkdir -p "$work/noagg"
sed 's/"aggregate": \[.*\]}/"aggregate": []}/' "$exp" > "$work/noagg/tiny-exp.json"
grep -q '"aggregate": \[\]' "$work/noagg/tiny-exp.json" || fail "no copy without aggregate steps"
x aggregate "$work/noagg/tiny-exp.json" > "$work/agg1.log"
while read -r i st rest; do
  run=$(basename "${rest##* }")
  if [[ $st == finished || $st == paused ]]; then
    [[ -f $work/results/runs/$run/eval.csv ]] || fail "$run is $st and was not copied"
  else
    [[ ! -e $work/results/runs/$run ]] || fail "$run is $st and was copied"
    grep -q "runs under way keep their committed files" "$work/agg1.log" ||
      fail "aggregate: $(cat "$work/agg1.log")"
  fi
done < <(grep -E '^ +[0-9]+ ' "$work/status1.log")

x start "$exp" --jobs 2 > /dev/null
for _ in $(seq 1200); do alive || break; sleep 0.1; done
alive && fail "not finished after 120 s"
grep -q "^4/4 finished" <<< "$(x status "$exp")" ||
  { cat $d/sweep/logs/*.log | grep -v ^step; fail "not all finished: $(x status "$exp" | tail -2)"; }
grep -q -- "--until 2000" "$d/run.log" 2> /dev/null || grep -q "to step 2000" "$d/run.log" ||
  fail "no stage to 2000 in the log"
x aggregate "$exp" > /dev/null
[[ $(ls "$work/results/runs" | wc -l) -eq 4 ]] || fail "aggregate copied $(ls "$work/results/runs" | wc -l) runs"
for f in config.json progress.csv eval.csv cpu.csv; do
  [[ -f $work/results/runs/sac__InvertedPendulum-v4__seed0/$f ]] || fail "no $f in the results"
done
ls "$work/results/runs"/*/checkpoint.bin > /dev/null 2>&1 && fail "a checkpoint went into the results"
[[ -f $work/results/figures/returns.png && -f $work/results/figures/results.md ]] || fail "no figures"

# A new machine: the folder is gone; the committed runs come back as finished (restore takes
# those of the experiment's commit and of the earlier pins it names in same_as: here the one
# the test's binary was built at is an earlier pin).
made_by=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mdpo']['git_commit'])" \
  "$work/results/runs/sac__InvertedPendulum-v4__seed0/config.json")
if [[ $made_by == *-dirty ]]; then  # built from an edited checkout: no commit's; take it as HEAD's
  sed -i "s/\"$made_by\"/\"${made_by%-dirty}\"/" "$work/results/runs"/*/config.json
  made_by=${made_by%-dirty}
fi
full=$(git -C "$root" rev-parse "$made_by" 2> /dev/null) || fail "the binary's commit $made_by is not in the repository"
sed -i "s/\"commit\": \"[0-9a-f]*\"/\"commit\": \"$(printf '%040d' 7)\", \"same_as\": [\"$full\"]/" "$exp"
rm -rf "$MDPO_EXPERIMENTS"
x start "$exp" --jobs 2 > "$work/start3.log"
grep -q "4 runs restored" "$work/start3.log" || fail "restore: $(cat "$work/start3.log")"
for _ in $(seq 300); do alive || break; sleep 0.1; done
grep -q "^4/4 finished" <<< "$(x status "$exp")" || fail "after restore: $(x status "$exp" | tail -2)"
echo "experiment: started, paused, continued, stopped, resumed, aggregated, restored"
