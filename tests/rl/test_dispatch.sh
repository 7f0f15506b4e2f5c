#!/usr/bin/env bash
# mdpo starts the best build for this CPU found beside it (mdpo-x86-64-v4, then -v3; rl/main.cpp),
# with the same arguments, and runs itself when there is none or MDPO_NO_DISPATCH=1. The
# variants here are stand-in scripts that say which one ran.
set -uo pipefail
mdpo=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp "$mdpo" "$dir/mdpo"
for level in x86-64-v4 x86-64-v3; do
  printf '#!/bin/sh\necho "%s $*"\n' "$level" > "$dir/mdpo-$level"
  chmod +x "$dir/mdpo-$level"
done
has() { grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -qx "$1"; }
v3=1 v4=1
for f in avx2 fma bmi1 bmi2 movbe f16c; do has $f || v3=0; done
for f in avx512f avx512bw avx512cd avx512dq avx512vl; do has $f || v4=0; done
[[ $v3 == 1 ]] || v4=0
fail=0
expect() {  # expect WANT (first word of the output)
  local got
  got=$("$dir/mdpo" train --help 2>&1 | head -1 | cut -d' ' -f1-3)
  if [[ $got != "$1" ]]; then
    echo "with $(cd "$dir" && ls | tr '\n' ' ')MDPO_NO_DISPATCH=${MDPO_NO_DISPATCH:-}: got [$got], expected [$1]"
    fail=1
  fi
}
self=$(MDPO_NO_DISPATCH=1 "$dir/mdpo" train --help 2>&1 | head -1 | cut -d' ' -f1-3)
if [[ $v4 == 1 ]]; then expect "x86-64-v4 train --help"; fi
rm "$dir/mdpo-x86-64-v4"
if [[ $v3 == 1 ]]; then expect "x86-64-v3 train --help"; fi
MDPO_NO_DISPATCH=1 expect "$self"
rm "$dir/mdpo-x86-64-v3"
expect "$self"
[[ $self == x86-64-* ]] && { echo "mdpo itself printed a variant's line"; fail=1; }
[[ $fail -eq 0 ]] && echo "mdpo: dispatched to the best variant this CPU runs (v3=$v3 v4=$v4)"
exit $fail
