"""Training from Python (issue 32): the CLI's settings by keyword, the same run folder as
`mdpo train` byte for byte (wall-clock columns aside), resume, predict against `mdpo eval`, and
bad settings as exceptions naming them."""
import os
import re
import subprocess

import numpy as np
import pytest

import mdpo
from run_csvs import csvs

MDPO = os.environ.get("MDPO_BIN", os.path.join(os.path.dirname(__file__), "..", "..", "build",
                                               "rl", "mdpo"))
SMALL = dict(learning_starts=300, hidden=[32, 32], batch_size=64, eval_freq=400, eval_episodes=2,
             log_freq=200, checkpoint_freq=400)


def cli_flags(settings):
    out = []
    for k, v in settings.items():
        out += ["--" + k.replace("_", "-"), ",".join(map(str, v)) if isinstance(v, list) else str(v)]
    return out


@pytest.mark.parametrize("algo", ["sac", "mdpo-auto"])
def test_learn_writes_the_same_run_folder_as_mdpo_train(tmp_path, algo):
    cli, py = str(tmp_path / "cli"), str(tmp_path / "py")
    subprocess.run([MDPO, "train", "--algo", algo, "--env", "InvertedPendulum-v4", "--seed", "3",
                    "--total-timesteps", "1200", "--run-dir", cli] + cli_flags(SMALL),
                   check=True, capture_output=True)
    mdpo.Agent(algo, env="InvertedPendulum-v4", seed=3, **SMALL).learn(1200, run_dir=py)
    assert csvs(cli) == csvs(py)
    assert len(csvs(py)[0]) > 5
    assert os.path.exists(os.path.join(py, "policy.bin"))


def test_a_run_resumed_from_python_equals_one_never_stopped(tmp_path):
    once, twice = str(tmp_path / "once"), str(tmp_path / "twice")
    mdpo.Agent("sac", env="InvertedPendulum-v4", seed=4, **SMALL).learn(1200, run_dir=once)
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=4, **SMALL)
    agent.learn(800, run_dir=twice)
    agent.learn(1200, run_dir=twice, resume=True)
    assert csvs(once) == csvs(twice)


def test_predict_takes_the_actions_mdpo_eval_takes(tmp_path):
    run = str(tmp_path / "run")
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=5, **SMALL).learn(1600, run_dir=run)
    out = subprocess.run([MDPO, "eval", run, "--episodes", "1", "--seed", "77"], check=True,
                         capture_output=True, text=True).stdout
    want = float(re.search(r"episode 0: return (\S+)", out).group(1))
    env = mdpo.make("InvertedPendulum-v4")
    obs, _ = env.reset(seed=77)
    total, done = 0.0, False
    while not done:
        obs, r, terminated, truncated, _ = env.step(agent.predict(obs))
        total += r
        done = terminated or truncated
    assert round(total, 2) == want
    batch = agent.predict(np.zeros((5, 4)))
    assert batch.shape == (5, 1) and np.all(np.abs(batch) <= 3)  # InvertedPendulum's bounds
    loaded = mdpo.load(run)
    assert np.array_equal(loaded.predict(np.zeros((5, 4))), batch)
    with pytest.raises(ValueError, match=r"shape \(n, 4\)"):
        agent.predict(np.zeros((2, 3)))


@pytest.mark.parametrize("settings, words", [
    (dict(learnin_starts=3), "unknown flag --learnin-starts"),
    (dict(gamma="x"), "--gamma"),
    (dict(hidden=[0, 4]), "--hidden"),
    (dict(bregman="tsalis"), "--bregman"),
])
def test_an_unknown_or_bad_setting_is_a_value_error_naming_it(settings, words):
    with pytest.raises(ValueError, match=re.escape(words)):
        mdpo.Agent("mdpo", env="Hopper-v4", **settings)


def test_bad_arguments_of_the_api_itself():
    with pytest.raises(ValueError, match="algo"):
        mdpo.Agent("ppo")
    with pytest.raises(TypeError):
        mdpo.Agent("sac", gamma=object())
    with pytest.raises(RuntimeError, match="nothing learned"):
        mdpo.Agent("sac").predict(np.zeros(17))
    with pytest.raises(ValueError):
        mdpo.load("/nonexistent/policy.bin")


def test_evaluate_gives_mdpo_evals_returns_and_writes_a_video(tmp_path):
    run = str(tmp_path / "run")
    mdpo.Agent("sac", env="InvertedPendulum-v4", seed=6, **SMALL).learn(1000, run_dir=run)
    out = subprocess.run([MDPO, "eval", run, "--episodes", "2", "--seed", "9"], check=True,
                         capture_output=True, text=True).stdout
    want = [float(x) for x in re.findall(r"episode \d+: return (\S+)", out)]
    video = str(tmp_path / "v.gif")
    got = mdpo.load(run).evaluate(episodes=2, seed=9, video=video, width=64, height=64)
    assert [round(r, 2) for r in got] == want
    assert os.path.getsize(video) > 1000
