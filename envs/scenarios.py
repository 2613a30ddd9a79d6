"""Per-episode draws of initial state and parameters (paper 5.3), seeded per environment.

Each environment owns a random stream keyed by its *global* index, SeedSequence(seed,
spawn_key=(index,)), so an environment's episodes do not depend on how many environments are
stepped together or how they are split across worker processes.
"""

from __future__ import annotations

import numpy as np

from envs.params import PERTURBABLE, EnvParams


def env_generators(seed: int | None, indices) -> list[np.random.Generator]:
    """One independent generator per global environment index."""
    if seed is None:
        seed = int(np.random.SeedSequence().entropy % (2**63))
    return [np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(i),))) for i in indices]


def nominal_values(p: EnvParams) -> dict[str, float]:
    """Every perturbable parameter at its nominal value (derived drag coefficient filled in)."""
    vals = {name: float(p.get(name)) if p.get(name) is not None else None for name in PERTURBABLE}
    vals["hydro.drag_coeff"] = p.drag_coeff
    return vals


def draw(p: EnvParams, rng: np.random.Generator) -> tuple[float, float, dict[str, float]]:
    """One episode's (x0 [m], v0 [m/s], {dotted name: relative factor}).

    Factors are U(1 - r, 1 + r) for each name in ``scenario.perturb`` (in a fixed order), 1
    elsewhere. The number of uniforms drawn depends only on the config, never on the outcome.
    """
    s = p.scenario
    names = sorted(s.perturb)
    u = rng.random(2 + len(names))
    x0 = p.episode.x0 + s.x0_range * (2.0 * u[0] - 1.0)
    v0 = p.episode.v0 + s.v0_range * (2.0 * u[1] - 1.0)
    factors = {n: 1.0 + s.perturb[n] * (2.0 * u[2 + k] - 1.0) for k, n in enumerate(names)}
    return x0, v0, factors


def perturbed_values(p: EnvParams, factors: dict[str, float]) -> dict[str, float]:
    """Nominal values times their factors; with ``scenario.thrust = tied`` the thrust is then
    redefined as what balances the (perturbed) drag at the relative water speed."""
    vals = nominal_values(p)
    for name, f in factors.items():
        vals[name] = vals[name] * f
    if p.scenario.thrust == "tied":
        vals["hydro.thrust"] = vals["hydro.drag_coeff"] * vals["hydro.rel_water_speed"] ** 2
    return vals
