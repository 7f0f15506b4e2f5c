#!/bin/bash
# paper_1m MDPO-Tsallis seed 0 on bc34d17 to 765k, then from that checkpoint with the preset's
# three bounds (|mu| <= 3, log sigma in [-5, 0]) to 900k.
R=/root/mdpo-replay; M=$R/build/rl/mdpo; D=$R/run; C=$R/floor-from-765k
if [[ ! -f $D/config.json ]]; then
  $M train --config $R/src/examples/paper/mdpo_tsallis.json --env Walker2d-v4 --seed 0 --threads 1 \
    --total-timesteps 1000000 --run-dir $D --pause-at 765000 >> $R/log 2>&1
fi
while [[ $(tail -n 1 $D/progress.csv | cut -d, -f1) -lt 765000 ]]; do
  $M train --run-dir $D --resume --pause-at 765000 >> $R/log 2>&1 || exit
done
[[ -f $R/ckpt-765000.bin ]] || cp $D/checkpoint.bin $R/ckpt-765000.bin
if [[ ! -d $C ]]; then cp -r $D $C; rm -f $C/lock; fi
MDPO_REPLAY_MEAN_BOUND=3 MDPO_REPLAY_LOG_STD_MAX=0 MDPO_REPLAY_LOG_STD_MIN=-5 \
  $M train --run-dir $C --resume --pause-at 900000 >> $R/log 2>&1
echo "done: $?" >> $R/log
