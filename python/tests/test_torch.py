"""Out to PyTorch (issue 32): policy_state_dict loads into the torch model its docstring names,
which takes mdpo's deterministic actions to 1e-6 on 1,000 observations. Needs Debian's
python3-torch (scripts/install-deps installs it); skipped with a message where it is missing."""
import numpy as np
import pytest

import mdpo

torch = pytest.importorskip("torch", reason="python3-torch is not installed (apt-get install "
                                            "python3-torch)")

SMALL = dict(learning_starts=300, hidden=[32, 24], batch_size=64, eval_freq=500, eval_episodes=1)


@pytest.mark.parametrize("env_id", ["Hopper-v4", "InvertedPendulum-v4"])
def test_the_state_dict_in_torch_takes_mdpos_deterministic_actions(tmp_path, env_id):
    agent = mdpo.Agent("sac", env=env_id, seed=2, **SMALL).learn(1000, run_dir=str(tmp_path / "r"))
    sd = agent.policy_state_dict()
    env = mdpo.make(env_id)
    obs_dim, act_dim = env.observation_space.shape[0], env.action_space.shape[0]
    nn = torch.nn
    trunk = nn.Sequential(nn.Linear(obs_dim, 32), nn.ReLU(), nn.Linear(32, 24), nn.ReLU())
    mu, log_std = nn.Linear(24, act_dim), nn.Linear(24, act_dim)
    model = nn.ModuleDict({"trunk": trunk, "mu": mu, "log_std": log_std})
    model.load_state_dict({k: torch.from_numpy(v) for k, v in sd.items()})  # names and shapes
    obs = np.random.default_rng(0).normal(0, 2, (1000, obs_dim))
    low, high = (torch.from_numpy(b) for b in (env.action_space.low, env.action_space.high))
    with torch.no_grad():
        a = torch.tanh(mu(trunk(torch.from_numpy(obs).float()))).double()
        a = low + (a + 1) / 2 * (high - low)
    want = agent.predict(obs)
    assert np.max(np.abs(a.numpy() - want)) < 1e-6 * float(np.max(high.numpy()))


def test_a_bounded_policy_in_torch_clamps_as_its_bounds_say(tmp_path):
    """--mean-bound, --log-std-max and --log-std-min (the MDPO-Tsallis preset's bounds) reach
    policy_bounds, and the torch model that clamps mu there takes mdpo's deterministic actions."""
    agent = mdpo.Agent("sac", env="InvertedPendulum-v4", seed=2, mean_bound=0.05, log_std_max=0,
                       log_std_min=-5, **SMALL).learn(1000, run_dir=str(tmp_path / "r"))
    b = agent.policy_bounds()
    assert b == {"log_std": "clamp", "log_std_min": -5.0, "log_std_max": 0.0, "mean_bound": 0.05}
    assert mdpo.load(str(tmp_path / "r")).policy_bounds() == b
    sd = agent.policy_state_dict()
    nn = torch.nn
    trunk = nn.Sequential(nn.Linear(4, 32), nn.ReLU(), nn.Linear(32, 24), nn.ReLU())
    mu, log_std = nn.Linear(24, 1), nn.Linear(24, 1)
    nn.ModuleDict({"trunk": trunk, "mu": mu, "log_std": log_std}).load_state_dict(
        {k: torch.from_numpy(v) for k, v in sd.items()})
    obs = np.random.default_rng(1).normal(0, 2, (1000, 4))
    with torch.no_grad():
        m = mu(trunk(torch.from_numpy(obs).float()))
        a = 3 * torch.tanh(torch.clamp(m, -b["mean_bound"], b["mean_bound"])).double()
    assert float(torch.max(torch.abs(m))) > 0.05  # the clamp is active somewhere
    assert np.max(np.abs(a.numpy() - agent.predict(obs))) < 3e-6
