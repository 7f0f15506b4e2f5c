#!/usr/bin/env bash
# examples/results/benchmark/table.py on made-up runs: per budget the mean ± 1.96·std/√n over the
# runs that reached it with n, and the mean of each run's last 10 evaluations up to it; a run that
# stopped early counts only where it got to; the anchors of that budget beside, a 100k task's at
# 300k said so; paper_1m's MDPO-Tsallis marked †; the claims task by task at the largest budget
# with 3 runs a side (an untested pair with one run a side, Welch and the exact permutation p,
# "above" only at p < 0.05) and counted; the cost per task from cpu.csv; a missing folder or a
# broken cpu.csv is a one-line error. Then the committed table.md is table.py's from the committed
# runs, and the top README's 1M rows are its rows.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh" "" "$1"  # no binary: only scripts run here
table=$root/examples/results/benchmark/table.py

# run DIR NAME R...: eval.csv with one evaluation every 50k steps, from 50k.
run() {
  local d=$1/$2 step=0
  shift 2
  mkdir -p "$d"
  echo "env_step,return_mean,return_std" > "$d/eval.csv"
  for r in "$@"; do step=$((step + 50000)); echo "$step,$r,0" >> "$d/eval.csv"; done
}
b=$work/benchmark/runs p=$work/paper_1m/runs
run "$b" sac__Hopper-v4__seed0 100 200 300 400 500 600  # 100k: 200; 300k: 600, last-10 350
run "$b" sac__Hopper-v4__seed1 100 400 300 600 500 1200  # 100k: 400; 300k: 1200, last-10 516.7
run "$b" sac__Hopper-v4__seed2 100 600  # stopped at 100k (last-10 means there: 150, 250, 350)
run "$b" mdpo-kl__Reacher-v4__seed0 -9 -5
run "$p" mdpo-tsallis__Walker2d-v4__seed0 10 20 30 40 50 60
run "$p" sac__Walker2d-v4__seed0 10 20
# Swimmer at 300k: last-10 means 13.5 + k (Auto) and 2.5 + 5k/6 (SAC), every Auto above: p = 2/70.
for k in 0 1 2 3; do
  run "$b" mdpo-auto__Swimmer-v4__seed$k $((11 + k)) $((12 + k)) $((13 + k)) $((14 + k)) $((15 + k)) $((16 + k))
  run "$b" sac__Swimmer-v4__seed$k 0 $((1 + k)) $((2 + k)) $((3 + k)) $((4 + k)) $((5 + k))
done
run "$b" mdpo-auto__Reacher-v4__seed0 -4 -2
# Ant: 4 runs a side to 300k, one of them on to 1M: the claim stays at 300k with 4 a side.
for algo in sac mdpo-auto; do
  for k in 0 1 2; do run "$b" ${algo}__Ant-v4__seed$k 1 2 3 4 5 $((6 + k)); done
  run "$b" ${algo}__Ant-v4__seed3 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20
done
printf 'start_step,end_step,cpu_s,wall_s\n0,60000,300,310\n50000,100000,150,160\n' \
  > "$b/mdpo-kl__Reacher-v4__seed0/cpu.csv"  # 110,000 steps in 450 s: 244 per CPU second
out=$(/usr/bin/python3 "$table" --runs "$b" "$p")
grep -qF "| Hopper-v4 | 400 ± 226 (n = 3) · 250 | – | – | – | – |" <<< "$out" || fail "100k: $out"
# 300k: 600 and 1200 (mean 900, 1.96·424.3/√2 = 588), last-10 means 350 and 516.7: 433.
grep -qF "| Hopper-v4 | 900 ± 588 (n = 2) · 433 | – | – | – | Tianshou 3387.7 ± 114.6; Spinning Up 2887 ± 417 |" \
  <<< "$out" || fail "300k: $out"
grep -qF "| Reacher-v4 | – | -5 (n = 1) · -7 | – | -2 (n = 1) · -3 | at 300k: Tianshou -3.6 ± 0.4 |" <<< "$out" ||
  fail "a 100k task: $out"
grep -qF "| Walker2d-v4 | – | – | 60 (n = 1) · 35 † | – |" <<< "$out" || fail "paper_1m: $out"
[[ $(sed "/### The claims/q" <<< "$out" | grep -c "^| Reacher-v4") == 1 ]] || fail "Reacher past its 100k budget"
grep -qF "| Ant-v4 | 300k | 4, 4 | +0 | " <<< "$out" || fail "a claim at 3+ runs a side: $out"
grep -qF "above on 1 of 2 tasks; a difference at p < 0.05 on 1 (above on Swimmer-v4)" \
  <<< "$out" || fail "the claim counted: $out"
grep -qF "| Swimmer-v4 | 300k | 4, 4 | +11 | " <<< "$out" || fail "a claim's row: $out"
grep -qF " | 0.029 (2/70) | above |" <<< "$out" || fail "the permutation p: $out"
grep -qF "| Reacher-v4 | 100k | 1, 1 | +4 | – | – | untested (one run a side) |" <<< "$out" ||
  fail "one run a side: $out"
grep -qF "| Reacher-v4 | MDPO-KL | 1 | 110,000 | 0.12 | 244 |" <<< "$out" || fail "cost: $out"
status=0
echo "start_step,end_step,cpu_s" > "$b/mdpo-kl__Reacher-v4__seed0/cpu.csv"
echo "0,x,1" >> "$b/mdpo-kl__Reacher-v4__seed0/cpu.csv"
err=$(/usr/bin/python3 "$table" --runs "$b" 2>&1) || status=$?
[[ $status == 2 && $(wc -l <<< "$err") == 1 && $err == *"cpu.csv"* ]] || fail "bad cpu.csv: $err"
status=0
err=$(/usr/bin/python3 "$table" --runs "$work/none" 2>&1) || status=$?
[[ $status == 2 && $(wc -l <<< "$err") == 1 && $err == *"no such folder"* ]] || fail "missing: $err"
# The committed table is table.py's from the committed runs (not from runs of a sweep folder that
# were never committed), and the top README's 1M rows, copied by hand, are its rows.
committed=$root/examples/results/benchmark/table.md
(cd "$root" && /usr/bin/python3 "$table") > "$work/table.md"
cmp -s "$work/table.md" "$committed" ||
  fail "table.md is not what table.py gives from the committed runs"
rows=$(sed -n '/^### At 1M/,/^†/p' "$committed" | grep '^| [A-Za-z0-9]*-v4 ')
readme=$(sed -n '/^Stage 2, at 1M so far/,/^With the bounds/p' "$root/README.md" |
  grep '^| [A-Za-z0-9]*-v4 ')
[[ -n $rows && $readme == "$rows" ]] ||
  fail "README's 1M rows are not table.md's: $(comm -23 <(sort <<< "$readme") <(sort <<< "$rows") |
    cut -d'|' -f2 | tr '\n' ' ')"
echo "benchmark table: ok"
