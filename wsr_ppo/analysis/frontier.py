"""What not knowing the plant costs a controller that sees only (x, v): the robust frontier.

Near the dock the cable has no braking authority left (g(x) -> 0) and cannot push, so the only
brake is the water. From approach speed u at position x a plant crosses the dock no faster than the
envelope's v_min (6 mm/s) only if u <= C_p(x), its dock-crossing curve
(``time_optimal.dock_crossing_speed``: the slack-cable coast backwards from (0, v_min)). C_p differs
by plant: +-10% of drag, thrust and mass move the coast by decimetres.

A controller that does not know which plant it drives, and brings every plant to the same states
(one that cruises at the envelope's 0.05 m/s does: every plant is then at (x, -0.05) wherever it
cruises), keeps plant p inside the envelope only if its speed stays at or below C_p where they
pass. Following kappa_q(x), the curve that a share q of the plants keep at each x (the pointwise
(1 - q) quantile of C_p over the draws), it keeps the draws with C_p >= kappa_q at every x, and the
nominal plant needs T_q, its in-envelope bound with kappa_q as one more speed cap. The frontier is
(share kept, T_q / T_nominal) over q: the fastest nominal recovery for each share of the draws kept
inside the envelope, for this class of controllers.

It is not a bound for every policy on (x, v): one whose states differ by plant (a cruise speed
that carries what an early pull revealed of the plant) could lie beyond it. It is the trade-off a
reviewer can check the learned and the classical controllers against.
"""

from __future__ import annotations

import numpy as np

from envs.arresting_gear import ArrestingGearVectorEnv
from envs.params import ConfigError, EnvParams
from envs.reward import velocity_limit
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.model import PlantModel


def dock_crossing_curves(params: EnvParams, episodes: int, seed: int, grid: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """(x (K,) [m] descending from the start to the dock (exclusive), C (K, episodes) [m/s]): each
    draw's dock-crossing curve on one grid. The scenario must start every draw at the same state."""
    s = params.scenario
    if s.x0_range or s.v0_range:
        raise ConfigError("scenario: the frontier compares plants from one start (x0_range = v0_range = 0)")
    env = ArrestingGearVectorEnv(episodes, params, autoreset_mode="disabled")
    env.reset(seed=seed)
    x = np.linspace(params.episode.x0, 0.0, grid + 1)  # the last point is the dock, where the coast starts
    X = np.repeat(x[:, None], episodes, axis=1)
    C = time_optimal.dock_crossing_speed(PlantModel.of_env(env), X, velocity_limit(0.0, params.reward))
    return x[:-1], C[:-1]


def frontier(params: EnvParams, scenario: EnvParams, episodes: int, seed: int, shares, grid: int = 2000) -> list[dict]:
    """One row per target share q in ``shares`` (each in (0, 1]): the share of the draws of
    ``scenario`` (``episodes`` draws from ``seed``) kept inside the envelope by following kappa_q,
    and the nominal plant's (``params``) in-envelope bound under that cap, T_q [s] and T_q / T."""
    x, C = dock_crossing_curves(scenario, episodes, seed, grid)
    nominal = PlantModel.nominal(params)
    e = params.episode
    T = float(time_optimal.bound(nominal, e.x0, e.v0, params, envelope=True)[0])
    xa = x[::-1]  # ascending for np.interp
    rows = []
    for q in shares:
        if not 0.0 < q <= 1.0:
            raise ConfigError(f"shares: each must be in (0, 1], got {q}")
        kappa = np.quantile(C, 1.0 - q, axis=1, method="lower")  # (K,): a share >= q of the draws keep it at each x
        kept = float(((C >= kappa[:, None]) & (C > 0.0)).all(axis=0).mean())  # C = 0: not even from rest
        ka = kappa[::-1]

        def cap(X, ka=ka):  # past the dock the curve does not apply (its own envelope cap does)
            return np.where(X > 0.0, np.interp(X, xa, ka), np.inf)

        Tq = float(time_optimal.bound(nominal, e.x0, e.v0, params, envelope=True, speed_cap=cap)[0])
        rows.append({"share": float(q), "kept_in_envelope": kept, "nominal_time_s": Tq, "nominal_over_bound": Tq / T, "bound_s": T})
    return rows
