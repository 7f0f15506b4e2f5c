#!/usr/bin/env bash
# The paper's experiment (examples/sweeps/paper.json: SAC, MDPO-Tsallis, MDPO-Auto on
# Walker2d-v4, seeds 0-4, plus the released preset, seeds 0-2; 1M steps), run in the background
# across sessions. EXPERIMENT=paper (its first sweep) ran in two stages: every run reaches
# 300,000 steps before any goes past it. The default, EXPERIMENT=paper-1m, is below.
#
#   examples/run_paper.sh start [JOBS]   pin a binary (first time), run the current stage
#   examples/run_paper.sh pin            only pin the binary (build it now, run later)
#   examples/run_paper.sh stop           SIGTERM: every run checkpoints; start resumes them
#   examples/run_paper.sh pause|continue SIGSTOP / SIGCONT (around a benchmark)
#   examples/run_paper.sh status         each run's state and step
#   examples/run_paper.sh aggregate      figures and tables into examples/results/<experiment>/
#                                        (bf16: comparison.md and 300k/, against the fp32 runs)
#
# EXPERIMENT=bf16 runs examples/sweeps/bf16.json the same way instead (issue 13's learning check:
# 300k steps, so its first stage is all of it), in $HOME/mdpo-bf16, results in
# examples/results/bf16/; each experiment pins its own binary. EXPERIMENT=bf16-backward runs
# examples/sweeps/bf16-backward.json (its follow-up: SAC, seeds 0-4, 300k, bf16 inputs only in the
# backward sweep's products) in $HOME/mdpo-bf16-backward, results beside bf16's.
# EXPERIMENT=paper-auto runs examples/sweeps/paper-auto.json: the paper's MDPO-Auto runs again
# with the floored q-log (the project machine's first paper sweep, pinned before --log-type, ran
# them with the plain log); its results go into examples/results/paper/ beside the paper
# sweep's (aggregate, below).
# EXPERIMENT=tsallis-squash runs examples/sweeps/tsallis-squash.json (issue 12's ablation: the
# paper's MDPO-Tsallis with the released code's squash term, --squash-eps 1e-6, 300k steps),
# results in examples/results/tsallis_squash/ beside the paper sweep's MDPO-Tsallis to 300k.
# EXPERIMENT=released-stochastic runs examples/sweeps/released-stochastic.json (issue 12's ablation
# of the released preset's flat return: its settings spelled out as flags, --exploration
# stochastic instead of its deterministic tanh(mu); seeds 0-2, 300k), results in
# examples/results/released_stochastic/ beside the paper sweep's released-preset runs to 300k.
# EXPERIMENT=paper-1m runs examples/sweeps/paper.json again, on a binary of today's source (its
# products in libxsmm, ~1.3x faster than the first sweep's Eigen; MDPO-Auto floored by default),
# straight to 1M with no stage: stage 1 was done and committed by the first sweep, and the
# sweep's folder does not outlive its machine, so only finished runs are safe (session 9 found
# a new machine and lost every checkpoint). Results in examples/results/paper_1m/. On a new
# machine, start takes the runs committed there as finished (scripts/sweep restore, if the
# pinned commit made them) and runs the others from step 0.
#
# Everything lives in one fixed folder outside the checkout, PAPER_DIR (default
# $HOME/mdpo-$EXPERIMENT), so the next session on the machine resumes it: src/ (the source of the
# experiment's own commit, below, from git archive; its scripts/sweep is the checkout's, copied at
# every start), build/rl/mdpo (the pinned binary: rebuilding the checkout never changes a running
# experiment), sweep/ (the runs, checkpoints included), run.log. The runs use nice 19.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
name=${EXPERIMENT:-paper-1m}
case $name in
  paper | bf16 | bf16-backward | paper-auto | tsallis-squash | released-stochastic | paper-1m) ;;
  *)
    echo "run_paper.sh: EXPERIMENT must be paper, bf16, bf16-backward, paper-auto," \
      "tsallis-squash, released-stochastic or paper-1m, got '$name'" >&2
    exit 2
    ;;
esac
P=${PAPER_DIR:-$HOME/mdpo-$name}
# Each experiment's binary comes from one commit, so that a new machine builds the same one.
case $name in
  paper) pinned=f64b8989cd3accaa9414a6f7267d1c0716af3991 ;;
  paper-auto) pinned=b9735b95cbb579d598d6fc90c718e92ab01adfeb ;;
  bf16) pinned=a70cbf33e20ae376fd95c097d01fd4fa4ca8b5c9 ;;
  bf16-backward) pinned=f4b214883940b6539440b448ef1b42b7ae1db009 ;;
  tsallis-squash) pinned=eea3a47acbfe13183c764c333966be3e15f0216a ;;
  released-stochastic) pinned=9ccba69315c6291fd7904c701e5c6230d384c1c1 ;;
  paper-1m) pinned=bc34d17ddcd8526b1734c134012f3407b5b34e75 ;;
esac
stage1=300000
sweep_file=examples/sweeps/$name.json
[[ $name == paper-1m ]] && sweep_file=examples/sweeps/paper.json

pin() {
  [[ -x $P/build/rl/mdpo ]] && return
  mkdir -p "$P/src"
  git -C "$repo" archive "$pinned" | tar -x -C "$P/src"
  echo "$pinned" > "$P/src/COMMIT"
  cmake -S "$P/src" -B "$P/build" -DMDPO_NATIVE=ON -DMDPO_BUILD_TESTS=OFF -DMDPO_BUILD_BENCH=OFF \
    -DMDPO_GIT_COMMIT="$pinned" > "$P/build.log"
  cmake --build "$P/build" -j"$(nproc)" --target mdpo >> "$P/build.log"
  echo "run_paper.sh: pinned $P/build/rl/mdpo at commit $pinned"
}

rows() { if [[ -f $1 ]]; then wc -l < "$1"; else echo 0; fi; }

# copy_runs PREFIX OUT [FROM TO]: the small outputs (never a checkpoint) of each run folder
# PREFIX*/ into OUT, a run named FROM* renamed TO*. A run that OUT holds further (kept from a
# machine whose sweep folder is gone, and started again here) stays until this one passes it.
copy_runs() {
  local run base
  for run in "$1"*/; do
    [[ -d $run ]] || continue  # no match: the pattern itself
    base=$(basename "$run")
    [[ $# -eq 4 && $base == "$3"* ]] && base=$4${base#"$3"}
    if (($(rows "$run/progress.csv") < $(rows "$2/$base/progress.csv"))); then
      echo "run_paper.sh: $2/$base is further than $run: kept"
      continue
    fi
    mkdir -p "$2/$base"
    for f in config.json progress.csv eval.csv cpu.csv; do
      if [[ -f $run/$f ]]; then cp "$run/$f" "$2/$base/"; fi
    done
  done
}

running() { [[ -f $P/pgid ]] && kill -0 -- "-$(cat "$P/pgid")" 2> /dev/null; }

case ${1:-} in
  start)
    running && { echo "run_paper.sh: already running (process group $(cat "$P/pgid"))"; exit 0; }
    pin
    jobs=${2:-$(nproc)}
    # The checkout's sweep driver (it runs the pinned binary and never touches the numbers):
    # an older pinned source's would lack what came later (restore, settled failures).
    cp "$repo/scripts/sweep" "$P/src/scripts/sweep"
    # The checkout's sweep file too: it names the runs (a run added later, e.g. bf16-backward's
    # MDPO-Auto, joins the experiment); the runs it had keep their places and settings.
    cp "$repo/$sweep_file" "$P/src/$sweep_file"
    cd "$P/src"
    # Stage 1 to 300k, its figures, then stage 2 to the full budget, all in one process group.
    # setsid starts a new session, which a kernel with sched_autogroup gives a CPU share of its
    # own whatever the processes' nice value (measured: runs at nice 19 took 67% of a core each
    # beside a build at nice 0 that got 14%), so the session's autogroup is niced too, from
    # inside it (written from here, it could still be this shell's).
    # On a machine that runs paper-auto too, the paper sweep's stage 2 waits for paper-auto's
    # stage 1 (its stage1_done): the paper's runs all reach 300k before any goes past it.
    wait_for=
    if [[ $name == paper && -d $HOME/mdpo-paper-auto ]]; then
      wait_for=$HOME/mdpo-paper-auto/stage1_done
    fi
    if [[ $name == paper-1m ]]; then
      # Runs finished on an earlier machine (committed) are not run again.
      [[ -d $repo/examples/results/paper_1m/runs ]] &&
        MDPO=$P/build/rl/mdpo scripts/sweep restore "$sweep_file" --dir "$P/sweep" \
          --from "$repo/examples/results/paper_1m/runs" --commit "$pinned" >> "$P/run.log"
      MDPO=$P/build/rl/mdpo setsid nice -n 19 bash -c "
        echo 19 > /proc/self/autogroup 2> /dev/null || true
        scripts/sweep local $sweep_file --dir '$P/sweep' --jobs $jobs" >> "$P/run.log" 2>&1 &
      echo $! > "$P/pgid"
      echo "run_paper.sh: running in $P (process group $!, $jobs jobs); log $P/run.log"
      exit 0
    fi
    MDPO=$P/build/rl/mdpo setsid nice -n 19 bash -c "
      echo 19 > /proc/self/autogroup 2> /dev/null || true
      scripts/sweep local $sweep_file --dir '$P/sweep' --jobs $jobs --until $stage1
      # The stage is done when no run is new or unfinished: a run that failed (diverged: mdpo
      # exits 2 on NaN actions, and again on every retry from its checkpoint) is reported, not
      # waited for (a pinned source from before scripts/sweep settled exit-2 failures retries it
      # at every start: the paper sweep's plain-log seed 4, about 8k steps each time).
      scripts/sweep status $sweep_file --dir '$P/sweep' |
        awk '\$2 == \"new\" || \$2 == \"unfinished\" { left = 1 } END { exit left }' &&
      touch '$P/stage1_done' &&
      scripts/aggregate '$P/sweep' --until $stage1 --out '$P/figures_300k' \
        --budgets 100000,200000,300000 &&
      if [[ -n '$wait_for' && ! -f '$wait_for' ]]; then
        echo 'run_paper.sh: stage 1 done; stage 2 waits for $wait_for (start again then)'
        exit 0
      fi &&
      scripts/sweep local $sweep_file --dir '$P/sweep' --jobs $jobs" >> "$P/run.log" 2>&1 &
    echo $! > "$P/pgid"  # setsid makes the child a group leader: its pid is the group's id
    echo "run_paper.sh: running in $P (process group $!, $jobs jobs); log $P/run.log"
    ;;
  stop)
    running || { echo "run_paper.sh: not running"; exit 0; }
    kill -CONT -- "-$(cat "$P/pgid")"
    kill -TERM -- "-$(cat "$P/pgid")"
    for _ in $(seq 120); do running || break; sleep 1; done
    running && { echo "run_paper.sh: still running after 120 s" >&2; exit 1; }
    echo "run_paper.sh: stopped; every run checkpointed"
    ;;
  pin) pin ;;
  pause) running && kill -STOP -- "-$(cat "$P/pgid")" ;;
  continue) running && kill -CONT -- "-$(cat "$P/pgid")" ;;
  status) MDPO=$P/build/rl/mdpo "$P/src/scripts/sweep" status "$P/src/$sweep_file" --dir "$P/sweep" ;;
  aggregate)
    if [[ $name == bf16 || $name == bf16-backward ]]; then
      out=$repo/examples/results/bf16
      copy_runs "$P/sweep/runs/" "$out/runs"
      # bf16 beside the paper sweep's fp32 runs of the same configs and seeds
      python3 "$out/summary.py" --figure "$out/300k" > "$out/comparison.md"
    elif [[ $name == paper-1m ]]; then
      out=$repo/examples/results/paper_1m
      copy_runs "$P/sweep/runs/" "$out/runs"
      # A settled failure (a diverged run) is kept as one, with mdpo's last line: a new
      # machine's restore settles it too instead of running it again to the same divergence.
      MDPO=$P/build/rl/mdpo "$P/src/scripts/sweep" status "$P/src/$sweep_file" --dir "$P/sweep" |
        while read -r i st code _ dir; do
          [[ $st == failed && $code == 2 && -d $out/runs/$(basename "$dir") ]] || continue
          tail -n 1 "$P/sweep/logs/$i.log" > "$out/runs/$(basename "$dir")/failed"
        done
      "$repo/scripts/aggregate" "$out" --until $stage1 --out "$out/300k" \
        --budgets 100000,200000,300000
      "$repo/scripts/aggregate" "$out" --out "$out/1M" --budgets 100000,300000,500000,1000000
    elif [[ $name == released-stochastic ]]; then
      out=$repo/examples/results/released_stochastic
      copy_runs "$P/sweep/runs/" "$out/runs"
      # the paper sweep's released-preset runs (deterministic exploration), the same seeds
      copy_runs "$repo/examples/results/paper/runs/mdpo-auto-released__" "$out/runs"
      "$repo/scripts/aggregate" "$out" --until $stage1 --out "$out" --budgets 100000,200000,300000
    elif [[ $name == tsallis-squash ]]; then
      out=$repo/examples/results/tsallis_squash
      copy_runs "$P/sweep/runs/" "$out/runs"
      # the paper sweep's MDPO-Tsallis (exact squash term), the same seeds, to 300k
      copy_runs "$repo/examples/results/paper/runs/mdpo-tsallis__" "$out/runs"
      "$repo/scripts/aggregate" "$out" --until $stage1 --out "$out" --budgets 100000,200000,300000
    else
      # One table of the paper's runs: the paper sweep's, with its plain-log MDPO-Auto runs
      # renamed mdpo-auto-plain-log, and paper-auto's floored MDPO-Auto runs as mdpo-auto.
      out=$repo/examples/results/paper
      paper=$HOME/mdpo-paper auto=$HOME/mdpo-paper-auto
      [[ -n ${PAPER_DIR:-} && $name == paper ]] && paper=$PAPER_DIR
      [[ -n ${PAPER_DIR:-} && $name == paper-auto ]] && auto=$PAPER_DIR
      copy_runs "$paper/sweep/runs/" "$out/runs" mdpo-auto__ mdpo-auto-plain-log__
      [[ -d $auto/sweep ]] && copy_runs "$auto/sweep/runs/" "$out/runs"
      "$repo/scripts/aggregate" "$out" --until $stage1 --out "$out/300k" \
        --budgets 100000,200000,300000
      "$repo/scripts/aggregate" "$out" --out "$out/1M" --budgets 100000,300000,500000,1000000
    fi
    ;;
  *) sed -n 2,20p "$0" >&2; exit 2 ;;
esac
