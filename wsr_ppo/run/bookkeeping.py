"""What a training iteration logs about its batch of episodes: the per-iteration charts
(iterations.csv, TensorBoard) and one row per episode (episodes.csv), from a ``Rollout``."""

from __future__ import annotations

import math


def batch_charts(ro, dt: float) -> dict[str, float]:
    """The batch's episode statistics: mean, min and max return, mean length [steps], success
    rate, mean recovery time [s] of the episodes that entered the box (their first entry, which
    ends the episode unless it runs on; nan if none did) and the mean of each reward part."""
    rec = ro.first_success[ro.success] * dt
    return {
        "charts/episodic_return": float(ro.returns.mean()),
        "charts/episodic_return_min": float(ro.returns.min()),
        "charts/episodic_return_max": float(ro.returns.max()),
        "charts/episodic_length": float(ro.lengths.mean()),
        "charts/success_rate": float(ro.success.mean()),
        "charts/recovery_time": float(rec.mean()) if rec.size else math.nan,
        **{f"charts/return_{k[2:]}": float(v.mean()) for k, v in ro.parts.items()},
    }


def episode_rows(ro, dt: float, first: int, iteration: int, costs: bool = False) -> list[dict]:
    """One episodes.csv row per environment b of the batch, numbered from ``first``: return,
    length [steps], success, recovery time [s] ("" if it never entered the box), reward parts,
    and the episode cost when the agent is constrained or keeps a safety budget (``costs``)."""
    return [{"episode": first + b, "iteration": iteration, "env": b, "return": float(ro.returns[b]), "length": int(ro.lengths[b]),
             "success": bool(ro.success[b]), "recovery_time": float(ro.first_success[b] * dt) if ro.success[b] else "",
             **{k: float(v[b]) for k, v in ro.parts.items()}, **({"cost": float(ro.cost_returns[b])} if costs else {})}
            for b in range(len(ro.returns))]
