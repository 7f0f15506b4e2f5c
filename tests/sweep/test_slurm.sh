#!/usr/bin/env bash
# The Slurm runner on a real single-machine cluster (scripts/slurm-local start; .ci/run starts
# it): a job array of 4 runs finishes with complete outputs; a second submission (or a local
# runner) into the folder while the array is live is refused, so no run runs twice; a run stopped
# by SIGTERM (what --signal sends before the time limit) is resumed from its checkpoint by a
# resubmission, which leaves the finished runs alone; a last resubmission has nothing to do.
# Exits 77 (skipped) when no cluster answers, unless CI=true: there it must.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export MDPO=$1
work=$2
source "$here/check_outputs.sh"
export SLURM_CONF=${SLURM_CONF:-/tmp/mdpo-slurm/slurm.conf}
if ! sinfo -h > /dev/null 2>&1; then
  [[ ${CI:-} == true ]] && { echo "FAIL: no Slurm cluster (CI starts one: scripts/slurm-local start)"; exit 1; }
  echo "no Slurm cluster answers (scripts/slurm-local start): skipped"; exit 77
fi
rm -rf "$work" && mkdir -p "$work"
d=$work/sweep

wait_job() {  # job id: waits until no task of it is queued or running
  for _ in $(seq 600); do
    [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && return 0
    sleep 0.5
  done
  echo "FAIL: job $1 still queued after 300 s"; squeue; exit 1
}

"$root/scripts/sweep" slurm "$here/tiny.json" --dir "$d" --max-parallel 2 > "$work/submit1.log"
job=$(cat "$d/slurm/last_job")
for runner in slurm local; do
  set +e
  err=$("$root/scripts/sweep" $runner "$here/tiny.json" --dir "$d" 2>&1 > /dev/null)
  status=$?
  set -e
  [[ $status -eq 2 && $err == *"Slurm job array $job has runs queued or running in it; one runner per sweep folder"* ]] ||
    { echo "FAIL: $runner beside live array $job: status $status, [$err]"; exit 1; }
done
# Stop array task 3 as the time-limit warning would, once it has a checkpoint.
for _ in $(seq 600); do
  ls "$d"/runs/mdpo-auto*seed1/checkpoint.bin > /dev/null 2>&1 && break
  sleep 0.05
done
scancel --batch --signal=TERM "${job}_3" 2>/dev/null || true
wait_job "$job"
stopped=$(cat "$d/status/3" 2>/dev/null || echo none)
stat -c '%Y %n' "$d"/runs/*/policy.bin > "$work/policies_before" 2>/dev/null || true

"$root/scripts/sweep" slurm "$here/tiny.json" --dir "$d" --max-parallel 2 > "$work/submit2.log"
if [[ $stopped != 0 ]]; then
  grep -q "submitted job array" "$work/submit2.log" || { echo "FAIL: nothing resubmitted"; exit 1; }
  grep -q -- "--array=3%2" "$d/slurm/job.sbatch" || { echo "FAIL: resubmitted more than run 3"; cat "$d/slurm/job.sbatch"; exit 1; }
  wait_job "$(cat "$d/slurm/last_job")"
  grep -q "resuming" "$d/logs/3.log" || { echo "FAIL: run 3 did not resume"; exit 1; }
fi
check_outputs "$d"
for run in "$d"/runs/*/; do
  for csv in eval progress; do
    [[ -z $(cut -d, -f1 "$run/$csv.csv" | sort | uniq -d) ]] || { echo "FAIL: $run$csv.csv has a step twice"; exit 1; }
  done
done
while read -r mtime path; do
  [[ $(stat -c '%Y' "$path") == "$mtime" ]] || { echo "FAIL: finished run redone: $path"; exit 1; }
done < "$work/policies_before"
"$root/scripts/sweep" slurm "$here/tiny.json" --dir "$d" > "$work/submit3.log"
grep -q "nothing to submit" "$work/submit3.log"
echo "slurm sweep: 4 runs finished (run 3 stopped: status $stopped, resumed), resubmission idle"
