"""Agent.learn on a user's own Python env, callbacks, save, and Ctrl-C (issue 32)."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import mdpo
from point_mass import PointMass
from run_csvs import csvs

FAST = dict(learning_starts=500, hidden=[32, 32], batch_size=64, eval_freq=1000,
            eval_episodes=5, log_freq=250, checkpoint_freq=1000)
HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sac_learns_a_pure_python_point_mass(tmp_path, seed):
    """Standing still returns -31.9 (200 episodes), the straight path about -4: every seed must
    pass -10 after 8000 steps (seeds 0-5 gave -4.5, -0.7, -4.8, -5.4, -2.4, -4.5 when this was
    written; at 4000 steps already -2.2 to -8.5)."""
    agent = mdpo.Agent("sac", env=PointMass(), seed=seed, **FAST)
    agent.learn(8000, run_dir=str(tmp_path / "run"))
    assert np.mean(agent.last_eval) > -10, agent.last_eval
    env = PointMass()  # the policy drives a fresh copy from Python as well
    obs, _ = env.reset(seed=99)
    ret, done = 0.0, False
    while not done:
        obs, r, term, trunc, _ = env.step(agent.predict(obs))
        ret += r
        done = term or trunc
    assert ret > -15


def test_a_python_env_run_resumed_equals_one_never_stopped(tmp_path):
    once, twice = str(tmp_path / "once"), str(tmp_path / "twice")
    mdpo.Agent("sac", env=PointMass(), seed=3, **FAST).learn(2000, run_dir=once)
    agent = mdpo.Agent("sac", env=PointMass(), seed=3, **FAST)
    agent.learn(1325, run_dir=twice)  # its last checkpoint has the env mid-episode
    agent.learn(2000, run_dir=twice, resume=True)
    assert csvs(once) == csvs(twice)


def test_a_callback_sees_the_run_and_false_stops_it_with_a_checkpoint(tmp_path):
    run, seen = str(tmp_path / "run"), []

    def callback(p):
        seen.append((p["step"], p["evaluated"], len(p["last_eval"])))
        return p["step"] < 1500

    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=1, **FAST)
    agent.learn(3000, run_dir=run, callback=callback)
    assert agent.stopped
    assert seen[0] == (250, False, 0) and (1000, True, 5) in seen
    assert seen[-1][0] == 1500 and not os.path.exists(os.path.join(run, "policy.bin"))
    agent.learn(3000, run_dir=run, resume=True)  # goes on from the checkpoint at 1500
    once = str(tmp_path / "once")
    mdpo.Agent("sac", env="InvertedPendulum-v4", seed=1, **FAST).learn(3000, run_dir=once)
    assert csvs(once) == csvs(run)


def test_an_exception_in_a_callback_or_env_reaches_the_caller(tmp_path):
    def callback(p):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        mdpo.Agent("sac", env="InvertedPendulum-v4", **FAST).learn(
            600, run_dir=str(tmp_path / "a"), callback=callback)

    class Bad(PointMass):
        def step(self, action):
            obs, r, te, tr, info = super().step(action)
            return obs[:1], r, te, tr, info

    with pytest.raises(ValueError, match="observation of 1 values, the space has 2"):
        mdpo.Agent("sac", env=Bad(), **FAST).learn(600, run_dir=str(tmp_path / "b"))

    class NanReward(PointMass):
        def step(self, action):
            obs, r, te, tr, info = super().step(action)
            return obs, float("nan"), te, tr, info

    with pytest.raises(ValueError, match="reward of NaN"):
        mdpo.Agent("sac", env=NanReward(), **FAST).learn(600, run_dir=str(tmp_path / "c"))
    with pytest.raises(TypeError, match="Gymnasium's API"):
        mdpo.Agent("sac", env=object())


def test_save_writes_a_policy_file_that_load_and_mdpo_eval_read(tmp_path):
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=2, **FAST)
    agent.learn(1200, run_dir=str(tmp_path / "run"))
    path = str(tmp_path / "saved.bin")
    agent.save(path)
    obs = np.random.default_rng(0).normal(size=(50, 4))
    assert np.array_equal(mdpo.load(path).predict(obs), agent.predict(obs))
    assert os.path.getsize(path) < os.path.getsize(os.path.join(agent.run_dir, "checkpoint.bin"))
    mdpo_bin = os.environ.get("MDPO_BIN", os.path.join(HERE, "..", "..", "build", "rl", "mdpo"))
    subprocess.run([mdpo_bin, "eval", path, "--episodes", "1"], check=True, capture_output=True)

    own = mdpo.Agent("sac", env=PointMass(), seed=2, **FAST)
    own.learn(800, run_dir=str(tmp_path / "own"))
    own.save(str(tmp_path / "own.bin"))
    o = np.array([[0.5, -0.5], [-1.0, 1.0]])
    assert np.array_equal(mdpo.load(str(tmp_path / "own.bin"), env=PointMass()).predict(o),
                          own.predict(o))
    with pytest.raises(ValueError, match="not a built-in task"):
        mdpo.load(str(tmp_path / "own.bin"), env=PointMass()).evaluate(1)


SCRIPT = """
import sys
import mdpo
mdpo.Agent("sac", env="InvertedPendulum-v4", seed=6, learning_starts=300, hidden=[32, 32],
           batch_size=64, eval_freq=1000, log_freq=100).learn(10**6, run_dir=sys.argv[1])
"""


def test_ctrl_c_stops_learn_with_a_checkpoint_and_raises_keyboardinterrupt(tmp_path):
    run = str(tmp_path / "run")
    p = subprocess.Popen([sys.executable, "-c", SCRIPT, run], stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    progress = os.path.join(run, "progress.csv")
    deadline = time.time() + 60
    while time.time() < deadline and not (
            os.path.exists(progress) and sum(1 for _ in open(progress)) > 5):
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=60)[1]
    assert p.returncode != 0
    assert "KeyboardInterrupt: stopped by signal 2" in err, err[-500:]
    assert "Traceback" in err and "Segmentation" not in err
    assert os.path.exists(os.path.join(run, "checkpoint.bin"))
    step = int(open(progress).read().splitlines()[-1].split(",")[0])
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=6)
    agent.learn(step + 200, run_dir=run, resume=True)  # resumes where Ctrl-C stopped it
    assert os.path.exists(os.path.join(run, "policy.bin"))


def test_a_built_in_task_stepped_through_python_gives_the_same_run(tmp_path):
    """The binding path itself: mdpo.make's env handed to learn as a Python object (every step
    a call into Python and back) computes exactly what the built-in task does."""
    native, wrapped = str(tmp_path / "native"), str(tmp_path / "wrapped")
    mdpo.Agent("sac", env="InvertedPendulum-v4", seed=7, **FAST).learn(2500, run_dir=native)
    mdpo.Agent("sac", env=mdpo.make("InvertedPendulum-v4"), seed=7, **FAST).learn(
        2500, run_dir=wrapped, eval_env=mdpo.make("InvertedPendulum-v4"))
    assert csvs(native) == csvs(wrapped)
