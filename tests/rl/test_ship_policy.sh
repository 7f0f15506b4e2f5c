#!/usr/bin/env bash
# scripts/ship-policy on a copy of examples/policies: a run's policy goes in beside the shipped
# ones with its evaluation, 3-episode check and 30-episode spread, and the README's table is
# written again from policies.json; shipping the same task and algorithm again replaces the row;
# a folder not named as a run's, one without a policy, none, or one beside --respread, gets one
# line and exit 2 and changes nothing.
#   tests/rl/test_ship_policy.sh MDPO_BINARY
set -euo pipefail
mdpo=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "ship-policy: $*"; exit 1; }
export MDPO_POLICIES=$work/policies
cp -r "$root/examples/policies" "$MDPO_POLICIES"
# The copy without this test's task and algorithm (which may be shipped), so that it is added.
rm -f "$MDPO_POLICIES/mdpo-kl__InvertedPendulum-v4.bin"
n0=$(/usr/bin/python3 - "$MDPO_POLICIES/policies.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
t["policies"] = [p for p in t["policies"] if p["file"] != "mdpo-kl__InvertedPendulum-v4.bin"]
json.dump(t, open(sys.argv[1], "w"), indent=2)
print(len(t["policies"]))
PY
)
run=$work/mdpo-kl__InvertedPendulum-v4__seed0
"$mdpo" train --algo mdpo --env InvertedPendulum-v4 --total-timesteps 1200 --learning-starts 1000 \
  --eval-freq 600 --eval-episodes 2 --log-freq 600 --checkpoint-freq 1200 --seed 0 --threads 1 \
  --run-dir "$run" > /dev/null 2>&1
ship() { "$root/scripts/ship-policy" "$@" --mdpo "$mdpo"; }
ship "$run" | grep -q "mdpo-kl__InvertedPendulum-v4.bin: mdpo-kl__InvertedPendulum-v4__seed0 at 1200" ||
  fail "no summary line"
cmp -s "$run/policy.bin" "$MDPO_POLICIES/mdpo-kl__InvertedPendulum-v4.bin" || fail "policy not copied"
rows() { grep -c '^| `' "$MDPO_POLICIES/README.md"; }
[[ $(rows) == $((n0 + 1)) ]] || fail "README has $(rows) rows, not $((n0 + 1))"
grep -q '^| `mdpo-kl__InvertedPendulum-v4.bin` | InvertedPendulum-v4 | MDPO-KL, seed 0, 1k |' \
  "$MDPO_POLICIES/README.md" || fail "no README row"
ship "$run" > /dev/null  # again: the row is replaced, not added
[[ $(rows) == $((n0 + 1)) ]] || fail "shipping again added a row"
/usr/bin/python3 - "$mdpo" "$MDPO_POLICIES" "$run" <<'PY'
import json, os, re, subprocess, sys
mdpo, folder, run = sys.argv[1], sys.argv[2], sys.argv[3]
p = [p for p in json.load(open(f"{folder}/policies.json"))["policies"]
     if p["file"] == "mdpo-kl__InvertedPendulum-v4.bin"][0]  # this test's, not a shipped one
assert p["run"] == os.path.abspath(run), p["run"]  # outside the checkout: the folder as given
out = subprocess.run([mdpo, "eval", f"{folder}/{p['file']}", "--episodes", "3", "--seed", "1"],
                     capture_output=True, text=True, check=True).stdout
assert [float(x) for x in re.findall(r"episode \d+: return (\S+)", out)] == p["check"]["returns"]
out = subprocess.run([mdpo, "eval", f"{folder}/{p['file']}", "--episodes", "30", "--seed", "2"],
                     capture_output=True, text=True, check=True).stdout
got = [float(x) for x in re.findall(r"episode \d+: return (\S+)", out)]
mean = sum(got) / 30
std = (sum((r - mean) ** 2 for r in got) / 29) ** 0.5
assert p["spread"] == {"episodes": 30, "seed": 2, "mean": round(mean, 2), "std": round(std, 2)}, p
assert all("spread" in q for q in json.load(open(f"{folder}/policies.json"))["policies"])
PY
cp "$MDPO_POLICIES/policies.json" "$work/before.json"
for bad in "$work/notarun" "$work/sac__Hopper-v4__seed0"; do
  mkdir -p "$bad"
  status=0
  err=$(ship "$bad" 2>&1) || status=$?
  [[ $status == 2 && $(wc -l <<< "$err") == 1 ]] || fail "$bad: status $status, '$err'"
done
status=0
err=$(ship 2>&1) || status=$?  # neither a run folder nor --respread
[[ $status == 2 && $(wc -l <<< "$err") == 1 ]] || fail "no run folder: status $status, '$err'"
status=0
err=$(ship "$run" --respread 2>&1) || status=$?
[[ $status == 2 && $(wc -l <<< "$err") == 1 ]] || fail "--respread, a run: status $status, '$err'"
status=0  # a folder given as the binary: one line, no .tmp left beside the policies
err=$("$root/scripts/ship-policy" "$run" --mdpo "$work" 2>&1) || status=$?
[[ $status == 2 && $(wc -l <<< "$err") == 1 && $err == *"not an executable file"* ]] ||
  fail "--mdpo a folder: status $status, '$err'"
ls "$MDPO_POLICIES"/*.tmp > /dev/null 2>&1 && fail "a refused ship left a .tmp file"
cmp -s "$work/before.json" "$MDPO_POLICIES/policies.json" || fail "a refused ship changed the table"
echo "ship-policy: ok"
