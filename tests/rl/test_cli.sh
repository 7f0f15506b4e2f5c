#!/usr/bin/env bash
# The mdpo command's answers to bad input: one line on stderr, exit status 2 (1 for a bad file).
set -uo pipefail
mdpo=$1
fail=0
expect() {  # expect STATUS "STDERR LINE" ARGS...
  local want_status=$1 want=$2
  shift 2
  local err status
  err=$("$mdpo" "$@" 2>&1 >/dev/null)
  status=$?
  if [[ $status -ne $want_status || "$err" != "$want" ]]; then
    echo "mdpo $*: got status $status and [$err], expected $want_status and [$want]"
    fail=1
  fi
}
expect 2 "usage: mdpo train [--flag value ...]   train an agent (mdpo train --help lists the flags)
       mdpo eval RUN_DIR|FILE [--episodes K] [--seed S]
                 [--video FILE.mp4] [--gif FILE.gif] [--frame FILE.png] [--width W]
                 [--height H] [--camera NAME] [--video-length FRAMES]
                                        evaluate a saved policy deterministically; the
                                        episodes as a video (480x480, the task's camera),
                                        --frame: the last frame as a still"
expect 2 "mdpo: unknown command 'fly'" fly
expect 2 "mdpo: unknown flag --bogus (see mdpo train --help)" train --bogus 1
expect 2 "mdpo: --gamma: expected a finite number, got 'nan'" train --gamma nan
expect 2 "mdpo: unknown environment 'Foo-v1' (known: Walker2d-v4, Hopper-v4, HalfCheetah-v4, Ant-v4, Humanoid-v4, Swimmer-v4, InvertedPendulum-v4, InvertedDoublePendulum-v4, Reacher-v4)" \
  train --env Foo-v1 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --resume: needs --run-dir" train --resume
expect 1 "mdpo: /nonexistent/policy.bin: cannot open: No such file or directory" eval /nonexistent/policy.bin
expect 2 "mdpo: --episodes: expected a non-negative integer, got 'x'" eval /tmp --episodes x
expect 2 "mdpo: --episodes: must be in [1, 1000000]" eval /tmp --episodes 1000000000000
expect 2 "mdpo: --seed: expected a non-negative integer, got '99999999999999999999'" eval /tmp --seed 99999999999999999999
expect 2 "mdpo: --eval-episodes: must be at most 1000000" train --eval-episodes 4294967297 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --batch-size: must not exceed --buffer-size" train --buffer-size 100 --run-dir /tmp/mdpo_cli_unused

expect 2 "mdpo: --buffer-size 10000000000: the replay buffer needs 1043.1 GiB, this machine has $(awk '/MemTotal/{printf "%.1f", $2 / 1048576}' /proc/meminfo)" \
  train --env Hopper-v4 --buffer-size 10000000000 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --lambda: is MDPO's coefficient; SAC's is --alpha" train --algo sac --lambda 0.3 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --lambda: expected a finite number, got 'garbage'" train --algo sac --lambda garbage --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --alpha: is SAC's coefficient; MDPO's is --lambda" train --algo mdpo --alpha 0.1 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --tsallis-q: needs --bregman tsallis (kl is q = 1)" train --algo mdpo --tsallis-q 1.5 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --preset mdpo-auto-released sets --bregman kl; drop the other value given" train --preset mdpo-auto-released --bregman tsallis --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --config: needs a file name" train --config ''
expect 2 "mdpo: --config .: is a folder, not a JSON file" train --config .

# Resuming with other settings: refused, each differing key named with both values; the allowed
# ones are recorded in config.json.
run=$(mktemp -d)/run
"$mdpo" train --algo sac --env InvertedPendulum-v4 --total-timesteps 300 --learning-starts 100 \
  --eval-freq 300 --eval-episodes 1 --hidden 16,16 --batch-size 32 --seed 11 --run-dir "$run" > /dev/null 2>&1
before=$(cat "$run/progress.csv" "$run/eval.csv" | md5sum)
expect 2 "mdpo: --resume: these flags differ from the run's config.json: seed (saved 11, given 99), gamma (saved 0.99, given 0.5); only total-timesteps, threads, checkpoint-freq, keep-checkpoints and capture-video may change on resume" \
  train --run-dir "$run" --resume --gamma 0.5 --seed 99
[[ $(cat "$run/progress.csv" "$run/eval.csv" | md5sum) == "$before" ]] || { echo "a refused resume changed the CSVs"; fail=1; }
"$mdpo" train --run-dir "$run" --resume --total-timesteps 400 > /dev/null 2>&1 || { echo "raising --total-timesteps on resume failed"; fail=1; }
grep -q '"total-timesteps: 300 -> 400"' "$run/config.json" || { echo "config.json does not record the change"; fail=1; }
grep -q '"total-timesteps": 400' "$run/config.json" || { echo "config.json keeps the old budget"; fail=1; }
rm -rf "$(dirname "$run")"

# A diverged run (non-finite losses) exits 2 like bad input: scripts/sweep does not retry it.
run=$(mktemp -d)/run
err=$("$mdpo" train --algo sac --env InvertedPendulum-v4 --total-timesteps 1500 --learning-starts 100 \
  --q-lr 1e30 --hidden 16,16 --batch-size 32 --eval-freq 500 --checkpoint-freq 500 \
  --run-dir "$run" 2>&1 >/dev/null)
status=$?
[[ $status -eq 2 && $err =~ ^mdpo:\ step\ [0-9]+:\ the\ .*\ is\ (nan|infinite)\;\ stopped ]] ||
  { echo "a diverged run: got status $status and [$err]"; fail=1; }
rm -rf "$(dirname "$run")"

# The help whole first: grep -q stops reading at its match, and under pipefail mdpo's SIGPIPE
# on the rest of the help would fail the line (seen under load).
help=$("$mdpo" train --help)
grep -q -- "--old-policy-interval V" <<< "$help" || { echo "train --help lacks a flag"; fail=1; }
[[ $fail -eq 0 ]] && echo "mdpo CLI: every bad input gave its one-line error"
exit $fail
