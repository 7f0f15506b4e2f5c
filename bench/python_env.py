#!/usr/bin/python3
"""The Python module's env steps per second (issue 32): one mdpo.make env stepped from Python,
n of them stepped one by one from Python, and mdpo.make_vec's n copies stepped in C++ in one
call; the C++ env's own rate is build/bench/bench_env's. Random actions drawn beforehand.
  PYTHONPATH=build/python python3 bench/python_env.py [ID] [N] [STEPS]"""
import platform
import sys
import time

import numpy as np

import mdpo


def rate(fn, steps):
    fn(min(steps, 200))  # warm up
    best = 0
    for _ in range(3):
        t = time.perf_counter()
        fn(steps)
        best = max(best, steps / (time.perf_counter() - t))
    return best


def main():
    id = sys.argv[1] if len(sys.argv) > 1 else "Hopper-v4"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    steps = int(sys.argv[3]) if len(sys.argv) > 3 else 5000
    single = mdpo.make(id, seed=0)
    single.reset()
    singles = [mdpo.make(id, seed=i) for i in range(n)]
    for e in singles:
        e.reset()
    vec = mdpo.make_vec(id, n, seed=0)
    vec.reset()
    a = np.random.default_rng(0).uniform(-1, 1, (steps, n, single.action_space.shape[0]))

    def one(k):
        for t in range(k):
            _, _, te, tr, _ = single.step(a[t, 0])
            if te or tr:
                single.reset()

    def loop(k):
        for t in range(k // n):
            for i, e in enumerate(singles):
                _, _, te, tr, _ = e.step(a[t, i])
                if te or tr:
                    e.reset()

    def batched(k):
        for t in range(k // n):
            vec.step(a[t])

    print(f"{id}, {n} copies, {platform.processor() or platform.machine()}:")
    r1, rl, rv = rate(one, steps), rate(loop, steps), rate(batched, steps)
    print(f"  one env from Python:            {r1:9.0f} env steps/s ({1e6 / r1:.1f} us per step)")
    print(f"  {n} envs, one by one from Python: {rl:9.0f} env steps/s")
    print(f"  make_vec({n}), one call per step: {rv:9.0f} env steps/s ({rv / rl:.2f}x the loop)")


if __name__ == "__main__":
    main()
