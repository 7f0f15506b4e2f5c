#!/usr/bin/env bash
# scripts/aggregate on made-up runs of unequal length (a sweep still going, a diverged run): the
# final return and the wall time per run count only the runs that reached the group's last
# evaluated step; each budget counts the runs that reached it; env steps/s counts all, and so
# does the line for the whole sweep. A pair of algorithms gets Welch's interval and the
# permutation test, each run its coefficient at the end and its CPU time. A file cut short or
# holding a non-number is refused.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh" "" "$1"  # no binary: only scripts run here
mkdir -p "$work/runs"

# run NAME SEED LAST_STEP SECONDS R1 R2 ...: evaluations every 1M steps, and a progress.csv
# whose last row says how long the run took.
run() {
  local d=$work/runs/$1__Hopper-v4__seed$2 last=$3 secs=$4 step=1000000
  shift 4
  mkdir -p "$d"
  echo "env_step,return_mean,return_std" > "$d/eval.csv"
  for r in "$@"; do echo "$step,$r,0" >> "$d/eval.csv"; step=$((step + 1000000)); done
  printf 'env_step,alpha,time_s\n%s,0.1,%s\n' "$last" "$secs" > "$d/progress.csv"
}
# sac: seeds 0 and 1 reach 3M steps (finals 300 and 500, 2 h and 4 h); seed 2 stopped at 1M
# (final 10, 0.5 h). Counting every run, the final return was 270 and the wall time 2.17 h.
run sac 0 3000000 7200 100 200 300
run sac 1 3000000 14400 100 400 500
run sac 2 1000000 1800 10
# mdpo: seeds 0 and 1 reach 3M (finals 100 and 300, 1 h each), with a lambda column that is
# empty before the first update, as mdpo's progress.csv is.
# Their critic losses: seed 0's file has the window maxima (critic_loss_max), whose largest
# after 100k is 5e4 (the 9e21 at 50k is the first updates' transient); seed 1's has only the
# window means, the largest after 100k 700.
for s in 0 1; do
  run mdpo $s 3000000 3600 50 80 $((100 + 200 * s))
done
printf 'env_step,lambda,critic_loss,critic_loss_max,time_s\n1000,,,,0.1\n50000,0.05,9e20,9e21,10\n2000000,0.05,12,5e4,2000\n3000000,0.05,8,30,3600\n' \
  > "$work/runs/mdpo__Hopper-v4__seed0/progress.csv"
printf 'env_step,lambda,critic_loss,time_s\n1000,,,0.1\n150000,0.05,700,100\n3000000,0.05,9,3600\n' \
  > "$work/runs/mdpo__Hopper-v4__seed1/progress.csv"
# CPU time (scripts/sweep's cpu.csv): seed 0 in two processes from step 0, seed 1 recorded
# from 500k on only, and then a process that only evaluated.
printf 'start_step,end_step,cpu_s,wall_s\n0,1000000,1800,2000\n1000000,3000000,3600,9000\n' \
  > "$work/runs/mdpo__Hopper-v4__seed0/cpu.csv"
printf 'start_step,end_step,cpu_s,wall_s\n500000,3000000,2500,3000\n3000000,3000000,0.5,1\n' \
  > "$work/runs/mdpo__Hopper-v4__seed1/cpu.csv"
# sac seed 2: a process that only evaluated (resumed at its last step) covers no steps.
printf 'start_step,end_step,cpu_s,wall_s\n1000000,1000000,1.5,2\n' > "$work/runs/sac__Hopper-v4__seed2/cpu.csv"
# ... and it settled as diverged (mdpo's exit-2 line); sac seed 1 failed otherwise.
echo "mdpo: step 1000000: the critic loss is infinite; stopped (the last checkpoint is intact)" \
  > "$work/runs/sac__Hopper-v4__seed2/failed"
echo "mdpo: cannot write checkpoint.bin: No space left on device" > "$work/runs/sac__Hopper-v4__seed1/failed"
"$root/scripts/aggregate" "$work" --out "$work/fig" --budgets 1000000,3000000 > "$work/log" ||
  fail "aggregate: $(tail -1 "$work/log")"
row=$(grep "^| sac | Hopper-v4 |" "$work/fig/results.md") || fail "no sac row in $(cat "$work/fig/results.md")"
# n = 2 at the end: mean 400 ± 1.96 * 141.42 / sqrt 2 = 196.0
[[ $row == *"| 3 | 400.0 ± 196.0 (n=2) | 3,000,000 |"* ]] || fail "final return: $row"
[[ $row == *"| 70.0 ± 58.8 (n=3) | 400.0 ± 196.0 (n=2) |"* ]] || fail "budgets: $row"
[[ $row == *"| 3.00 h (n=2) |"* ]] || fail "wall time per run: $row"
# env steps/s: 7M steps in 23,400 s
[[ $row == *"| 299 |" ]] || fail "env steps/s: $row"
# 13M steps in 30,600 s
grep -q "^All 5 runs: 13,000,000 env steps in 8.5 h of their own run time, 425 env steps/s per run.$" \
  "$work/fig/results.md" || fail "whole sweep: $(grep '^All' "$work/fig/results.md")"
# The pair at 3M: mdpo 100, 300 against sac 300, 500. Equal variances and sizes, so Welch's df is
# 2(n - 1) = 2: -200 ± t(0.975, 2) 4.302653 * 141.421 = ± 608.49. Of the 6 splits of the four
# values into pairs, 4 differ by 200.
pair=$(grep "^| Hopper-v4 | mdpo | sac | 3,000,000 | last evaluation |" "$work/fig/results.md") ||
  fail "no pair: $(cat "$work/fig/results.md")"
[[ $pair == *"| 2, 2 | -200.0 | -808.5 to +408.5 (df 2.0) | 0.667 (4/6) |" ]] || fail "pair: $pair"
# By the mean of the last 10 (here all 3) evaluations: mdpo 76.7, 143.3, sac 200, 333.3; Welch's
# df (2222/2 + 8889/2)^2 / ((2222/2)^2 + (8889/2)^2) = 1.47; 2 of the 6 splits differ by 156.7.
pair=$(grep "^| Hopper-v4 | mdpo | sac | 3,000,000 | mean of last 10 |" "$work/fig/results.md") ||
  fail "no pair by the last 10: $(cat "$work/fig/results.md")"
[[ $pair == *"| 2, 2 | -156.7 | "*" (df 1.5) | 0.333 (2/6) |" ]] || fail "pair by the last 10: $pair"
# Each run's coefficient at its end (the lambda column, though the first row has none), its
# largest critic loss after 20k and after 100k, and its CPU time: 3M steps in 5,400 s; seed 1's
# 2.5M in 2,500 s, from 500k.
grep -q "^| mdpo (Hopper-v4) | 0 | 50.0 | 100.0 | 3,000,000 | 100.0 | 76.7 | 100.0 (3,000,000) | 0.0500 | 9e+21 | 5e+04 | 1.50 h | 556 |$" \
  "$work/fig/results.md" || fail "per run: $(grep '^| mdpo (' "$work/fig/results.md")"
grep -q "^| mdpo (Hopper-v4) | 1 | 50.0 | 300.0 | 3,000,000 | 300.0 | 143.3 | 300.0 (3,000,000) | 0.0500 | 700 (window mean) | 700 (window mean) | 0.69 h (from step 500,000) | 1000 |$" \
  "$work/fig/results.md" || fail "per run: $(grep '^| mdpo (' "$work/fig/results.md")"
grep -q "^In CPU time (3 runs' cpu.csv): 5,500,000 env steps in 2.2 h, 696 env steps per CPU second.$" \
  "$work/fig/results.md" || fail "CPU time: $(grep '^In CPU' "$work/fig/results.md")"
# Divergences and spikes per algorithm: mdpo seed 0's 9e21 at 50k and 5e4 at 2M are two after
# 20k, and the second is the one after 100k; seed 1's window means stay below 1e4; sac seed 2
# diverged, seed 1's failure was a full disk, and sac's progress rows have no critic loss.
grep -q "^| mdpo | 1 | 2 | 0 | 1 of 2 | 2 | 1 of 2 | 1 |$" "$work/fig/results.md" ||
  fail "stability: $(grep -A4 '^## Divergences' "$work/fig/results.md")"
grep -q "^| sac | 1 | 3 | 1 | 0 of 3 | 0 | 0 of 3 | 0 |$" "$work/fig/results.md" ||
  fail "stability: $(grep -A4 '^## Divergences' "$work/fig/results.md")"
# Its header and separator have as many columns as its rows.
awk -F'|' '/^## Runs/ { on = 1 } on && /^\|/ { n[NF]++ } END { exit length(n) != 1 }' \
  "$work/fig/results.md" || fail "the runs table's columns: $(sed -n '/## Runs/,$p' "$work/fig/results.md")"
# A run that stopped before a budget has none there.
grep -q "^| sac (Hopper-v4) | 2 | 10.0 | – | 1,000,000 | 10.0 | .* | – | 0.00 h (from step 1,000,000) | – |$" "$work/fig/results.md" ||
  fail "per run, short: $(grep '^| sac (' "$work/fig/results.md")"
# Student's t quantiles against a table's (4 decimals).
PYTHONPATH=$root/scripts python3 << 'EOF' || fail "t quantiles"
from stats import student_t_quantile
for df, q in [(1, 12.7062), (4, 2.7764), (10, 2.2281), (30, 2.0423)]:
    assert abs(student_t_quantile(0.975, df) - q) < 5e-5, (df, student_t_quantile(0.975, df))
EOF
# A run restored at a stage and run again from step 0 (scripts/sweep keeps the first attempt's
# rows): the stage counts the attempt that reaches it, the end the one that reaches the end,
# never both; a later attempt stopped short of the stage leaves the stage to the first, and one
# that paused at the stage too leaves it to the first as well (the time it was committed with).
printf 'start_step,end_step,cpu_s,wall_s\n0,29000,60,61\n29000,300000,900,1700\n0,21000,40,41\n21000,1000000,3100,3200\n' \
  > "$work/attempts.csv"
PYTHONPATH=$root/scripts python3 - "$work/attempts.csv" << 'EOF' || fail "cpu.csv with two attempts"
import sys
from sweep_runs import load_cpu
assert load_cpu(sys.argv[1], lambda s: s <= 300000) == (0, 300000, 960, 300000), \
    load_cpu(sys.argv[1], lambda s: s <= 300000)
assert load_cpu(sys.argv[1], lambda s: True) == (0, 1000000, 3140, 1000000), \
    load_cpu(sys.argv[1], lambda s: True)
assert load_cpu(sys.argv[1], lambda s: s <= 21000) == (0, 21000, 40, 21000)
with open(sys.argv[1], "w") as f:
    f.write("start_step,end_step,cpu_s,wall_s\n0,300000,1000,1\n0,100000,300,1\n"
            "100000,300000,600,1\n300000,1000000,2000,1\n")
assert load_cpu(sys.argv[1], lambda s: s <= 300000) == (0, 300000, 1000, 300000)
assert load_cpu(sys.argv[1], lambda s: True) == (0, 1000000, 2900, 1000000)
EOF

# --with OTHER:ALGOS: another results folder's runs of those algorithms, each a group named after
# the folder, tested against this folder's groups; its other algorithms are left out.
mkdir -p "$work/paper/runs"
for s in 0 1; do
  cp -r "$work/runs/sac__Hopper-v4__seed$s" "$work/paper/runs/"
  cp -r "$work/runs/mdpo__Hopper-v4__seed$s" "$work/paper/runs/"
done
"$root/scripts/aggregate" "$work" --out "$work/fig2" --with "$work/paper:sac" > "$work/log2" ||
  fail "aggregate --with: $(tail -1 "$work/log2")"
grep -q "^| sac (paper) | Hopper-v4 | 2 | 400.0 ± 196.0 (n=2) |" "$work/fig2/results.md" ||
  fail "--with: no 'sac (paper)' group: $(grep '^| sac' "$work/fig2/results.md")"
grep -q "^| mdpo (paper) " "$work/fig2/results.md" && fail "--with sac also took mdpo"
grep -q "^| Hopper-v4 | mdpo | sac (paper) | 3,000,000 | last evaluation | 2, 2 | -200.0 |" \
  "$work/fig2/results.md" || fail "--with: no pair against the other folder's group"
[[ -s $work/fig2/returns.png ]] || fail "--with: no figure"
# A palette PNG (IHDR colour type 3), so that a sweep's every commit of its figures stays small.
[[ $(head -c 8 "$work/fig2/returns.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
  fail "returns.png is not a PNG"
[[ $(od -An -tu1 -j25 -N1 "$work/fig2/returns.png" | tr -d ' ') == 3 ]] ||
  fail "returns.png is not a palette PNG"

# --until: a stage's view counts a divergence only if it came by then (the failed line's step).
failed=$work/runs/sac__Hopper-v4__seed2/failed
cp "$failed" "$work/failed.kept"
echo "mdpo: step 2000000: the critic loss is infinite; stopped (the last checkpoint is intact)" > "$failed"
"$root/scripts/aggregate" "$work" --out "$work/fig3" --until 1500000 > "$work/log3" ||
  fail "aggregate --until: $(tail -1 "$work/log3")"
grep -q "^| sac | 1 | 3 | 0 | 0 of 3 | 0 | 0 of 3 | 0 |$" "$work/fig3/results.md" ||
  fail "--until: a later divergence counted: $(grep -A4 '^## Divergences' "$work/fig3/results.md")"
"$root/scripts/aggregate" "$work" --out "$work/fig3" --until 2000000 > "$work/log3"
grep -q "^| sac | 1 | 3 | 1 | 0 of 3 | 0 | 0 of 3 | 0 |$" "$work/fig3/results.md" ||
  fail "--until: a divergence at the stage's step not counted"
mv "$work/failed.kept" "$failed"
# ... and CPU time only of the processes that ended by then, saying which steps it covers: by
# 2M, mdpo seed 0's first process (0 to 1M, 1,800 s) and none of seed 1's (500k to 3M).
grep -q "^| mdpo (Hopper-v4) | 0 | .* | 0.50 h (steps 0–1,000,000) | 556 |$" \
  "$work/fig3/results.md" ||
  fail "--until: CPU time of a stage: $(grep '^| mdpo (' "$work/fig3/results.md")"
grep -q "^| mdpo (Hopper-v4) | 1 | .* | – | – |$" "$work/fig3/results.md" ||
  fail "--until: CPU time of a process past the stage: $(grep '^| mdpo (' "$work/fig3/results.md")"

# One run has no spread: its value alone, not "± 0.0" (its three evaluations 100, 200, 300).
mkdir -p "$work/one/runs" && cp -r "$work/runs/sac__Hopper-v4__seed0" "$work/one/runs/"
"$root/scripts/aggregate" "$work/one" --out "$work/one/fig" --budgets 1000000 > "$work/log4" ||
  fail "aggregate, one run: $(tail -1 "$work/log4")"
grep -q "^| sac | Hopper-v4 | 1 | 300.0 (n=1) | 3,000,000 | 100.0 (n=1) |" \
  "$work/one/fig/results.md" ||
  fail "one run: $(grep '^| sac |' "$work/one/fig/results.md")"

# A run's file cut short or not a number: one line naming the file and line, exit status 2.
expect_error() {  # eval.csv content, expected message
  rm -rf "$work/bad" && mkdir -p "$work/bad/runs/sac__Hopper-v4__seed0"
  printf "$1" > "$work/bad/runs/sac__Hopper-v4__seed0/eval.csv"
  local status=0 out
  out=$("$root/scripts/aggregate" "$work/bad" --out "$work/bad/fig" 2>&1) || status=$?
  [[ $status -eq 2 && $(wc -l <<< "$out") -eq 1 && $out == *"$2"* ]] ||
    fail "expected exit 2 and '$2', got $status: $out"
}
expect_error 'env_step,return_mean\n1000,5\n2000\n' "eval.csv line 3: cut short, no return_mean"
expect_error 'env_step,return_mean\n1000,5x\n' "eval.csv line 2: return_mean is not a finite number: '5x'"
expect_error 'env_step,return_mean\n1000,nan\n' "eval.csv line 2: return_mean is not a finite number: 'nan'"
expect_error 'env_step,reward\n1000,5\n' "eval.csv: no return_mean column"
echo "aggregate: final return and wall time over the runs that reached the end, pairs, runs; bad files refused"
