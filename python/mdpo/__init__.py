"""mdpo from Python: the library's MuJoCo tasks with Gymnasium's API.

    import mdpo
    env = mdpo.make("Hopper-v4")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    agent = mdpo.Agent("sac", env="Hopper-v4", seed=0, learning_starts=1000)
    agent.learn(20000, run_dir="runs/hopper")     # the same run folder as `mdpo train`
    action = agent.predict(obs)

The environments and the trainer are the C++ ones (`_mdpo`, generic bindings); this package
only adapts them to Gymnasium's API and to keyword arguments.
"""
from .agent import Agent, load
from .envs import Box, MujocoEnv, VecEnv, env_ids, make, make_vec

__all__ = ["Agent", "Box", "MujocoEnv", "VecEnv", "env_ids", "load", "make", "make_vec"]
