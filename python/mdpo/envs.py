"""Gymnasium's API over the C++ environments: reset, step, spaces, render, close, spec.

With `gymnasium` importable, MujocoEnv is a gymnasium.Env and its spaces are gymnasium Boxes;
without it, a small Box with the same fields stands in. Observations are float64, as Gym's.
"""
import numpy as np

from . import _mdpo

try:
    import gymnasium
    from gymnasium.spaces import Box as _GymBox
except ImportError:  # the module works without Gymnasium
    gymnasium, _GymBox = None, None


class _Box:
    """Gymnasium's Box where Gymnasium is missing: shape, low, high, dtype, sample, contains."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, self.dtype), shape).copy()
        self.shape = shape
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


Box = _GymBox or _Box


def _seed_of(env, seed):
    """The seed a reset uses: the one given, else make()'s for the first reset; checked."""
    if seed is None:
        seed, env._first_seed = getattr(env, "_first_seed", None), None
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))
                             or seed < 0):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
    return None if seed is None else int(seed)


def _checked(what, id, action, shape):
    """An action (or a batch of them) as a contiguous float64 array, or an exception saying
    what is wrong with it: not numbers, the wrong shape, NaN or infinity."""
    a = np.asarray(action)
    if a.dtype.kind not in "fiub":
        raise TypeError(f"{id}: the {what} must be numbers, got dtype {a.dtype}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"{id}: the {what} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{id}: the {what} holds NaN or infinity")
    return a


class _Spec:
    def __init__(self, id, max_episode_steps):
        self.id, self.max_episode_steps = id, max_episode_steps

    def __repr__(self):
        return f"EnvSpec(id={self.id!r}, max_episode_steps={self.max_episode_steps})"


class MujocoEnv(gymnasium.Env if gymnasium else object):
    """One of the library's tasks (a Gym v4 id, options after a colon), Gymnasium's API."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, id, render_mode=None, width=480, height=480, camera=""):
        if not isinstance(id, str):
            raise TypeError(f"the env id must be a string, got {type(id).__name__}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self._env = _mdpo.Env(id)  # an unknown id: ValueError naming it and the known ones
        self.render_mode = render_mode
        self._size = (width, height, camera)
        n = self._env.obs_dim
        self.observation_space = Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
        self.action_space = Box(self._env.low, self._env.high, dtype=np.float64)
        self.spec = _Spec(self._env.id, self._env.time_limit)
        self.metadata = dict(self.metadata, render_fps=round(1 / self._env.dt))

    def reset(self, *, seed=None, options=None):
        seed = _seed_of(self, seed)
        if gymnasium:
            super().reset(seed=seed)
        if seed is not None:
            self.action_space.seed(seed)
        return self._env.reset(seed), {}

    def step(self, action):
        a = _checked("action", self._env.id, action, self.action_space.shape)
        obs, reward, terminated, truncated, info = self._env.step(a)
        return obs, reward, terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None  # Gymnasium's contract without a render mode
        w, h, camera = self._size
        return self._env.render(w, h, camera)

    def close(self):
        self._env.close()

    @property
    def unwrapped(self):
        return self

    def __repr__(self):
        return f"<mdpo.MujocoEnv {self.spec.id}>"


def make(id, seed=None, render_mode=None, **kwargs):
    """A task by its Gym id, e.g. make("Hopper-v4"); a seed seeds its first reset."""
    env = MujocoEnv(id, render_mode=render_mode, **kwargs)
    env._first_seed = seed
    return env


class VecEnv:
    """n copies of a task stepped in C++ in one call (Gymnasium's VectorEnv API, its default
    autoreset: a copy whose episode ended starts a new one at the next step, which returns its
    first observation, reward 0 and neither flag). Batched spaces: (n, ...)."""

    metadata = {"autoreset_mode": "next_step"}

    def __init__(self, id, num_envs):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs must be an integer, got {num_envs!r}")
        self._vec = _mdpo.VecEnv(id, int(num_envs))
        self.num_envs = self._vec.num_envs
        n, d = self.num_envs, self._vec.obs_dim
        self.single_observation_space = Box(-np.inf, np.inf, shape=(d,), dtype=np.float64)
        self.single_action_space = Box(self._vec.low, self._vec.high, dtype=np.float64)
        self.observation_space = Box(-np.inf, np.inf, shape=(n, d), dtype=np.float64)
        self.action_space = Box(np.tile(self._vec.low, (n, 1)), np.tile(self._vec.high, (n, 1)),
                                dtype=np.float64)
        self.spec = _Spec(self._vec.id, self._vec.time_limit)

    def reset(self, *, seed=None, options=None):
        seed = _seed_of(self, seed)
        if seed is not None:
            self.action_space.seed(seed)
        return self._vec.reset(seed), {}

    def step(self, actions):
        return self._vec.step(_checked("actions", self.spec.id, actions, self.action_space.shape))

    def close(self):
        pass


def make_vec(id, num_envs, seed=None):
    """num_envs copies of a task stepped in C++ (VecEnv); a seed seeds the first reset, copy i
    with seed + i."""
    v = VecEnv(id, num_envs)
    v._first_seed = seed
    return v


def env_ids():
    return list(_mdpo.env_ids())
