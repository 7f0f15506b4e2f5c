"""The Python module's environments (issue 32): Gymnasium's API over the C++ tasks, the same
numbers as the C++ envs for the same seed and actions, and bad input as Python exceptions."""
import os
import subprocess

import numpy as np
import pytest

import mdpo


def test_every_task_resets_and_steps_with_gymnasiums_api():
    for id in mdpo.env_ids():
        env = mdpo.make(id)
        obs, info = env.reset(seed=3)
        assert isinstance(info, dict)
        assert obs.dtype == np.float64 and obs.shape == env.observation_space.shape
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs2, reward, terminated, truncated, info = env.step(a)
        assert obs2.shape == obs.shape and isinstance(reward, float)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert "reward_ctrl" in info
        assert env.spec.id == id and env.spec.max_episode_steps == (50 if "Reacher" in id else 1000)
        env.close()


def test_the_same_seed_and_actions_give_the_same_episode_another_seed_another():
    def episode(seed, steps=200):
        env = mdpo.make("Hopper-v4")
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(steps):
            obs, r, term, trunc, _ = env.step(rng.uniform(-1, 1, 3))
            out.append(np.append(obs, r))
            if term or trunc:
                obs, _ = env.reset()
        return np.concatenate(out)

    a, b, c = episode(1), episode(1), episode(2)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_make_with_a_seed_seeds_the_first_reset():
    first, _ = mdpo.make("Walker2d-v4", seed=5).reset()
    again, _ = mdpo.make("Walker2d-v4").reset(seed=5)
    assert np.array_equal(first, again)


def test_truncation_at_the_time_limit():
    env = mdpo.make("Reacher-v4")
    env.reset(seed=0)
    for k in range(50):
        _, _, terminated, truncated, _ = env.step(np.zeros(2))
        assert not terminated
    assert truncated  # Reacher's 50 steps


def test_render_gives_an_rgb_frame():
    env = mdpo.make("Walker2d-v4", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not a blank image
    assert mdpo.make("Walker2d-v4").render() is None  # no render mode: nothing, as Gymnasium


@pytest.mark.parametrize("action, error, words", [
    (np.zeros(2), ValueError, "shape (3,)"),
    (np.zeros((1, 3)), ValueError, "shape (3,)"),
    (np.array([0.0, np.nan, 0.0]), ValueError, "NaN"),
    (np.array([0.0, np.inf, 0.0]), ValueError, "NaN or infinity"),
    (np.array(["a", "b", "c"]), TypeError, "numbers"),
    ([0.1, 0.2], ValueError, "shape (3,)"),
])
def test_a_bad_action_is_a_python_exception_naming_it(action, error, words):
    env = mdpo.make("Hopper-v4", seed=0)
    env.reset()
    with pytest.raises(error, match=None) as e:
        env.step(action)
    assert words in str(e.value)
    env.step(np.zeros(3))  # the env still works


def test_an_unknown_id_a_bad_seed_and_a_closed_env_are_exceptions():
    with pytest.raises(ValueError, match="Hoper-v4"):
        mdpo.make("Hoper-v4")
    with pytest.raises(TypeError):
        mdpo.make(7)
    env = mdpo.make("Hopper-v4")
    for seed in (-1, 1.5, "x", True):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=seed)
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.reset()
    with pytest.raises(RuntimeError, match="closed"):
        env.step(np.zeros(3))


def test_lists_and_float32_actions_are_taken_as_float64():
    a, b = mdpo.make("Hopper-v4"), mdpo.make("Hopper-v4")
    a.reset(seed=0)
    b.reset(seed=0)
    x = np.array([0.25, -0.5, 0.125])  # exact in float32
    assert np.array_equal(a.step(x)[0], b.step(list(x.astype(np.float32)))[0])


def test_make_vec_steps_n_copies_as_n_single_envs_with_next_step_autoreset():
    n, steps = 4, 300
    vec = mdpo.make_vec("Hopper-v4", n, seed=10)
    singles = [mdpo.make("Hopper-v4") for _ in range(n)]
    obs = vec.reset()[0]
    single_obs = [e.reset(seed=10 + i)[0] for i, e in enumerate(singles)]
    assert np.array_equal(obs, np.stack(single_obs))
    rng = np.random.default_rng(1)
    done = [False] * n
    ended = 0
    for _ in range(steps):
        a = rng.uniform(-1, 1, (n, 3))
        obs, reward, terminated, truncated, _ = vec.step(a)
        for i, e in enumerate(singles):
            if done[i]:  # Gymnasium's next-step autoreset
                o, r, te, tr = e.reset()[0], 0.0, False, False
            else:
                o, r, te, tr, _ = e.step(a[i])
            assert np.array_equal(obs[i], o) and reward[i] == r
            assert terminated[i] == te and truncated[i] == tr
            done[i] = te or tr
            ended += done[i]
    assert ended > 0  # random Hopper actions end episodes within 300 steps
    assert vec.observation_space.shape == (n, 11) and vec.single_action_space.shape == (3,)


def test_make_vec_refuses_bad_actions_and_sizes():
    vec = mdpo.make_vec("Hopper-v4", 2, seed=0)
    vec.reset()
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        vec.step(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="NaN"):
        vec.step(np.full((2, 3), np.nan))
    with pytest.raises(ValueError, match="at least 1"):
        mdpo.make_vec("Hopper-v4", 0)


def test_cmake_install_puts_a_module_that_python_imports(tmp_path):
    """`cmake --install` into a prefix: Debian's python3 imports mdpo from
    <prefix>/lib/python3/dist-packages alone (not the build tree) and steps a task."""
    build = os.environ.get("MDPO_BUILD")
    if not build:
        pytest.skip("MDPO_BUILD (the build folder) is not set; CTest sets it")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    code = ("import mdpo, os; e = mdpo.make('Hopper-v4', seed=0); e.reset(); "
            "print(os.path.dirname(mdpo.__file__), e.step(e.action_space.sample())[1])")
    out = subprocess.run(["/usr/bin/python3", "-c", code], check=True, capture_output=True,
                         text=True, env={"PYTHONPATH": str(site), "PATH": os.environ["PATH"]},
                         cwd=str(tmp_path)).stdout
    assert out.split()[0] == str(site / "mdpo")
