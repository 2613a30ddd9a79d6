"""Per-episode draws of initial state and parameters (paper 5.3), seeded per environment.

Each environment owns a random stream keyed by its *global* index, SeedSequence(seed,
spawn_key=(index,)), so an environment's episodes do not depend on how many environments are
stepped together or how they are split across worker processes.
"""

from __future__ import annotations

import numpy as np

from envs.hydrodynamics import net_hydro_force
from envs.params import PERTURBABLE, EnvParams

#: draws of ``scenario.feasible: envelope`` before giving up on finding a plant that can dock inside the envelope
MAX_REDRAWS = 1000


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


def perturbed_values(p: EnvParams, factors: dict[str, float], tied: bool | None = None) -> dict[str, float]:
    """Nominal values times their factors; with a tied thrust (``tied``; None: ``scenario.thrust =
    tied``) the thrust is then redefined as what balances the (perturbed) drag at the relative water speed."""
    vals = nominal_values(p)
    for name, f in factors.items():
        vals[name] = vals[name] * f
    if (p.scenario.thrust == "tied") if tied is None else tied:
        vals["hydro.thrust"] = vals["hydro.drag_coeff"] * vals["hydro.rel_water_speed"] ** 2
    return vals


def dock_push(p: EnvParams, vals: dict):
    """The water's net force on a plant with constants ``vals`` (floats or per-environment arrays) at the
    envelope's dock speed, H(-v_min) [N] (envs.hydrodynamics; > 0: outward, braking; the nominal plant's
    169 N): near the dock the cable cannot brake, so the last decimetres are a coast braked by it alone."""
    return net_hydro_force(-p.reward.v_min, vals["hydro.thrust"], vals["hydro.drag_coeff"], vals["hydro.rel_water_speed"], vals["hydro.bias"],
                           p.hydro.mode == "towing")


def nominal_dock_push(p: EnvParams) -> float:
    """``dock_push`` of the nominal plant [N]: the unit of ``algo.told_push``'s input."""
    return float(dock_push(p, nominal_values(p)))


def dockable_in_envelope(p: EnvParams, vals: dict[str, float]) -> bool:
    """Whether a plant with constants ``vals`` can dock inside the velocity envelope: its water still
    brakes it at the envelope's dock speed, H(-v_min) > 0. Near the dock the cable cannot brake
    (g -> 0) and cannot push, so a plant with a net inward push there crosses the dock faster than
    v_min whatever the controller does (wsr_ppo.controllers.time_optimal; it agrees with the
    in-envelope bound on 997 of 1000 compound draws, the 3 others impossible for other reasons)."""
    return bool(dock_push(p, vals) > 0.0)


def draw_plant(p: EnvParams, rng: np.random.Generator) -> tuple[float, float, dict[str, float]]:
    """One episode's (x0 [m], v0 [m/s], {dotted name: value}). With ``scenario.feasible: envelope``
    a plant that cannot dock inside the envelope (``dockable_in_envelope``) is drawn again, so the
    number of uniforms drawn then depends on the outcome. With ``scenario.tied_share`` > 0 one more
    uniform after ``draw``'s says whether this plant's thrust is tied (none is drawn at 0)."""
    share = p.scenario.tied_share
    for _ in range(MAX_REDRAWS):
        x0, v0, factors = draw(p, rng)
        vals = perturbed_values(p, factors, bool(rng.random() < share) if share > 0.0 else None)
        if p.scenario.feasible == "all" or dockable_in_envelope(p, vals):
            return x0, v0, vals
    raise RuntimeError(f"scenario.feasible: envelope: no plant of {MAX_REDRAWS} draws can dock inside the envelope")
