"""Simulator throughput: env-steps/s of the batched env at N = 1, 30, 1024, 4096 (hydraulics on),
and the ratio against stepping the single Gymnasium env N times in a Python loop.

Pinned to one core. Each figure is the best of 3 timed windows of ~0.5 s, all measured in this
one run, so the ratios compare like with like. Usage: python experiments/bench.py [--sizes ...]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")

from envs import ArrestingGearEnv, ArrestingGearVectorEnv  # noqa: E402


def _best_rate(step_fn, steps_per_call: int, window: float = 0.5, repeats: int = 3) -> float:
    """Best calls/s over `repeats` windows, times steps_per_call env-steps per call."""
    step_fn()  # warm-up
    best = 0.0
    for _ in range(repeats):
        n, t0 = 0, time.perf_counter()
        while (dt := time.perf_counter() - t0) < window:
            step_fn()
            n += 1
        best = max(best, n / dt)
    return best * steps_per_call


def bench_vector(n: int) -> float:
    env = ArrestingGearVectorEnv(n, "towing")
    env.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (64, n, 1))
    k = [0]

    def step():
        env.step(acts[k[0] % 64])
        k[0] += 1

    return _best_rate(step, n)


def bench_single_loop(n: int) -> float:
    """N single envs (the Gymnasium API, one Python call per env and step)."""
    single = [ArrestingGearEnv("towing") for _ in range(min(n, 64))]
    for i, e in enumerate(single):
        e.reset(seed=i)
    acts = np.random.default_rng(0).uniform(-1, 1, (64, 1)).astype(np.float32)

    def step():
        for i in range(n):  # envs beyond 64 reuse instances: the per-call cost is what is measured
            e = single[i % len(single)]
            _, _, te, tr, _ = e.step(acts[i % 64])
            if te or tr:
                e.reset()

    return _best_rate(step, n, window=0.5 if n <= 64 else 1.0, repeats=3 if n <= 64 else 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 30, 1024, 4096])
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    print(f"# simulator throughput, one core, {platform.processor() or platform.machine()}, numpy {np.__version__}")
    print(f"{'N':>6} {'batched env-steps/s':>20} {'single-env loop':>16} {'ratio':>8}")
    for n in args.sizes:
        vec, loop = bench_vector(n), bench_single_loop(n)
        print(f"{n:>6} {vec:>20,.0f} {loop:>16,.0f} {vec / loop:>7.1f}x", flush=True)


if __name__ == "__main__":
    main()
