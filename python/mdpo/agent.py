"""Training from Python with `mdpo train`'s own settings: one table, the CLI's (no second list
of names here). Each keyword is a flag, `_` for `-`: Agent("sac", env="Hopper-v4", seed=0,
learning_starts=1000, hidden=[64, 64]). The run itself is the C++ trainer in this process, the
GIL released, writing the same run folder as `mdpo train`."""
import copy
import os

import numpy as np

from . import _mdpo


def _flag_value(name, v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return ",".join(str(x) for x in v)
    if isinstance(v, (int, float, str, np.integer, np.floating)):
        return str(v)
    raise TypeError(f"{name}: a flag value must be a number, a string, a bool or a list, "
                    f"got {type(v).__name__}")


def _args(settings):
    out = []
    for key, v in settings.items():
        if not isinstance(key, str) or not key:
            raise TypeError(f"a setting's name must be a string, got {key!r}")
        name = key.replace("_", "-")
        out += ["--" + name, _flag_value(name, v)]
    return out


def _env_id(env):
    """The name a Python env's run goes by: its spec's id, else its class's name."""
    spec = getattr(env, "spec", None)
    name = getattr(spec, "id", None) or type(env).__name__
    return str(name).replace("/", "_").replace(":", "_")


def _bounds(env):
    if env is None:
        return {}
    space = env.action_space
    return {"low": np.asarray(space.low, dtype=np.float64).reshape(-1).tolist(),
            "high": np.asarray(space.high, dtype=np.float64).reshape(-1).tolist()}


class Agent:
    """An algorithm ("sac", "mdpo", "mdpo-auto") on a task, with `mdpo train`'s settings.
    `env` is a built-in task's id, or any object with Gymnasium's API and Box spaces (the
    trainer steps it through the binding). `config` is a JSON file or a dict of the same names
    (flags given here override it)."""

    def __init__(self, algo="mdpo-auto", env="Walker2d-v4", seed=0, config=None, **settings):
        self._env = None
        if not isinstance(env, str):
            if not (hasattr(env, "reset") and hasattr(env, "step")
                    and hasattr(env, "action_space") and hasattr(env, "observation_space")):
                raise TypeError("env must be a task id or an object with Gymnasium's API "
                                f"(reset, step, action_space, observation_space), got "
                                f"{type(env).__name__}")
            self._env, env = env, _env_id(env)
        self._args = []
        if isinstance(config, (str, os.PathLike)):
            self._args += ["--config", os.fspath(config)]
        elif isinstance(config, dict):
            self._args += _args(config)
        elif config is not None:
            raise TypeError(f"config must be a file name or a dict, got {type(config).__name__}")
        self._args += ["--algo", _flag_value("algo", algo), "--env", _flag_value("env", env),
                       "--seed", _flag_value("seed", seed)] + _args(settings)
        # An unknown or mistyped name, or a bad value: ValueError with mdpo's one line, now.
        _mdpo.check_train_args(self._args + ["--total-timesteps", "1"])
        self.run_dir = None
        self._policy = None
        self.stopped = False

    def learn(self, total_timesteps, run_dir=None, resume=False, callback=None, eval_env=None):
        """Trains to `total_timesteps` env steps into `run_dir` (default: runs/{env}__{algo}__
        {seed}__{time}), or, with resume=True, continues the run in `run_dir` from its
        checkpoint. Ctrl-C stops at the next step with a checkpoint and raises
        KeyboardInterrupt; learn(..., resume=True) then goes on from it.
        callback(progress) is called after each progress row (--log-freq) and evaluation, with
        a dict (step, episodes, updates, evaluated, last_eval); returning False stops the run
        there with a checkpoint (self.stopped is then True). A Python env is evaluated on
        `eval_env`, by default a deep copy of it."""
        if resume:
            if run_dir is None:
                raise ValueError("resume=True needs the run_dir to continue")
            args = ["--run-dir", os.fspath(run_dir), "--resume",
                    "--total-timesteps", str(int(total_timesteps))]
        else:
            args = self._args + ["--total-timesteps", str(int(total_timesteps))]
            if run_dir is not None:
                args += ["--run-dir", os.fspath(run_dir)]
        env = eval_env_ = None
        if self._env is not None:
            env, eval_env_ = self._env, eval_env
            if eval_env_ is None:
                try:
                    eval_env_ = copy.deepcopy(env)
                except Exception as e:
                    raise TypeError(f"learn: the env cannot be deep-copied for evaluation ({e}); "
                                    "give eval_env=") from None
        elif eval_env is not None:
            raise ValueError("learn: eval_env is for a Python env; a built-in task makes its own")
        r = _mdpo.train(args, env, eval_env_, callback)
        self.run_dir, self._policy = r["run_dir"], None
        self.stopped = r["stopped"]
        if r["interrupted"]:
            raise KeyboardInterrupt(f"stopped by signal {r['signal']} at step {r['step']}: "
                                    f"checkpoint written in {self.run_dir}")
        self.last_eval = r["last_eval"]
        return self

    def predict(self, obs, deterministic=True, rng=None):
        """The action for one observation (obs_dim,) or a batch (n, obs_dim), in the task's
        bounds: tanh(mu) when deterministic, else a sample (noise from `rng`, a NumPy
        Generator)."""
        if self.run_dir is None:
            raise RuntimeError("predict: nothing learned or loaded yet")
        return _predict(self._loaded(), obs, deterministic, rng)

    def policy_state_dict(self):
        """The trained policy's parameters as NumPy arrays with PyTorch's names and shapes
        (see _state_dict for the torch model they load into)."""
        if self.run_dir is None:
            raise RuntimeError("policy_state_dict: nothing learned or loaded yet")
        return _state_dict(self._loaded())

    def policy_bounds(self):
        """How the policy bounds its heads: {"log_std": "clamp" or "tanh", "log_std_min",
        "log_std_max", "mean_bound" (0: none)}, for a model built from policy_state_dict."""
        if self.run_dir is None:
            raise RuntimeError("policy_bounds: nothing learned or loaded yet")
        return self._loaded().bounds

    def save(self, path):
        """The trained policy alone, as a policy file (what `mdpo eval` and mdpo.load read),
        written atomically; from the run's policy.bin, or its checkpoint if it was stopped."""
        if self.run_dir is None:
            raise RuntimeError("save: nothing learned or loaded yet")
        _mdpo.save_policy(self.run_dir, os.fspath(path))

    def _loaded(self):
        if self._policy is None:
            self._policy = _mdpo.Policy(self.run_dir, **_bounds(self._env))
        return self._policy


def _state_dict(policy):
    """The policy's parameters with PyTorch's names and shapes, for this torch model:
        trunk = nn.Sequential(nn.Linear(obs, h1), nn.ReLU(), nn.Linear(h1, h2), nn.ReLU(), ...)
        mu = nn.Linear(h_last, act); log_std = nn.Linear(h_last, act)
    action = low + (tanh(mu(trunk(obs))) + 1) / 2 * (high - low), with mu clamped to
    [-mean_bound, mean_bound] if mean_bound > 0; log sigma is clamped to [log_std_min,
    log_std_max] (-20 and 2 by default; or tanh-squashed into [-5, log_std_max] with
    --log-std-bound tanh): policy_bounds() gives them.
    Weights (out, in)."""
    out = {}
    for name, value in policy.parameters().items():
        parts = name.split(".")[1:]  # without the network's own name (actor)
        if parts[0] == "trunk":
            parts[1] = str(2 * int(parts[1]))  # a ReLU after each Linear in the Sequential
        value = np.asarray(value)
        out[".".join(parts)] = value.T.copy() if parts[-1] == "weight" else value.reshape(-1)
    return out


def _predict(policy, obs, deterministic, rng):
    o = np.asarray(obs, dtype=np.float64)
    single = o.ndim == 1
    o = np.ascontiguousarray(o[None] if single else o)
    noise = None
    if not deterministic:
        rng = rng or np.random.default_rng()
        noise = np.ascontiguousarray(rng.standard_normal((o.shape[0], _act_dim(policy, o))))
    a = policy.act(o, deterministic, noise)
    return a[0] if single else a


def _act_dim(policy, o):
    return policy.act(o[:1], True, None).shape[1]


class LoadedPolicy:
    """A saved policy (a run folder or a policy file): predict only. A policy trained on a
    Python env takes that env (or one with its action space) for the action bounds."""

    def __init__(self, path, env=None):
        self._policy = _mdpo.Policy(os.fspath(path), **_bounds(env))
        self.run_dir, self.env_id = os.fspath(path), self._policy.env_id

    def predict(self, obs, deterministic=True, rng=None):
        return _predict(self._policy, obs, deterministic, rng)

    def policy_state_dict(self):
        return _state_dict(self._policy)

    def policy_bounds(self):
        return self._policy.bounds

    def evaluate(self, episodes=10, seed=12345, video=None, width=480, height=480):
        """`mdpo eval`: the returns of deterministic episodes; with `video` (an .mp4 or .gif
        path, or a list of them), the episodes recorded there."""
        files = [] if video is None else [video] if isinstance(video, str) else list(video)
        return list(self._policy.evaluate(int(episodes), int(seed), files, width, height))


def load(path, env=None):
    """The policy of a run folder (policy.bin, else its checkpoint) or of a policy file; `env`
    for one trained on a Python env (its action bounds)."""
    return LoadedPolicy(path, env)
