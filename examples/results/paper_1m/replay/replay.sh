#!/bin/bash
# Replays paper_1m's MDPO-Tsallis seed 0 on its pinned binary (bc34d17): to 760k in one go,
# then 5000 steps at a time, keeping each checkpoint, until it stops.
R=/root/mdpo-replay; M=$R/build/rl/mdpo; D=$R/run
if [[ ! -f $D/config.json ]]; then
  $M train --config $R/src/examples/paper/mdpo_tsallis.json --env Walker2d-v4 --seed 0 --threads 1 \
    --total-timesteps 1000000 --run-dir $D --pause-at 760000 >> $R/log 2>&1
fi
while true; do
  step=$(tail -n 1 $D/progress.csv | cut -d, -f1)
  [[ $step -lt 760000 ]] && { $M train --run-dir $D --resume --pause-at 760000 >> $R/log 2>&1 || exit; continue; }
  cp $D/checkpoint.bin $R/ckpt-$step.bin
  $M train --run-dir $D --resume --pause-at $((step + 5000)) >> $R/log 2>&1 || { echo "stopped: $?" >> $R/log; exit; }
  [[ -f $D/policy.bin ]] && exit
done
