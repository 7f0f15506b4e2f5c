#!/usr/bin/env bash
# cmake/GitCommit.cmake, run at every build: a checkout's commit (12 hex digits), "-dirty" when a
# tracked file differs from it, the fallback outside a checkout; the header is rewritten only
# when its text changes. And the built mdpo records the header's commit in config.json.
#   tests/rl/test_git_commit.sh MDPO_BINARY GENERATED_HEADER
set -euo pipefail
mdpo=$1 header=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "git commit: $*"; exit 1; }
gen() { cmake -DSRC="$1" -DOUT="$work/out.hpp" -DFALLBACK="${2:-}" -P "$root/cmake/GitCommit.cmake"; }
said() { sed -n 's/^#define MDPO_GIT_COMMIT "\(.*\)"$/\1/p' "$work/out.hpp"; }

repo=$work/repo
git init -q "$repo"
echo one > "$repo/file"
git -C "$repo" add file
git -C "$repo" -c user.name=t -c user.email=t@t commit -qm one
gen "$repo"
[[ $(said) == $(git -C "$repo" rev-parse --short=12 HEAD) ]] || fail "clean: '$(said)'"
touch -d '2000-01-01' "$work/out.hpp"
gen "$repo"  # the same text: not rewritten, so nothing recompiles
[[ $(stat -c %Y "$work/out.hpp") == $(date -d '2000-01-01' +%s) ]] || fail "rewritten unchanged"
echo untracked > "$repo/new"  # untracked files do not make a build dirty
gen "$repo"
[[ $(said) == $(git -C "$repo" rev-parse --short=12 HEAD) ]] || fail "untracked: '$(said)'"
echo two > "$repo/file"
gen "$repo"
[[ $(said) == "$(git -C "$repo" rev-parse --short=12 HEAD)-dirty" ]] || fail "edited: '$(said)'"
git -C "$repo" -c user.name=t -c user.email=t@t commit -qam two  # a commit after the configure
gen "$repo"
[[ $(said) == $(git -C "$repo" rev-parse --short=12 HEAD) ]] || fail "new commit: '$(said)'"
mkdir "$work/archive"
gen "$work/archive" 0123456789abcdef0123456789abcdef01234567
[[ $(said) == 0123456789abcdef0123456789abcdef01234567 ]] || fail "archive: '$(said)'"
gen "$work/archive"
[[ $(said) == unknown ]] || fail "no commit at all: '$(said)'"
mkdir "$repo/unpacked"  # an archive unpacked inside another checkout: not that one's commit
gen "$repo/unpacked" 0123456789abcdef0123456789abcdef01234567
[[ $(said) == 0123456789abcdef0123456789abcdef01234567 ]] || fail "inside a checkout: '$(said)'"

# The binary says what its build's header says.
want=$(sed -n 's/^#define MDPO_GIT_COMMIT "\(.*\)"$/\1/p' "$header")
"$mdpo" train --algo sac --env InvertedPendulum-v4 --total-timesteps 200 --learning-starts 100 \
  --eval-freq 200 --eval-episodes 1 --hidden 8,8 --seed 0 --threads 1 --run-dir "$work/run" > /dev/null 2>&1 ||
  fail "train failed"
got=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mdpo']['git_commit'])" \
  "$work/run/config.json")
[[ -n $want && $got == "$want" ]] || fail "config.json says '$got', the build's header '$want'"
echo "git commit: read at build time, -dirty, fallback, not rewritten; config.json has it"
