#!/usr/bin/env bash
# examples/results/benchmark/table.py on made-up runs: per budget the mean ± 1.96·std/√n over the
# runs that reached it with n, and the mean of each run's last 10 evaluations up to it; a run that
# stopped early counts only where it got to; the anchors of that budget beside, a 100k task's at
# 300k said so; paper_1m's MDPO-Tsallis marked †; a missing folder is a one-line error.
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
out=$(/usr/bin/python3 "$table" --runs "$b" "$p")
grep -qF "| Hopper-v4 | 400 ± 226 (n = 3) · 250 | – | – | – | – |" <<< "$out" || fail "100k: $out"
# 300k: 600 and 1200 (mean 900, 1.96·424.3/√2 = 588), last-10 means 350 and 516.7: 433.
grep -qF "| Hopper-v4 | 900 ± 588 (n = 2) · 433 | – | – | – | Tianshou 3387.7 ± 114.6; Spinning Up 2887 ± 417 |" \
  <<< "$out" || fail "300k: $out"
grep -qF "| Reacher-v4 | – | -5 (n = 1) · -7 | – | – | at 300k: Tianshou -3.6 ± 0.4 |" <<< "$out" ||
  fail "a 100k task: $out"
grep -qF "| Walker2d-v4 | – | – | 60 (n = 1) · 35 † | – |" <<< "$out" || fail "paper_1m: $out"
[[ $(grep -c "^| Reacher-v4" <<< "$out") == 1 ]] || fail "Reacher past its 100k budget"
status=0
err=$(/usr/bin/python3 "$table" --runs "$work/none" 2>&1) || status=$?
[[ $status == 2 && $(wc -l <<< "$err") == 1 && $err == *"no such folder"* ]] || fail "missing: $err"
echo "benchmark table: ok"
