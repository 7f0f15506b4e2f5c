#!/usr/bin/env bash
# The shipped policies (examples/policies, issue 30): every one loads in `mdpo eval` on a fresh
# clone and, over its 3 recorded episodes, returns what policies.json records (exactly, on the
# CPU kind and build that recorded it), within 4 standard errors of the difference of two
# 3-episode means (from the larger std of its run's 10 evaluation episodes and of its 30-episode
# spread, which ship-policy measures: 10 episodes can understate it). And one gives a video.
#   tests/rl/test_policies.sh MDPO_BINARY
set -euo pipefail
mdpo=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$mdpo" "$root/examples/policies" <<'PY'
import json, math, os, re, subprocess, sys
mdpo, folder = sys.argv[1], sys.argv[2]
policies = json.load(open(f"{folder}/policies.json"))["policies"]
assert len(policies) >= 10, "fewer shipped policies than the table had"
files = sorted(f for f in os.listdir(folder) if f.endswith(".bin"))
assert files == sorted(p["file"] for p in policies), "files without a row, or rows without a file"
failed = []
for p in policies:
    c = p["check"]
    out = subprocess.run([mdpo, "eval", f"{folder}/{p['file']}", "--episodes", str(c["episodes"]),
                          "--seed", str(c["seed"])], capture_output=True, text=True, check=True).stdout
    got = [float(x) for x in re.findall(r"episode \d+: return (\S+)", out)]
    want = sum(c["returns"]) / len(c["returns"])
    mean = sum(got) / len(got)
    # Another kernel (another CPU, or the sanitizer build) rounds differently, and an episode's
    # trajectory then parts from the recorded one: the 3 episodes become new draws of the
    # policy's return. Two means of 3 draws differ by std * sqrt(2/3) in one standard error;
    # allow 4 of them, plus 1% of the return for policies whose episodes barely vary. The std is
    # the larger of the run's 10 episodes' and the 30-episode spread's (SAC Humanoid: 462, 1452).
    std = max(p["eval_10"]["std"], p["spread"]["std"])
    tol = 4 * std * math.sqrt(2 / 3) + 0.01 * abs(want)
    ok = abs(mean - want) <= tol and len(got) == c["episodes"]
    print(f"{p['file']}: {mean:.2f} against {want:.2f} (within {tol:.2f}): "
          f"{'ok' if ok else 'FAILED'}")
    if not ok:
        failed.append(p["file"])
assert not failed, f"{len(failed)} shipped policies off their record: {', '.join(failed)}"
PY
if command -v ffmpeg > /dev/null; then
  "$mdpo" eval "$root/examples/policies/sac__HalfCheetah-v4.bin" --episodes 1 --video "$work/v.mp4" \
    > /dev/null
  [[ -s $work/v.mp4 ]]
fi
echo "shipped policies: ok"
