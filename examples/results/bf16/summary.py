#!/usr/bin/python3
"""Issue 13's learning check: Walker2d-v4 SAC and MDPO-Auto, --precision bf16 and bf16-backward,
against the paper sweep's fp32 runs of the same configs and seeds (at each budget, the seeds
whose low-precision run reached it), at 100k, 200k and 300k env steps.

  python3 examples/results/bf16/summary.py [--bf16 RUNS] [--fp32 RUNS] [--figure DIR]

RUNS are folders of <algorithm>__Walker2d-v4__seed<k> runs (defaults: runs/ beside this file,
and examples/results/paper/runs). Prints a markdown table: mean +- 1.96 std / sqrt(n) of the
deterministic evaluation return at each budget over the seeds that reached it, and whether the
two precisions lie within each other's 95% intervals (each mean inside the other's interval).
--figure DIR also draws both on one plot, through scripts/aggregate, into DIR.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import stats  # noqa: E402  (scripts/stats.py: the mean and its 95% interval, as aggregate's)
# (fp32 runs, low-precision runs, precision). The bf16 check's MDPO-Auto runs come from a binary
# before --log-type, so they take the plain log: the paper sweep's first MDPO-Auto runs, which did
# too (committed as mdpo-auto-plain-log), are their fp32 twins, not the floored q-log runs that
# replaced them.
# The bf16-backward check's MDPO-Auto runs (a later binary) take the floored q-log, as paper-auto's
# runs, committed as mdpo-auto, did.
ALGOS = [("sac", "sac-bf16", "bf16"), ("mdpo-auto-plain-log", "mdpo-auto-bf16", "bf16"),
         ("sac", "sac-bf16-backward", "bf16-backward"),
         ("mdpo-auto", "mdpo-auto-bf16-backward", "bf16-backward")]
BUDGETS = [100000, 200000, 300000]


def run_dir(root, algo, seed):
    return os.path.join(root, f"{algo}__Walker2d-v4__seed{seed}")


def twin_seeds(bf16, algo_bf16):
    """The seeds with a bf16 run (each compares to its own fp32 twin), from the run folders."""
    prefix = f"{algo_bf16}__Walker2d-v4__seed"
    names = os.listdir(bf16) if os.path.isdir(bf16) else []
    return sorted(int(n[len(prefix):]) for n in names
                  if n.startswith(prefix) and n[len(prefix):].isdigit() and
                  os.path.isdir(os.path.join(bf16, n)))


def returns_at(path):
    """{env_step: mean evaluation return} of one run's eval.csv ({} if it has none yet)."""
    f = os.path.join(path, "eval.csv")
    if not os.path.exists(f):
        return {}
    with open(f, newline="") as fh:
        return {int(r["env_step"]): float(r["return_mean"]) for r in csv.DictReader(fh)}


def cell(xs):
    if not xs:
        return "–", None
    m, h = stats.mean_ci(xs)
    h = h if len(xs) > 1 else float("nan")  # one seed has no interval, and no verdict
    return (f"{m:.0f} ± {h:.0f} (n = {len(xs)})" if len(xs) > 1 else f"{m:.0f} (n = 1)"), (m, h)


def verdict(a, b):
    if a is None or b is None or math.isnan(a[1]) or math.isnan(b[1]):
        return "–"
    inside = abs(a[0] - b[0]) <= min(a[1], b[1])
    overlap = abs(a[0] - b[0]) <= a[1] + b[1]
    return "yes" if inside else ("intervals overlap, means not inside" if overlap else "**no**")


def figure(bf16, fp32, out):
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "runs"))
        for algo, algo_bf16, precision in ALGOS:
            for seed in twin_seeds(bf16, algo_bf16):
                for src, tag in ((run_dir(fp32, algo, seed), "fp32"),
                                 (run_dir(bf16, algo_bf16, seed), precision)):
                    link = run_dir(os.path.join(tmp, "runs"), f"{algo}-{tag}", seed)
                    if os.path.exists(os.path.join(src, "eval.csv")) and not os.path.exists(link):
                        os.symlink(src, link)  # an fp32 run twins both of SAC's precisions
        subprocess.run([os.path.join(REPO, "scripts", "aggregate"), tmp, "--until", "300000",
                        "--out", out, "--budgets", ",".join(map(str, BUDGETS))], check=True,
                       stdout=subprocess.DEVNULL)  # it writes its own results.md


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bf16", default=os.path.join(HERE, "runs"))
    p.add_argument("--fp32", default=os.path.join(REPO, "examples", "results", "paper", "runs"))
    p.add_argument("--figure", help="also draw both precisions into this folder")
    a = p.parse_args()
    for d in (a.bf16, a.fp32):
        if not os.path.isdir(d):
            sys.exit(f"summary.py: {d}: no such folder")
    print("| algorithm | precision | env steps | fp32 | that precision |"
          " within each other's 95% interval |")
    print("|---|---|---|---|---|---|")
    for algo, algo_bf16, precision in ALGOS:
        seeds = twin_seeds(a.bf16, algo_bf16)
        fp = [returns_at(run_dir(a.fp32, algo, s)) for s in seeds]
        bf = [returns_at(run_dir(a.bf16, algo_bf16, s)) for s in seeds]
        for budget in BUDGETS:
            # The seeds whose bf16 run reached the budget, and their fp32 twins.
            pairs = [(f, b) for f, b in zip(fp, bf) if budget in b]
            f_text, f = cell([f[budget] for f, _ in pairs if budget in f])
            b_text, b = cell([b[budget] for _, b in pairs])
            print(f"| {algo} | {precision} | {budget // 1000}k | {f_text} | {b_text} |"
                  f" {verdict(f, b)} |")
    if a.figure:
        figure(a.bf16, a.fp32, a.figure)


if __name__ == "__main__":
    main()
