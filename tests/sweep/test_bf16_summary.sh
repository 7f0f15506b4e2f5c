#!/usr/bin/env bash
# examples/results/bf16/summary.py on made-up runs: the mean ± 95% interval per precision (bf16,
# and bf16-backward against the same fp32 runs) and budget, "yes" where each mean lies
# inside the other's interval, "**no**" where the intervals are apart, "–" where a precision has
# too few seeds; a missing folder is a one-line error.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh" "" "$1"  # no binary: only scripts run here

# run DIR NAME SEED R100 R200 R300: a run folder with an eval.csv at 100k, 200k, 300k.
run() {
  mkdir -p "$1/$2__Walker2d-v4__seed$3"
  printf 'env_step,return_mean,return_std\n100000,%s,0\n200000,%s,0\n300000,%s,0\n' "$4" "$5" "$6" \
    > "$1/$2__Walker2d-v4__seed$3/eval.csv"
}
# SAC: bf16 = fp32 + 10 on every seed (means 10 apart, intervals ±113: yes). MDPO-Auto: bf16
# 2000 above with a spread of 100 (no). MDPO-Auto bf16 seed 2 stops before 300k: n = 2 there,
# for fp32 too (its seed 2 twin is left out).
run "$work/fp32" sac 0 400 1000 2000; run "$work/bf16" sac-bf16 0 410 1010 2010
run "$work/fp32" sac 1 500 1200 2200; run "$work/bf16" sac-bf16 1 510 1210 2210
run "$work/fp32" sac 2 600 1400 2400; run "$work/bf16" sac-bf16 2 610 1410 2410
run "$work/fp32" sac 3 9000 9000 9000  # no bf16 twin: left out
run "$work/fp32" mdpo-auto-plain-log 0 500 600 700; run "$work/bf16" mdpo-auto-bf16 0 2500 2600 2700
run "$work/fp32" mdpo-auto-plain-log 1 550 650 750; run "$work/bf16" mdpo-auto-bf16 1 2550 2650 2750
run "$work/fp32" mdpo-auto-plain-log 2 600 700 800
# SAC bf16-backward: seeds 0 and 1 only, so beside fp32's seeds 0 and 1 (means 450 and 460).
run "$work/bf16" sac-bf16-backward 0 420 1020 2020; run "$work/bf16" sac-bf16-backward 1 500 1200 2200
# MDPO-Auto bf16-backward twins the floored runs (mdpo-auto), not the plain-log ones: 800 apart.
run "$work/fp32" mdpo-auto 0 300 400 500; run "$work/bf16" mdpo-auto-bf16-backward 0 1100 1200 1300
run "$work/fp32" mdpo-auto 1 350 450 550; run "$work/bf16" mdpo-auto-bf16-backward 1 1150 1250 1350
mkdir -p "$work/bf16/mdpo-auto-bf16__Walker2d-v4__seed2"
printf 'env_step,return_mean,return_std\n100000,2600,0\n200000,2700,0\n' \
  > "$work/bf16/mdpo-auto-bf16__Walker2d-v4__seed2/eval.csv"

out=$(python3 "$root/examples/results/bf16/summary.py" --fp32 "$work/fp32" --bf16 "$work/bf16")
echo "$out"
grep -qF '| sac | bf16 | 100k | 500 ± 113 (n = 3) | 510 ± 113 (n = 3) | yes |' <<< "$out" || fail "sac 100k"
grep -qF '| sac | bf16 | 300k | 2200 ± 226 (n = 3) | 2210 ± 226 (n = 3) | yes |' <<< "$out" || fail "sac 300k"
grep -qF '| mdpo-auto-plain-log | bf16 | 200k | 650 ± 57 (n = 3) | 2650 ± 57 (n = 3) | **no** |' <<< "$out" ||
  fail "mdpo-auto 200k"
grep -qF '| mdpo-auto-plain-log | bf16 | 300k | 725 ± 49 (n = 2) | 2725 ± 49 (n = 2) | **no** |' <<< "$out" ||
  fail "mdpo-auto 300k (n = 2)"
grep -qF '| sac | bf16-backward | 100k | 450 ± 98 (n = 2) | 460 ± 78 (n = 2) | yes |' <<< "$out" ||
  fail "sac bf16-backward 100k"
grep -qF '| mdpo-auto | bf16-backward | 300k | 525 ± 49 (n = 2) | 1325 ± 49 (n = 2) | **no** |' \
  <<< "$out" || fail "mdpo-auto bf16-backward 300k"

# One bf16 seed only: its fp32 twin alone beside it, no interval, no verdict.
rm -rf "$work/bf16"/sac-bf16__Walker2d-v4__seed{1,2}
out=$(python3 "$root/examples/results/bf16/summary.py" --fp32 "$work/fp32" --bf16 "$work/bf16")
grep -qF '| sac | bf16 | 100k | 400 (n = 1) | 410 (n = 1) | – |' <<< "$out" || fail "n = 1: $out"

# Twins are found by their folders, whatever the seed: seed 0 moved to seed 12 reads the same.
mv "$work/bf16/sac-bf16__Walker2d-v4__seed0" "$work/bf16/sac-bf16__Walker2d-v4__seed12"
mv "$work/fp32/sac__Walker2d-v4__seed0" "$work/fp32/sac__Walker2d-v4__seed12"
out=$(python3 "$root/examples/results/bf16/summary.py" --fp32 "$work/fp32" --bf16 "$work/bf16")
grep -qF '| sac | bf16 | 100k | 400 (n = 1) | 410 (n = 1) | – |' <<< "$out" || fail "seed 12: $out"

err=$(python3 "$root/examples/results/bf16/summary.py" --fp32 "$work/none" --bf16 "$work/bf16" 2>&1) &&
  fail "a missing folder was accepted"
[[ $err == "summary.py: $work/none: no such folder" ]] || fail "[$err]"
echo "bf16 summary: ok"
