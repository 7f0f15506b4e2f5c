#!/usr/bin/env bash
# mdpo train against mdpo.Agent.learn, the same settings back to back, alternating (issue 32's
# "within 3%"): SAC on Hopper-v4, 12,000 steps from 2,000 random ones (10,000 updates), the
# wall time of each whole run. Run with nothing else on the machine.
#   bench/python_learn.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(--algo sac --env Hopper-v4 --seed 1 --total-timesteps 12000 --learning-starts 2000
  --eval-freq 100000 --checkpoint-freq 100000)
for r in $(seq "$rounds"); do
  s=$(date +%s.%N)
  build/rl/mdpo train "${flags[@]}" --run-dir "$work/cli$r" > /dev/null 2>&1
  cli=$(echo "$(date +%s.%N) - $s" | bc)
  s=$(date +%s.%N)
  PYTHONPATH=build/python /usr/bin/python3 -c "
import mdpo
mdpo.Agent('sac', env='Hopper-v4', seed=1, learning_starts=2000, eval_freq=100000,
           checkpoint_freq=100000).learn(12000, run_dir='$work/py$r')" 2> /dev/null
  py=$(echo "$(date +%s.%N) - $s" | bc)
  echo "round $r: mdpo train $cli s, Agent.learn $py s, learn/train $(echo "scale=4; $py / $cli" | bc)"
done
lscpu | grep "Model name"
