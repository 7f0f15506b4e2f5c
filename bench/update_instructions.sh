#!/usr/bin/env bash
# Instructions per update of two mdpo binaries, counted by valgrind's callgrind (issue 31: the
# diagnostics must not move the update's cost by more than 1%; this VM has no hardware counters
# and its timings vary by +-5%). Each binary runs Hopper-v4 twice from the same seed, 2,000 random
# steps with and without 20 updates after them; the difference over 20 is one update with its env
# step. Valgrind cannot run AVX-512: build both for x86-64-v3, e.g.
#   cmake -S SRC -B SRC/b3 -DMDPO_NATIVE=OFF -DMDPO_ISA_VARIANTS=OFF -DMDPO_PYTHON=OFF \
#     -DCMAKE_CXX_FLAGS=-march=x86-64-v3 -DMDPO_BUILD_TESTS=OFF -DMDPO_BUILD_BENCH=OFF
#   bench/update_instructions.sh OLD/b3/rl/mdpo NEW/b3/rl/mdpo [CONFIG...]
# A CONFIG without a slash is a file of examples/paper/. Both binaries must accept it: the
# MDPO-Tsallis preset has --mean-bound 9 since issue 31's fix, which older binaries lack, so give
# them the earlier preset (git show 9a856e7:examples/paper/mdpo_tsallis.json > /tmp/t.json).
# About 4 minutes per binary and config (an update is some 5 s under callgrind).
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=$2
shift 2
configs=("$@")
[[ ${#configs[@]} -gt 0 ]] || configs=(mdpo_tsallis.json sac.json)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ir() {  # ir BINARY CONFIG TOTAL: callgrind's total instruction count of the run
  local config=$2
  [[ $config == */* ]] || config=examples/paper/$config
  rm -rf "$work/run"
  valgrind --tool=callgrind --callgrind-out-file="$work/cg" "$1" train \
    --config "$config" --env Hopper-v4 --seed 0 --threads 1 --learning-starts 2000 \
    --total-timesteps "$3" --eval-freq 100000 --log-freq 100 --checkpoint-freq 100000 \
    --run-dir "$work/run" > /dev/null 2>&1
  awk '/^(summary|totals):/ {print $2; exit}' "$work/cg"
}
for cfg in "${configs[@]}"; do
  declare -A per
  for b in old new; do
    bin=${!b}
    per[$b]=$(( ($(ir "$bin" "$cfg" 2020) - $(ir "$bin" "$cfg" 2000)) / 20 ))
  done
  echo "$cfg: old ${per[old]}, new ${per[new]} instructions per update," \
    "new/old $(echo "scale=5; ${per[new]} / ${per[old]}" | bc)"
done
