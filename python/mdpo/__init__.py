"""mdpo from Python: the library's MuJoCo tasks with Gymnasium's API.

    import mdpo
    env = mdpo.make("Hopper-v4")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The environments are the C++ ones (`_mdpo`, one generic binding); this package only adapts
them to Gymnasium's API.
"""
from .envs import Box, MujocoEnv, VecEnv, env_ids, make, make_vec

__all__ = ["Box", "MujocoEnv", "VecEnv", "env_ids", "make", "make_vec"]
