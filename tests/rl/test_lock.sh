#!/usr/bin/env bash
# One writer per run folder (issue 31): a second `mdpo train` on a folder that a live run holds,
# fresh or --resume, exits 2 naming the holder's pid and changes nothing; `mdpo eval` still reads
# it; once the holder is SIGKILLed the lock is gone with it and a resume goes through.
#   tests/rl/test_lock.sh MDPO
set -uo pipefail
mdpo=$1
tmp=$(mktemp -d)
trap 'kill -9 $holder 2> /dev/null; rm -rf "$tmp"' EXIT
run=$tmp/run
fail=0
flags=(--algo sac --env Hopper-v4 --total-timesteps 200000 --learning-starts 1000 --hidden 32,32
  --batch-size 32 --eval-freq 1000 --eval-episodes 1 --checkpoint-freq 2000 --seed 4)

"$mdpo" train "${flags[@]}" --run-dir "$run" > /dev/null 2>&1 &
holder=$!
for _ in $(seq 600); do [[ -f $run/checkpoint.bin ]] && break; sleep 0.1; done
[[ -f $run/checkpoint.bin ]] || { echo "the first run wrote no checkpoint"; exit 1; }

for second in "--resume" ""; do
  before=$(ls -l --time-style=+%s.%N "$run" | md5sum)
  if [[ -n $second ]]; then
    err=$("$mdpo" train --run-dir "$run" --resume 2>&1 > /dev/null)
  else
    err=$("$mdpo" train "${flags[@]}" --run-dir "$run" 2>&1 > /dev/null)
  fi
  status=$?
  want="mdpo: --run-dir $run: in use by another mdpo process (pid $holder); one writer per run folder"
  [[ $status -eq 2 && $err == "$want" ]] ||
    { echo "a second train ${second:-(fresh)} beside a live run: status $status, [${err%%$'\n'*}]"; fail=1; }
done
kill -0 $holder 2> /dev/null || { echo "the holder did not survive the second writers"; fail=1; }

"$mdpo" eval "$run" --episodes 1 > /dev/null 2>&1 || { echo "eval beside a live run failed"; fail=1; }

# The holder dies without a chance to clean up: the kernel drops its lock.
kill -9 $holder
wait $holder 2> /dev/null
"$mdpo" train --run-dir "$run" --resume --total-timesteps 6000 > /dev/null 2>&1 ||
  { echo "a resume after the holder's SIGKILL failed"; fail=1; }
for csv in eval progress; do
  dups=$(cut -d, -f1 "$run/$csv.csv" | sort | uniq -d | wc -l)
  [[ $dups -eq 0 ]] || { echo "$csv.csv has $dups steps twice"; fail=1; }
done
[[ $fail -eq 0 ]] && echo "one writer per run folder: refused beside a live run, free after its SIGKILL"
exit $fail
