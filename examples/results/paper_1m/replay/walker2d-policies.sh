#!/bin/bash
# The paper sweep's best final Walker2d-v4 run of SAC, MDPO-Tsallis and MDPO-Auto, trained again
# on its pinned binary (bc34d17, the replay patch unset) to 1M, for their policy.bin.
R=/root/mdpo-replay; M=$R/build/rl/mdpo
while pgrep -f replay-floor.sh > /dev/null; do sleep 60; done
for run in sac:sac:0 mdpo-tsallis:mdpo_tsallis:2 mdpo-auto:mdpo_auto:2; do
  IFS=: read algo cfg seed <<< "$run"
  D=$R/policies/${algo}__Walker2d-v4__seed$seed
  mkdir -p $R/policies
  while [[ ! -f $D/policy.bin ]]; do
    if [[ -f $D/config.json ]]; then
      $M train --run-dir $D --resume >> $R/policies.log 2>&1 || exit
    else
      $M train --config $R/src/examples/paper/$cfg.json --env Walker2d-v4 --seed $seed --threads 1 \
        --total-timesteps 1000000 --run-dir $D >> $R/policies.log 2>&1 || exit
    fi
  done
done
echo "done" >> $R/policies.log
