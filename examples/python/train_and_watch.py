#!/usr/bin/python3
"""Train from Python, plot the learning curve, watch the policy (issue 32's example).

    PYTHONPATH=build/python python3 examples/python/train_and_watch.py [RUN_DIR]

SAC on InvertedPendulum-v4 for 20,000 steps (about a minute on one core): writes the run folder
(the same files as `mdpo train`), RUN_DIR/curve.png and RUN_DIR/policy.mp4, and prints where."""
import os
import sys

import matplotlib
import numpy as np

import mdpo

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    run = sys.argv[1] if len(sys.argv) > 1 else "runs/python_pendulum"
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=0, learning_starts=1000,
                       eval_freq=2000, eval_episodes=5)
    agent.learn(20_000, run_dir=run)

    ev = np.genfromtxt(os.path.join(run, "eval.csv"), delimiter=",", names=True)
    plt.figure(figsize=(5, 3.2))
    plt.plot(ev["env_step"], ev["return_mean"], marker="o")
    plt.fill_between(ev["env_step"], ev["return_mean"] - ev["return_std"],
                     ev["return_mean"] + ev["return_std"], alpha=0.25)
    plt.xlabel("env step")
    plt.ylabel("evaluation return (5 episodes)")
    plt.title("SAC, InvertedPendulum-v4, from Python")
    plt.tight_layout()
    curve = os.path.join(run, "curve.png")
    plt.savefig(curve, dpi=100)

    video = os.path.join(run, "policy.mp4")
    returns = mdpo.load(run).evaluate(episodes=1, video=video, width=320, height=320)
    print(f"last evaluation {ev['return_mean'][-1]:.1f}; one more episode: {returns[0]:.1f}")
    print(f"learning curve: {curve}\nvideo: {video}")


if __name__ == "__main__":
    main()
