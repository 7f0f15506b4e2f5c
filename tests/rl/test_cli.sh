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
                                        evaluate a saved policy deterministically"
expect 2 "mdpo: unknown command 'fly'" fly
expect 2 "mdpo: unknown flag --bogus (see mdpo train --help)" train --bogus 1
expect 2 "mdpo: --gamma: expected a finite number, got 'nan'" train --gamma nan
expect 2 "mdpo: unknown environment 'Foo-v1' (known: Walker2d-v4, Hopper-v4, HalfCheetah-v4, Ant-v4, Humanoid-v4, Swimmer-v4, InvertedPendulum-v4, InvertedDoublePendulum-v4, Reacher-v4)" \
  train --env Foo-v1 --run-dir /tmp/mdpo_cli_unused
expect 2 "mdpo: --resume: needs --run-dir" train --resume
expect 1 "mdpo: /nonexistent/policy.bin: cannot open: No such file or directory" eval /nonexistent/policy.bin
expect 2 "mdpo: --episodes: expected a non-negative integer, got 'x'" eval /tmp --episodes x
"$mdpo" train --help | grep -q -- "--old-policy-interval V" || { echo "train --help lacks a flag"; fail=1; }
[[ $fail -eq 0 ]] && echo "mdpo CLI: every bad input gave its one-line error"
exit $fail
