#!/usr/bin/env bash
# "first" orders the local runner within a seed: with one job, the runs finish seed by seed, the
# named tasks first in the named order, then the rest in the manifest's order (a bad "first":
# test_local.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/common.sh" "$1" "$2"
cat > "$work/first.json" <<'JSON'
{"algorithms": {"sac": ["--algo", "sac"]},
 "envs": ["InvertedPendulum-v4", "Reacher-v4", "InvertedDoublePendulum-v4"],
 "seeds": [0, 1],
 "first": ["InvertedDoublePendulum-v4", "Reacher-v4"],
 "args": ["--total-timesteps", "600", "--learning-starts", "500", "--eval-freq", "600",
          "--eval-episodes", "1", "--hidden", "16,16"]}
JSON
sweep local "$work/first.json" --dir "$work/sweep" --jobs 1 > "$work/log" 2>&1
# The order the runs ended in, by their status files' modification times.
got=$(cd "$work/sweep" && for i in status/*; do
        echo "$(stat -c %.9Y "$i") $(sed -n "$(( ${i#status/} + 1 ))p" manifest.txt)"; done |
      sort -n | sed 's|.*/runs/\([^ ]*\).*|\1|')
want="sac__InvertedDoublePendulum-v4__seed0
sac__Reacher-v4__seed0
sac__InvertedPendulum-v4__seed0
sac__InvertedDoublePendulum-v4__seed1
sac__Reacher-v4__seed1
sac__InvertedPendulum-v4__seed1"
[[ $got == "$want" ]] || fail "runs ended in the order $got"
grep -q "^sweep: first sac__InvertedDoublePendulum-v4__seed0, sac__Reacher-v4__seed0, " \
  "$work/log" || fail "the runner did not say which runs come first: $(cat "$work/log")"

echo "PASS"
