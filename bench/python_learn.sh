#!/usr/bin/env bash
# mdpo train against mdpo.Agent.learn, the same settings back to back, alternating (issue 32's
# "within 3%"): SAC on Hopper-v4, 12,000 steps from 2,000 random ones (10,000 updates). Three
# ways: the CLI; Agent.learn on the built-in task; Agent.learn on mdpo.make("Hopper-v4") handed
# over as a Python env (every env step a call into Python and back). Each is measured by its
# progress.csv (the env steps per second of the windows with updates, so Python's start and
# import are left out) and by the wall time of its whole process. Run with nothing else on the
# machine.
#   bench/python_learn.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(--algo sac --env Hopper-v4 --seed 1 --total-timesteps 12000 --learning-starts 2000
  --eval-freq 100000 --checkpoint-freq 100000 --log-freq 1000)
settings="seed=1, learning_starts=2000, eval_freq=100000, checkpoint_freq=100000, log_freq=1000"

# The mean steps_per_second of the rows after the warm-up (env_step > 3000).
rate() {
  /usr/bin/python3 -c "
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if int(r['env_step']) > 3000]
print(f\"{sum(float(r['steps_per_second']) for r in rows) / len(rows):.1f}\")" "$1/progress.csv"
}
timed() {  # seconds of the command
  local s
  s=$(date +%s.%N)
  "$@" > /dev/null 2>&1
  echo "$(date +%s.%N) - $s" | bc
}
for r in $(seq "$rounds"); do
  cli=$(timed build/rl/mdpo train "${flags[@]}" --run-dir "$work/cli$r")
  py=$(timed env PYTHONPATH=build/python /usr/bin/python3 -c "
import mdpo
mdpo.Agent('sac', env='Hopper-v4', $settings).learn(12000, run_dir='$work/py$r')")
  own=$(timed env PYTHONPATH=build/python /usr/bin/python3 -c "
import mdpo
mdpo.Agent('sac', env=mdpo.make('Hopper-v4'), $settings).learn(
    12000, run_dir='$work/own$r', eval_env=mdpo.make('Hopper-v4'))")
  a=$(rate "$work/cli$r") b=$(rate "$work/py$r") c=$(rate "$work/own$r")
  echo "round $r: steps/s train $a, learn $b ($(echo "scale=4; $b / $a" | bc)), learn on a" \
    "Python env $c ($(echo "scale=4; $c / $a" | bc)); wall $cli s, $py s, $own s;" \
    "Python env per step: $(echo "scale=1; (1000000 / $c - 1000000 / $a)" | bc) us"
done
lscpu | grep "Model name"
