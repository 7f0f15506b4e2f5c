"""The tests' view of a run folder: what two runs must share byte for byte."""
import os


def csvs(run):
    """progress.csv without its wall-clock columns (the last two), and eval.csv."""
    with open(os.path.join(run, "progress.csv")) as f:
        progress = [",".join(line.rstrip("\n").split(",")[:-2]) for line in f]
    with open(os.path.join(run, "eval.csv")) as f:
        return progress, f.read()
