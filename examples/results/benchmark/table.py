#!/usr/bin/python3
"""Issue 30's table: every task x algorithm at 100k, 300k and 1M env steps, beside the published
SACs at the same budget (anchors.json).

  python3 examples/results/benchmark/table.py [--runs RUNS ...] [--anchors FILE]

RUNS are folders of <algorithm>__<env>__seed<k> runs (default: runs/ beside this file, and
../paper_1m/runs for Walker2d's SAC, MDPO-Tsallis and MDPO-Auto, whose MDPO-Tsallis ran without
issue 31's fix, marked so). Prints markdown: per budget a table whose cell is the mean +- 1.96
std / sqrt(n) of the deterministic evaluation return at that step over the runs that reached it,
with n, and the mean over runs of each run's last 10 evaluations up to it; then the anchors. A
task that ends at 100k (InvertedPendulum, InvertedDoublePendulum, Reacher) shows the anchors at
300k beside its 100k row, said so.
"""
import argparse
import csv
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import stats  # noqa: E402  (scripts/stats.py: the mean and its 95% interval, as aggregate's)

ALGOS = [("sac", "SAC"), ("mdpo-kl", "MDPO-KL"), ("mdpo-tsallis", "MDPO-Tsallis"),
         ("mdpo-auto", "MDPO-Auto")]
TASKS = ["Hopper-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Humanoid-v4", "Swimmer-v4",
         "InvertedPendulum-v4", "InvertedDoublePendulum-v4", "Reacher-v4"]
SHORT = {"InvertedPendulum-v4", "InvertedDoublePendulum-v4", "Reacher-v4"}  # 100k budgets
BUDGETS = [100000, 300000, 1000000]
RUN = re.compile(r"([a-z-]+)__([A-Za-z0-9]+-v\d)__seed(\d+)")


def fail(msg):
    print("table: " + msg, file=sys.stderr)
    sys.exit(2)


def load(folders):
    """{(algo, env): [[(step, return), ...] per run]}, and the runs that came from paper_1m."""
    runs, unfixed = {}, set()
    for folder in folders:
        if not os.path.isdir(folder):
            fail(f"{folder}: no such folder of runs")
        for name in sorted(os.listdir(folder)):
            m = RUN.fullmatch(name)
            if not m or m.group(1) not in dict(ALGOS):
                continue
            try:
                with open(os.path.join(folder, name, "eval.csv")) as f:
                    rows = [(int(r["env_step"]), float(r["return_mean"])) for r in csv.DictReader(f)]
            except (OSError, KeyError, ValueError) as e:
                fail(f"{folder}/{name}/eval.csv: {e}")
            runs.setdefault((m.group(1), m.group(2)), []).append(rows)
            if "paper_1m" in folder and m.group(1) == "mdpo-tsallis":
                unfixed.add((m.group(1), m.group(2)))
    return runs, unfixed


def cell(per_run, budget):
    reached = [r for r in per_run if budget in dict(r)]
    if not reached:
        return "–"
    at = [dict(r)[budget] for r in reached]
    tails = [[v for s, v in r if s <= budget][-10:] for r in reached]
    last10 = [sum(t) / len(t) for t in tails]
    m, ci = stats.mean_ci(at)
    spread = f" ± {ci:.0f}" if len(at) > 1 else ""
    return f"{m:.0f}{spread} (n = {len(at)}) · {sum(last10) / len(last10):.0f}"


def anchor_text(anchors, sources, env, budget):
    got = [a for a in anchors if a["env"] == env and a["budget"] == budget]
    return "; ".join(f"{sources[a['source']]} {a['mean']:g} ± {a['spread']:g}" +
                     (f" ({a['note']})" if a.get("note") else "") for a in got) or "–"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", nargs="+",
                   default=[os.path.join(HERE, "runs"), os.path.join(HERE, "..", "paper_1m", "runs")])
    p.add_argument("--anchors", default=os.path.join(HERE, "anchors.json"))
    a = p.parse_args()
    runs, unfixed = load(a.runs)
    try:
        with open(a.anchors) as f:
            doc = json.load(f)
        anchors, sources = doc["anchors"], doc["sources"]
    except (OSError, ValueError, KeyError) as e:
        fail(f"{a.anchors}: {e}")
    print("Each cell: the mean ± 1.96·std/√n of the deterministic evaluation return at that step "
          "over the runs that reached it (n), then · the mean of each run's last 10 evaluations "
          "up to it. Published SACs at the same budget beside (anchors.json says how each was "
          "measured).\n")
    for budget in BUDGETS:
        head = ["task"] + [n for _, n in ALGOS] + ["published SAC"]
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for env in TASKS:
            if budget > 100000 and env in SHORT:
                continue
            cells = []
            for algo, _ in ALGOS:
                c = cell(runs.get((algo, env), []), budget)
                cells.append(c + (" †" if (algo, env) in unfixed and c != "–" else ""))
            if all(c == "–" for c in cells):
                continue
            at = 300000 if env in SHORT else budget
            text = anchor_text(anchors, sources, env, at)
            if env in SHORT and text != "–":
                text = "at 300k: " + text
            lines.append("| " + " | ".join([env] + cells + [text]) + " |")
        if len(lines) > 2:
            print(f"### At {budget // 1000}k\n" if budget < 1000000 else "### At 1M\n")
            print("\n".join(lines) + "\n")
    if unfixed:
        print("† The paper sweep's MDPO-Tsallis (`../paper_1m`), without issue 31's `--mean-bound "
              "9`; the benchmark's MDPO-Tsallis runs have it.")


if __name__ == "__main__":
    main()
