#!/usr/bin/env bash
# A run killed outright (SIGKILL) or stopped by SIGINT or SIGTERM, then resumed with --resume, writes the
# same progress.csv and eval.csv as a run never stopped (the wall-clock columns aside).
set -euo pipefail
mdpo=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
args=(--algo mdpo-auto --env InvertedPendulum-v4 --total-timesteps 4000 --learning-starts 300
      --eval-freq 500 --eval-episodes 2 --log-freq 250 --checkpoint-freq 600 --hidden 64,64
      --batch-size 64 --buffer-size 5000 --seed 4)

strip() { cut -d, -f1-11 "$1/progress.csv"; cat "$1/eval.csv"; }

"$mdpo" train "${args[@]}" --run-dir "$work/whole" > "$work/whole.log" 2>&1

# Starts a run, waits for its first checkpoint, then sends `signal` at a moment after it.
interrupt() {
  local dir=$1 signal=$2
  "$mdpo" train "${args[@]}" --run-dir "$dir" > "$dir.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do [[ -f $dir/checkpoint.bin ]] && break; sleep 0.05; done
  [[ -f $dir/checkpoint.bin ]] || { echo "no checkpoint appeared in $dir"; kill -9 $pid; exit 1; }
  sleep 0.05
  kill -s "$signal" $pid || true
  local status=0
  wait $pid || status=$?
  echo "$signal: exit status $status"
  if [[ $signal == INT && $status -ne 130 ]]; then echo "expected exit status 130 after SIGINT"; exit 1; fi
  if [[ $signal == KILL && $status -ne 137 ]]; then echo "the run ended before SIGKILL reached it"; exit 1; fi
  if [[ $signal == TERM && $status -ne 143 ]]; then echo "expected exit status 143 after SIGTERM"; exit 1; fi
  "$mdpo" train --run-dir "$dir" --resume > "$dir.resume.log" 2>&1
}

# Killed before its first checkpoint: the resume starts it again from step 0, with the same
# outcome. (checkpoint-freq changes neither the run nor its CSVs.)
early=$work/early
"$mdpo" train "${args[@]}" --checkpoint-freq 100000 --run-dir "$early" > "$early.log" 2>&1 &
pid=$!
for _ in $(seq 600); do [[ $(wc -l < "$early/progress.csv" 2> /dev/null || echo 0) -ge 3 ]] && break; sleep 0.02; done
kill -KILL $pid; wait $pid || true
[[ ! -f $early/checkpoint.bin ]] || { echo "the run wrote a checkpoint before the kill"; exit 1; }
"$mdpo" train --run-dir "$early" --resume > "$early.resume.log" 2>&1
grep -q "starting the run again from step 0" "$early.resume.log" || { echo "no restart: $(cat "$early.resume.log")"; exit 1; }
diff <(strip "$work/whole") <(strip "$early") > /dev/null || { echo "the restarted run differs"; exit 1; }

for signal in KILL INT TERM; do
  interrupt "$work/$signal" $signal
  if ! diff <(strip "$work/whole") <(strip "$work/$signal") > "$work/$signal.diff"; then
    echo "resumed after SIG$signal differs from the uninterrupted run:"
    head -20 "$work/$signal.diff"
    exit 1
  fi
  grep -q "resuming" "$work/$signal.resume.log" || { echo "SIG$signal run did not resume"; exit 1; }
done
echo "resume after SIGKILL, SIGINT and SIGTERM: identical CSVs"
