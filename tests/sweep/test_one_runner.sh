#!/usr/bin/env bash
# One runner per sweep folder (issue 31): a second `local` beside a live one is refused with one
# line; a copy of a running line (run-one, what a requeued Slurm task runs) exits 75 and records
# no status; status shows the running runs and writes nothing, also with a sweep file that
# gained a seed (the manifest is not renumbered); no run has a row twice at the end.
#   tests/sweep/test_one_runner.sh MDPO WORK
set -euo pipefail
source "$(dirname "$0")/common.sh"
d=$work/sweep
grown=$work/grown.json  # tiny.json with a third seed
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); s['seeds'].append(2); \
json.dump(s, open(sys.argv[2], 'w'))" "$root/tests/sweep/tiny.json" "$grown"

"$root/scripts/sweep" local "$root/tests/sweep/tiny.json" --dir "$d" --jobs 1 > "$work/first.log" 2>&1 &
first=$!
for _ in $(seq 600); do [[ -f $d/runs/sac__InvertedPendulum-v4__seed0/config.json ]] && break; sleep 0.05; done

set +e
err=$(sweep local "$root/tests/sweep/tiny.json" --dir "$d" --jobs 1 2>&1 > /dev/null)
status=$?
set -e
[[ $status -eq 2 && $err == "sweep: $d: a local sweep is running in it (pid $first); one runner per sweep folder" ]] ||
  fail "a second local beside a live one: status $status, [$err]"

sweep status "$root/tests/sweep/tiny.json" --dir "$d" > "$work/status.log"
grep -Eq "^ +0  running +[0-9]+ " "$work/status.log" || { cat "$work/status.log"; fail "status does not show run 0 running"; }

set +e
"$root/scripts/sweep" run-one "$d" 0 2> "$work/copy.log"
status=$?
set -e
[[ $status -eq 75 ]] || fail "a copy of running line 0: status $status ($(cat "$work/copy.log"))"
grep -q "run 0 is running already" "$work/copy.log" || fail "the copy of line 0 did not say why"

wait $first || fail "the first local sweep failed"
for i in 0 1 2 3; do [[ $(cat "$d/status/$i") == 0 ]] || fail "run $i: status $(cat "$d/status/$i")"; done
for run in "$d"/runs/*/; do
  for csv in eval progress; do
    [[ -z $(cut -d, -f1 "$run/$csv.csv" | sort | uniq -d) ]] || fail "$run$csv.csv has a step twice"
  done
done
# status only reads: nothing in the folder changes, a grown sweep file renumbers nothing, and a
# folder that does not exist is not made.
snapshot() { (cd "$d" && find . -type f -print0 | sort -z | xargs -0 md5sum; ls -R); }
before=$(snapshot)
sweep status "$grown" --dir "$d" > "$work/status.log"
[[ $(snapshot) == "$before" ]] || fail "status wrote into the sweep folder"
grep -q "the sweep file has 2 runs that the manifest does not" "$work/status.log" ||
  fail "status does not say the sweep file gained runs"
# Read by a pipe that closes before it writes (status | head; here | true): no traceback.
err=$( (sweep status "$grown" --dir "$d" | true) 2>&1 || true)
[[ -z $err ]] || fail "status | true: $err"
sweep status "$grown" --dir "$work/none" > /dev/null 2>&1 && fail "status of a missing folder succeeded"
[[ ! -e $work/none ]] || fail "status made a missing folder"
# The grown sweep keeps the four runs' indices and adds its two after them.
sweep plan "$grown" --dir "$d" > /dev/null
grep -n "seed2" "$d/manifest.txt" | cut -d: -f1 | tr '\n' ' ' | grep -qx "5 6 " ||
  fail "the grown sweep renumbered the manifest: $(grep -n seed "$d/manifest.txt" | cut -c1-3)"
echo "one runner per sweep folder: a second local refused, a copied line not run, status only reads"
