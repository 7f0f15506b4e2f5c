#!/usr/bin/env bash
# A run that fails with mdpo's exit status 2 (here a bad flag; a diverged run exits 2 too) is
# settled: the next call of the sweep reports it and does not run it again, --retry-failed does,
# and the other runs are not held up by it. A stage counts as done without it.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$@"
d=$work/sweep
cat > "$work/failing.json" << 'JSON'
{
  "name": "failing",
  "algorithms": {"sac": ["--algo", "sac"], "broken": ["--algo", "sac", "--squash-eps", "2"]},
  "envs": ["InvertedPendulum-v4"],
  "seeds": [0],
  "args": ["--total-timesteps", "1500", "--learning-starts", "500", "--eval-freq", "1000",
           "--eval-episodes", "1", "--hidden", "16,16"]
}
JSON
runs_of() { grep -c '^\$ ' "$d/logs/$1.log"; }
sweep local "$work/failing.json" --dir "$d" --jobs 2 > "$work/first.log" 2>&1 &&
  fail "a sweep with a failed run exited 0"
broken=$(grep -n broken "$d/manifest.txt" | cut -d: -f1); broken=$((broken - 1))
good=$((1 - broken))
[[ $(cat "$d/status/$broken") == 2 && $(cat "$d/status/$good") == 0 ]] ||
  fail "status: $(cat "$d/status/$broken") / $(cat "$d/status/$good")"
grep -q "squash-eps: must be in \[0, 1)" "$d/logs/$broken.log" || fail "log: $(cat "$d/logs/$broken.log")"
st=$(sweep status "$work/failing.json" --dir "$d")
grep -q "^ *$broken  failed 2 " <<< "$st" || fail "status line: $st"

sweep local "$work/failing.json" --dir "$d" --jobs 2 > "$work/second.log" 2>&1 && fail "exit 0"
[[ $(runs_of "$broken") -eq 1 ]] || fail "the settled run ran again"
grep -q "run $broken failed with exit status 2 .*not run again without --retry-failed" \
  "$work/second.log" || fail "not reported: $(cat "$work/second.log")"
grep -q "1 of 2 runs already done; running 0" "$work/second.log" || fail "$(cat "$work/second.log")"
sweep slurm "$work/failing.json" --dir "$d" --dry-run > "$work/slurm.log" 2>&1
grep -q "nothing to submit" "$work/slurm.log" || fail "slurm submitted it: $(cat "$work/slurm.log")"

sweep local "$work/failing.json" --dir "$d" --jobs 2 --retry-failed > "$work/third.log" 2>&1 &&
  fail "exit 0"
[[ $(runs_of "$broken") -eq 2 && $(runs_of "$good") -eq 1 ]] || fail "--retry-failed"
# An older binary exits 1 where a run diverges (non-finite losses): its log's last line settles
# it all the same.
cat > "$work/old_mdpo" << 'SH'
#!/usr/bin/env bash
echo "mdpo: step 820173: the critic loss is infinite; stopped (the last checkpoint is intact)" >&2
exit 1
SH
chmod +x "$work/old_mdpo"
cat > "$work/one.json" << 'JSON'
{"name": "one", "algorithms": {"sac": ["--algo", "sac"]}, "envs": ["Hopper-v4"], "seeds": [0]}
JSON
d=$work/old
MDPO=$work/old_mdpo sweep local "$work/one.json" --dir "$d" --jobs 1 > "$work/old1.log" 2>&1 &&
  fail "exit 0"
[[ $(cat "$d/status/0") == 1 ]] || fail "old binary's status: $(cat "$d/status/0")"
grep -q "^ *0  failed 2 " <<< "$(MDPO=$work/old_mdpo sweep status "$work/one.json" --dir "$d")" ||
  fail "a diverged run of an older binary is not settled"
MDPO=$work/old_mdpo sweep local "$work/one.json" --dir "$d" --jobs 1 > "$work/old2.log" 2>&1 &&
  fail "exit 0"
[[ $(runs_of 0) -eq 1 ]] || fail "the diverged run ran again"
echo "failed run settled: reported, skipped, retried only with --retry-failed"

