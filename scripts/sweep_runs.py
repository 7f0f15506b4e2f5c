"""Reads the run folders of a sweep (runs/<algorithm>__<env>[__<override>]__seed<k>): their
eval.csv, progress.csv, cpu.csv and `failed` files, for scripts/aggregate and the benchmark's
table.py. A file that cannot be read raises BadRunFile, whose message names it and the line."""

import csv
import math
import os
import re
from collections import defaultdict


class BadRunFile(Exception):
    pass


def fail(msg):
    raise BadRunFile(msg)


def read_csv(path, ints=(), floats=(), optional=()):
    """The rows of a run's CSV with the named columns parsed (an optional one may be empty:
    None). A missing column, or a value that is not a finite number, is a one-line error naming
    the file and line: a run's file cut short or edited by hand."""
    kinds = [(c, int, False) for c in ints] + [(c, float, False) for c in floats]
    kinds += [(c, float, True) for c in optional]
    rows = []
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            for col, _, may_be_empty in kinds:
                if not may_be_empty and col not in (reader.fieldnames or []):
                    fail(f"{path}: no {col} column")
            for line, r in enumerate(reader, start=2):
                for col, kind, may_be_empty in kinds:
                    v = r.get(col)
                    if may_be_empty and not v:
                        r[col] = None
                        continue
                    if v is None:
                        fail(f"{path} line {line}: cut short, no {col}")
                    try:
                        r[col] = kind(v)
                    except ValueError:
                        r[col] = None
                    if r[col] is None or not math.isfinite(r[col]):
                        fail(f"{path} line {line}: {col} is not a finite number: {v!r}")
                rows.append(r)
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return rows


def tag_of(folder):
    """The group name another results folder's runs get (--with): the folder's own name."""
    return os.path.basename(os.path.normpath(folder))


def run_folders(sweep_dir, also):
    """(path, algo, env, override, seed) of each run folder in sweep_dir/runs, then of those of
    each (folder, algorithms) in `also` whose algorithm is listed, with the folder's name as
    their override (so that they are drawn and tested as a group of their own)."""
    out = []
    for d, algos, tag in [(sweep_dir, None, "")] + [(d, a, tag_of(d)) for d, a in also]:
        runs = os.path.join(d, "runs")
        if not os.path.isdir(runs):
            fail(f"{runs}: no runs folder")
        for name in sorted(os.listdir(runs)):
            m = re.fullmatch(r"(.+?)__(.+?)(?:__(.+))?__seed(\d+)", name)
            if not m or (algos is not None and m.group(1) not in algos):
                continue
            over = ", ".join(x for x in (m.group(3) or "", tag) if x)
            out.append((os.path.join(runs, name), m.group(1), m.group(2), over, int(m.group(4))))
    return out


def load(sweep_dir, until, also=()):
    """{(algo, env, override): {seed: {"eval": [(step, ret)], "coef": [(step, c)],
    "time": (step, seconds)}}}, the runs with at least one evaluation, up to step `until` (0:
    all); `also`: [(results folder, algorithms)] read beside (run_folders)."""
    keep = lambda step: until <= 0 or step <= until
    groups = defaultdict(dict)
    runs = os.path.join(sweep_dir, "runs")
    for path, algo, env, over, seed in run_folders(sweep_dir, also):
        if not os.path.exists(os.path.join(path, "eval.csv")):
            continue
        ev = [(r["env_step"], r["return_mean"])
              for r in read_csv(os.path.join(path, "eval.csv"), ("env_step",), ("return_mean",))
              if keep(r["env_step"])]
        if not ev:  # stopped before its first evaluation: nothing to aggregate
            continue
        coef, time, spike, spikes = [], None, None, None
        if os.path.exists(os.path.join(path, "progress.csv")):
            rows = [r for r in read_csv(os.path.join(path, "progress.csv"), ("env_step",),
                                        optional=("lambda", "alpha", "time_s", "critic_loss",
                                                  "critic_loss_max"))
                    if keep(r["env_step"])]
            spike = {after: largest_critic_loss(rows, after) for after in SPIKES_AFTER}
            spikes = {after: spike_windows(rows, after) for after in SPIKES_AFTER}
            # MDPO's or SAC's; the first rows, logged before the first update, have neither
            col = "lambda" if any(r["lambda"] is not None for r in rows) else "alpha"
            coef = [(r["env_step"], r[col]) for r in rows if r[col] is not None]
            if rows and rows[-1]["time_s"] is not None:
                time = (rows[-1]["env_step"], rows[-1]["time_s"])
        groups[(algo, env, over)][seed] = {"eval": ev, "coef": coef, "time": time, "spike": spike,
                                           "spikes": spikes, "diverged": diverged(path, until),
                                           "cpu": load_cpu(os.path.join(path, "cpu.csv"), keep)}
    if not groups:
        fail(f"{runs}: no run with an evaluation")
    return groups


SPIKE_AFTER = 100_000  # issue 31's count: the first updates' transient is not counted
# Also counted from 20k, 10,000 updates into a run learning from 10k: the initial policy's
# transient is over by then (MDPO-Tsallis Humanoid: 3.4e5 at 11k, below 1e4 from 12k), and a run
# whose budget is 100k (the pendulums, Reacher) has windows to count.
SPIKES_AFTER = (20_000, SPIKE_AFTER)


def largest_critic_loss(rows, after_step=SPIKE_AFTER):
    """(the largest critic loss after after_step, whether it is one update's) of a run's
    progress rows: the window maxima where the file has them (critic_loss_max), else the window
    means, which can hide a one-update spike by a factor of the window's updates."""
    after = [r for r in rows if r["env_step"] > after_step]
    top = [r["critic_loss_max"] for r in after if r["critic_loss_max"] is not None]
    if top:
        return max(top), True
    means = [r["critic_loss"] for r in after if r["critic_loss"] is not None]
    return (max(means), False) if means else None


SPIKE_LEVEL = 1e4  # a critic-loss spike (issue 31): the losses of healthy runs stay below 30


def spike_windows(rows, after_step=SPIKE_AFTER):
    """How many progress windows after after_step had a critic loss above SPIKE_LEVEL (or not
    finite): by each window's largest update where the file has it, else by its mean."""
    def loss(r):
        return r["critic_loss_max"] if r.get("critic_loss_max") is not None else r["critic_loss"]
    return sum(1 for r in rows if r["env_step"] > after_step and loss(r) is not None
               and not loss(r) <= SPIKE_LEVEL)


def diverged(path, until=0):
    """Whether a run settled as failed because a quantity turned NaN or infinite (mdpo's exit 2:
    its `failed` file names it and the step), by step `until` if given (a stage's figures)."""
    try:
        with open(os.path.join(path, "failed")) as f:
            line = f.read()
    except OSError:
        return False
    if re.search(r"\bis (nan|infinite)\b", line) is None:
        return False
    step = re.match(r"mdpo: step (\d+):", line)
    return until <= 0 or step is None or int(step.group(1)) <= until


def load_cpu(path, keep):
    """(first step covered, env steps covered, CPU seconds, last step covered) of the processes
    in a run's cpu.csv (scripts/sweep writes it: one row per process) that ended by the kept
    step; None without. A row from step 0 below one that ended later begins another attempt (a
    run that a later stage ran again from step 0); of the attempts, the one whose kept
    processes reach furthest counts (the first of two that reach as far), so that a stage keeps
    the time it was committed with and no step is counted twice."""
    if not os.path.exists(path):
        return None
    attempts = []
    for r in read_csv(path, ("start_step", "end_step"), ("cpu_s",)):
        if not attempts or r["start_step"] == 0 < attempts[-1][-1]["end_step"]:
            attempts.append([])
        attempts[-1].append(r)
    kept = [a for a in ([r for r in a if keep(r["end_step"])] for a in attempts) if a]
    if not kept:
        return None
    rows = max(kept, key=lambda a: a[-1]["end_step"])  # the first of the furthest
    return (rows[0]["start_step"], sum(r["end_step"] - r["start_step"] for r in rows),
            sum(r["cpu_s"] for r in rows), rows[-1]["end_step"])
