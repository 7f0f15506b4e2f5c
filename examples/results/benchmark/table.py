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
300k beside its 100k row, said so. Then the claims of the paper and of MDPO's authors, task by
task at the largest budget both algorithms reached (Welch's interval and the exact permutation
test on each run's last-10 mean), counted over tasks; then each task's cost from cpu.csv.
"""
import argparse
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import stats  # noqa: E402  (scripts/stats.py: the statistics of aggregate's tables)
import sweep_runs  # noqa: E402  (scripts/sweep_runs.py: reads run folders as aggregate does)

ALGOS = [("sac", "SAC"), ("mdpo-kl", "MDPO-KL"), ("mdpo-tsallis", "MDPO-Tsallis"),
         ("mdpo-auto", "MDPO-Auto")]
TASKS = ["Hopper-v4", "HalfCheetah-v4", "Walker2d-v4", "Ant-v4", "Humanoid-v4", "Swimmer-v4",
         "InvertedPendulum-v4", "InvertedDoublePendulum-v4", "Reacher-v4"]
SHORT = {"InvertedPendulum-v4", "InvertedDoublePendulum-v4", "Reacher-v4"}  # 100k budgets
BUDGETS = [100000, 300000, 1000000]
RUN = re.compile(r"([a-z-]+)__([A-Za-z0-9]+-v\d)__seed(\d+)")
# (A, B, who said A beats B or matches it): the MDPO-Auto report calls MDPO-Tsallis "MDPO".
CLAIMS = [("mdpo-auto", "mdpo-tsallis", "the report: MDPO-Auto outperforms off-policy MDPO"),
          ("mdpo-auto", "mdpo-kl", "the report's claim, against MDPO-KL"),
          ("mdpo-auto", "sac", "the report: MDPO-Auto is clearly better than SAC"),
          ("mdpo-tsallis", "sac", "Tomar et al. and the report: MDPO-Tsallis outperforms SAC"),
          ("mdpo-kl", "sac", "Tomar et al.: MDPO-KL is on par with SAC")]


def fail(msg):
    print("table: " + msg, file=sys.stderr)
    sys.exit(2)


def load(folders):
    """{(algo, env): [[(step, return), ...] per run]}, the runs that came from paper_1m, and
    {(algo, env): [(env steps, CPU seconds) per run with a cpu.csv]}: the env steps of cpu.csv's
    processes from the step each started at (a resumed process repeats the steps since the
    checkpoint, which counts as cost)."""
    runs, unfixed, cpu = {}, set(), {}
    for folder in folders:
        if not os.path.isdir(folder):
            fail(f"{folder}: no such folder of runs")
        for name in sorted(os.listdir(folder)):
            m = RUN.fullmatch(name)
            if not m or m.group(1) not in dict(ALGOS):
                continue
            path = os.path.join(folder, name)
            rows = sweep_runs.read_csv(os.path.join(path, "eval.csv"), ("env_step",),
                                       ("return_mean",))
            runs.setdefault((m.group(1), m.group(2)), []).append(
                [(r["env_step"], r["return_mean"]) for r in rows])
            cost = sweep_runs.load_cpu(os.path.join(path, "cpu.csv"), lambda step: True)
            if cost:
                _, steps, secs, _ = cost
                cpu.setdefault((m.group(1), m.group(2)), []).append((steps, secs))
            if "paper_1m" in folder and m.group(1) == "mdpo-tsallis":
                unfixed.add((m.group(1), m.group(2)))
    return runs, unfixed, cpu


def last10(run, budget):
    tail = [v for s, v in run if s <= budget][-10:]
    return sum(tail) / len(tail)


def cell(per_run, budget):
    reached = [r for r in per_run if budget in dict(r)]
    if not reached:
        return "–"
    at = [dict(r)[budget] for r in reached]
    tails = [last10(r, budget) for r in reached]
    m, ci = stats.mean_ci(at)
    spread = f" ± {ci:.0f}" if len(at) > 1 else ""
    return f"{m:.0f}{spread} (n = {len(at)}) · {sum(tails) / len(tails):.0f}"


def compare(runs, a, b, env):
    """A against B on a task at the largest budget both reached with three runs a side (the
    benchmark's seeds), else two, else one, so that a stage-2 run alone at 1M does not displace
    three a side at 300k: the budget, each side's last-10 means, and the verdict with its numbers
    (a test needs two runs a side)."""
    best = None
    for budget in BUDGETS:
        xa = [last10(r, budget) for r in runs.get((a, env), []) if budget in dict(r)]
        xb = [last10(r, budget) for r in runs.get((b, env), []) if budget in dict(r)]
        n = min(len(xa), len(xb), 3)
        if n and (best is None or n >= best[0]):
            best = (n, budget, xa, xb)
    if best is None:
        return None
    _, budget, xa, xb = best
    diff = sum(xa) / len(xa) - sum(xb) / len(xb)
    if len(xa) < 2 or len(xb) < 2:
        return budget, xa, xb, diff, "–", "–", "untested (one run a side)"
    _, half, _ = stats.welch(xa, xb)
    hits, splits = stats.permutation_p(xa, xb)
    p = hits / splits
    verdict = "no difference shown" if p >= 0.05 else ("above" if diff > 0 else "below")
    return (budget, xa, xb, diff, f"{diff - half:+.0f} to {diff + half:+.0f}",
            f"{p:.3f} ({hits}/{splits})", verdict)


def budget_name(budget):
    return f"{budget // 1000}k" if budget < 1000000 else f"{budget // 1000000}M"


def claims(runs, unfixed):
    """The claims, task by task, and over the tasks compared: how many had A's mean above B's
    and how many a difference at p < 0.05 either way."""
    name = dict(ALGOS)
    out = ["### The claims, task by task\n",
           "A against B on each task at the largest budget both reached with three runs a side "
           "(else two, else one), by each run's mean of its last 10 evaluations: A − B, "
           "Welch's 95% interval, the exact two-sided permutation"
           " test's p (the smallest p 3 seeds a side can give is 0.1, 5 against 3 0.036, 5 a "
           "side 0.008), and the verdict at p < 0.05 (one run a side is not tested). So with the "
           "benchmark's 3 seeds a side no verdict can be a difference, whatever the returns: "
           "only Walker2d, with `../paper_1m`'s 5, can show one, and elsewhere Welch's interval "
           "is the one to read (it assumes normal returns). The p are not corrected for the "
           "many tests: with five claims on nine tasks, one in twenty would pass 0.05 by chance.\n"]
    for a, b, who in CLAIMS:
        rows, above, shown = [], 0, []
        for env in TASKS:
            got = compare(runs, a, b, env)
            if got is None:
                continue
            budget, xa, xb, diff, ci, p, verdict = got
            above += diff > 0
            if verdict in ("above", "below"):
                shown.append(f"{verdict} on {env}")
            mark = " †" if unfixed & {(a, env), (b, env)} else ""
            rows.append(f"| {env}{mark} | {budget_name(budget)} | {len(xa)}, {len(xb)} |"
                        f" {diff:+.0f} | {ci} | {p} | {verdict} |")
        out.append(f"**{name[a]} against {name[b]}** ({who}).")
        if not rows:
            out.append(" No task has runs of both yet.\n")
            continue
        out.append(f" {name[a]}'s mean is above on {above} of {len(rows)} tasks; a difference"
                   f" at p < 0.05 on {len(shown)}" + (f" ({', '.join(shown)})" if shown else "")
                   + ".\n")
        out.append("| task | at | n (A, B) | A − B | 95% CI (Welch) | p (permutation) | A is |")
        out.append("|---|---|---|---|---|---|---|")
        out += rows + [""]
    return "\n".join(out)


def costs(cpu):
    """Per task and algorithm: CPU hours per run, over the runs with a cpu.csv, and env steps per
    CPU second (evaluations included)."""
    if not cpu:
        return ""
    out = ["### What each run cost\n",
           "From the runs' cpu.csv (the CPU time of every process a run had, a resumed one's "
           "repeated steps included; a run moved from another machine has it from its move on): "
           "CPU hours per run over the env steps its cpu.csv covers, and env steps per CPU second, "
           "on the machines the benchmark's README names.\n",
           "| task | algorithm | runs | env steps covered per run | CPU hours per run |"
           " env steps per CPU second |", "|---|---|---|---|---|---|"]
    for env in TASKS:
        for algo, label in ALGOS:
            got = cpu.get((algo, env))
            if not got:
                continue
            steps, secs = sum(s for s, _ in got), sum(c for _, c in got)
            rate = f"{steps / secs:.0f}" if secs > 0 else "–"
            out.append(f"| {env} | {label} | {len(got)} | {steps / len(got):,.0f} |"
                       f" {secs / len(got) / 3600:.2f} | {rate} |")
    return "\n".join(out) + "\n"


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
    try:
        runs, unfixed, cpu = load(a.runs)
    except sweep_runs.BadRunFile as e:
        fail(str(e))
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
            print(f"### At {budget_name(budget)}\n")
            print("\n".join(lines) + "\n")
    if unfixed:
        print("† The paper sweep's MDPO-Tsallis (`../paper_1m`), without issue 31's bounds "
              "(`--log-std-max 0 --mean-bound 3 --log-std-min -5`); the benchmark's MDPO-Tsallis "
              "runs have them. On Walker2d with them, `../tsallis_bounded_3` has 5 seeds to 300k: "
              "1274 ± 820 at 300k, 1117 by the last 10 (the floor never binds there).\n")
    print(claims(runs, unfixed))
    print(costs(cpu), end="")


if __name__ == "__main__":
    main()
