"""Evaluate an actor on the simulator: trajectories and success statistics.

The actor becomes a force policy (state -> command force [N]) and runs through the same loop
as every controller (envs.closed_loop), so learned and classical controllers are measured alike.
"""

from __future__ import annotations

import numpy as np
import torch

from envs.closed_loop import envelope_violation, recovery_time, run
from envs.params import EnvParams


def force_policy(actor, params: EnvParams, deterministic: bool = True, generator: torch.Generator | None = None):
    """policy(x, v) -> command force [N] from the actor (observation scaling as in the env)."""
    r, fmax = params.reward, params.drive.force_max

    def policy(x, v):
        obs = np.stack((x / r.x_max, v / r.v_max), axis=1).astype(np.float32)
        a, _ = actor.act(torch.from_numpy(obs), deterministic=deterministic, generator=generator)
        return (np.clip(a[:, 0].numpy().astype(np.float64), -1.0, 1.0) + 1.0) * (0.5 * fmax)

    return policy


def summarize(out: dict, params: EnvParams) -> dict[str, float]:
    """Per-batch statistics of a closed_loop.run result."""
    t_rec = recovery_time(out, params.episode.dt)
    ok = out["success"]
    return {
        "episodes": int(ok.size),
        "success_rate": float(ok.mean()),
        "recovery_time_s": float(np.mean(t_rec[ok])) if ok.any() else float("nan"),
        "return": float(out["reward"].sum(0).mean()),
        "peak_speed_mps": float(np.abs(out["v"]).max()),
        "peak_force_N": float(out["force_cmd"].max()),
        "envelope_excess_mps": float(max(0.0, envelope_violation(out, params).max())),
        "final_abs_x_m": float(np.abs(out["x"][-1]).mean()),
    }


def evaluate(actor, params: EnvParams, episodes: int, seed: int) -> tuple[dict, dict, dict]:
    """(deterministic summary, stochastic summary, deterministic run) over ``episodes`` draws
    of the scenario (seeded by ``seed``; identical episodes in the nominal scenario)."""
    det = run(params, force_policy(actor, params, True), episodes, seed=seed)
    gen = torch.Generator().manual_seed(seed)
    sto = run(params, force_policy(actor, params, False, gen), episodes, seed=seed)
    return summarize(det, params), summarize(sto, params), det
