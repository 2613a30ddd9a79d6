"""Which compound plants a controller loses: the water's push at the dock speed, and a tracker told it.

Near the dock the cable has no braking authority left (g(x) -> 0) and cannot push, so the last
decimetres are a coast braked by the water alone (wsr_ppo.analysis.frontier). How hard the water
brakes there is the net hydrodynamic force at the envelope's dock speed,

    push = H(-v_min) = F_P + b - c (u_w - v_min)|u_w - v_min|   [N], > 0: outward (braking)

(envs.scenarios.dock_push; 169 N on the nominal plant). A plant with push <= 0 cannot dock inside the
envelope (envs.scenarios.dockable_in_envelope); one with a small positive push can, but its coast
is long, so its braking must end early and slowly. ``by_push`` tabulates each controller's draws
docked inside the envelope by that push.

``ToldPushTracker`` is an instrument, not a controller of record: the load-cell tracker
(wsr_ppo.controllers.envelope_load_cell) with its estimate of the net force at rest replaced, from
the first step, by the value whose nominal-shaped H(v) has each draw's true push at the dock speed.
It reads the plant's true constants (privileged), so it measures what the load cell's estimate costs
(it extrapolates H from the current speed with the nominal drag's shape; a +-10% drag moves H at
6 mm/s by up to ~45 N against H at 0.05 m/s) and how much of the compound draws a tracker that knew
the push would keep at each nominal recovery time. On the nominal plant its value is the nominal one,
from which the load cell's estimate departs only by the observer's error (the two flights differ by
~2e-5 m; tests/test_lost_plants.py).
"""

from __future__ import annotations

import numpy as np

from envs import scenarios
from envs.arresting_gear import ArrestingGearVectorEnv
from envs.params import EnvParams
from wsr_ppo.controllers.envelope_load_cell import EnvelopeLoadCell, force_at_rest

__all__ = ["ToldPushTracker", "by_push", "push_of_draws"]


def push_of_draws(params: EnvParams, episodes: int, seed: int) -> np.ndarray:
    """(episodes,) [N]: ``envs.scenarios.dock_push`` of each draw that ``envs.closed_loop.run(params, ...,
    episodes, seed=seed)`` makes (the same env reset)."""
    env = ArrestingGearVectorEnv(episodes, params, autoreset_mode="disabled")
    env.reset(seed=seed)
    return np.asarray(scenarios.dock_push(params, env.values), dtype=float)


def by_push(push: np.ndarray, possible: np.ndarray, kept: dict[str, np.ndarray], edges) -> list[dict]:
    """One row per push bin (lo, hi] of ``edges`` [N] (ascending; the first and last may be -inf and inf):
    its draws, those that can dock inside the envelope (``possible``, bool (draws,)), and for each
    ``kept[name]`` (bool (draws,) or (seeds, draws): docked inside the envelope) the share of the bin's
    draws it kept (pooled over its seeds). Rates are nan in an empty bin."""
    edges = np.asarray(edges, dtype=float)
    if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
        raise ValueError(f"edges: an ascending list of at least two values [N], got {edges.tolist()}")
    push, possible = np.asarray(push, dtype=float), np.asarray(possible, dtype=bool)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (push > lo) & (push <= hi)
        row = {"push_lo_N": float(lo), "push_hi_N": float(hi), "draws": int(m.sum()), "possible": int(possible[m].sum())}
        for name, k in kept.items():
            k = np.atleast_2d(np.asarray(k, dtype=bool))
            row[name] = float(k[:, m].mean()) if m.any() else float("nan")
        rows.append(row)
    return rows


class ToldPushTracker(EnvelopeLoadCell):
    """The load-cell tracker told each draw's push at the dock speed (module docstring): ``push`` [N],
    one per environment of the batch, in the batch's order (``push_of_draws`` of the same draws). The
    other keywords are EnvelopeLoadCell's."""

    def __init__(self, params: EnvParams, push, **kwargs):
        super().__init__(params, **kwargs)
        push = np.asarray(push, dtype=float)
        if push.ndim != 1:
            raise ValueError(f"push: one value [N] per environment, got shape {push.shape}")
        # A, the net force at rest, of the nominal-shaped H(v) = H_nom(v) + A - A_nom through each draw's push
        self.A_told = force_at_rest(push, self.A_nom, scenarios.nominal_dock_push(params))

    def estimate(self, x, v, pull):
        """The told A [N] per environment (the load cell's reading is kept only for the batch's bookkeeping)."""
        super().estimate(x, v, pull)
        if self.A_told.shape != np.shape(x):
            raise ValueError(f"push: {self.A_told.size} values for a batch of {np.size(x)} environments")
        return self.A_told
