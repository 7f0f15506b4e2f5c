"""The cost of a Python env in Agent.learn (issue 32): the same task, InvertedPendulum-v4 (the
fastest, so the overhead shows), run by the trainer as the built-in task and as mdpo.make's env
handed over as a Python object, random actions only (learning_starts = the run), so the time is
the env step, the replay write and the binding. Rounds alternate; run with nothing else on the
machine.
    PYTHONPATH=build/python /usr/bin/python3 bench/python_own_env.py [STEPS] [ROUNDS]"""
import sys
import tempfile
import time

import mdpo

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 40000
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
task = "InvertedPendulum-v4"
with tempfile.TemporaryDirectory() as work:
    for r in range(rounds):
        us = {}
        for kind in ("built-in", "python"):
            own = kind == "python"
            agent = mdpo.Agent("sac", env=mdpo.make(task) if own else task, seed=0,
                               learning_starts=steps, eval_freq=10**7, checkpoint_freq=10**7,
                               log_freq=steps)
            t = time.perf_counter()
            agent.learn(steps, run_dir=f"{work}/{kind}{r}",
                        **({"eval_env": mdpo.make(task)} if own else {}))
            us[kind] = (time.perf_counter() - t) / steps * 1e6
        print(f"round {r}: built-in {us['built-in']:.2f} us per step, Python env "
              f"{us['python']:.2f} us, overhead {us['python'] - us['built-in']:.2f} us")
with open("/proc/cpuinfo") as f:
    info = dict((k.strip(), v) for k, v in (line.split(":", 1) for line in f if ":" in line))
print("CPU:", info["model name"].strip(), "family", info["cpu family"].strip(), "model",
      info["model"].strip())
