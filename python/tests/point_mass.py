"""A pure-Python task with Gymnasium's API, for the tests: a point on a line that must reach a
target. obs = (x, goal), action = velocity in [-1, 1] (x moves 0.1 per unit), reward = -|x - goal|
per step, 50 steps. Standing still returns about -32 on average; going straight to the goal
about -4."""
import numpy as np

from mdpo.envs import Box


class PointMass:
    metadata = {"render_fps": 20}
    spec = None

    def __init__(self):
        self.observation_space = Box(-2.0, 2.0, (2,), np.float64)
        self.action_space = Box(-1.0, 1.0, (1,), np.float64)
        self._rng = np.random.default_rng(0)
        self._x = self._goal = 0.0
        self._t = 0

    def _obs(self):
        return np.array([self._x, self._goal])

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._x, self._goal = self._rng.uniform(-1, 1, 2)
        self._t = 0
        return self._obs(), {}

    def step(self, action):
        a = float(np.clip(action[0], -1, 1))
        self._x = float(np.clip(self._x + 0.1 * a, -2, 2))
        self._t += 1
        return self._obs(), -abs(self._x - self._goal), False, self._t >= 50, {}
