# Sourced by the sweep tests: checks that every run of sweep folder $1 finished with complete
# outputs (exit status 0, config.json, policy.bin, 4 evaluations, progress up to 4000 steps, the
# CPU time of each of its processes).
check_outputs() {
  local d=$1 n=0
  for run in "$d"/runs/*/; do
    n=$((n + 1))
    for f in config.json progress.csv eval.csv checkpoint.bin policy.bin; do
      [[ -s $run/$f ]] || { echo "FAIL: $run$f missing"; return 1; }
    done
    [[ $(wc -l < "$run/eval.csv") -eq 5 ]] || { echo "FAIL: $run eval.csv has $(wc -l < "$run/eval.csv") lines"; return 1; }
    [[ $(tail -n 1 "$run/progress.csv" | cut -d, -f1) == 4000 ]] || { echo "FAIL: $run progress.csv stops early"; return 1; }
    # One cpu.csv row per process of the run: from step 0 to 4000, each with CPU time.
    awk -F, 'NR == 1 { ok = $0 == "start_step,end_step,cpu_s,wall_s"; next }
             NR == 2 && $1 != 0 { ok = 0 } $3 <= 0 || $4 <= 0 { ok = 0 } { end = $2 }
             END { exit !(ok && NR >= 2 && end == 4000) }' "$run/cpu.csv" ||
      { echo "FAIL: $run cpu.csv: $(cat "$run/cpu.csv" 2> /dev/null)"; return 1; }
  done
  [[ $n -eq 4 ]] || { echo "FAIL: $n runs, expected 4"; return 1; }
  for s in "$d"/status/*; do [[ $(cat "$s") == 0 ]] || { echo "FAIL: $s = $(cat "$s")"; return 1; }; done
}
