# The table of README.md from the runs in runs/ (those that reached 20k steps): python3 summary.py
import csv, os, sys, collections
root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "runs")
rows = collections.defaultdict(dict)
for name in sorted(os.listdir(root)):
    algo, env, seed = name.split("__")
    if algo.endswith(("-40k", "-lambda1")):
        continue  # other budgets and settings: in README.md's text
    seed = int(seed.replace("seed", ""))
    d = os.path.join(root, name)
    ev = list(csv.DictReader(open(os.path.join(d, "eval.csv"))))
    pr = list(csv.DictReader(open(os.path.join(d, "progress.csv"))))
    if not ev or int(ev[-1]["env_step"]) < 20000:
        continue  # unfinished
    first = next((int(r["env_step"]) for r in ev if float(r["return_mean"]) >= 900), None)
    coef = "lambda" if "lambda" in pr[0] else "alpha"
    at = {int(r["env_step"]): r for r in pr}
    rows[algo][seed] = (first, max(float(r["return_mean"]) for r in ev), float(at[10000][coef]), float(at[20000][coef]), float(at[20000]["entropy"]))
order = ["sac", "mdpo-kl", "mdpo-kl-m1", "mdpo-tsallis", "mdpo-auto", "mdpo-auto-m1", "mdpo-auto-released", "mdpo-auto-noreg", "mdpo-auto-m1-noreg"]
print("| run | seeds reaching 900 within 20k | step of 900 per seed (– never) | best return per seed | alpha/lambda at 10k → 20k (mean over seeds) | entropy at 20k |")
print("|---|---|---|---|---|---|")
for a in order:
    if a not in rows: continue
    r = rows[a]; seeds = sorted(r)
    n = sum(1 for s in seeds if r[s][0] is not None)
    steps = ", ".join(f"s{s}: " + (f"{r[s][0]//1000}k" if r[s][0] else "–") for s in seeds)
    best = ", ".join(f"{r[s][1]:.0f}" for s in seeds)
    c10 = sum(r[s][2] for s in seeds) / len(seeds); c20 = sum(r[s][3] for s in seeds) / len(seeds)
    h = sum(r[s][4] for s in seeds) / len(seeds)
    print(f"| {a} | {n} of {len(seeds)} | {steps} | {best} | {c10:.4f} → {c20:.4f} | {h:.2f} |")
