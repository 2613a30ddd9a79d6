"""The plant as a control engineer writes it down: forces and accelerations in closed form.

One object, two uses: the time-optimal bound evaluates it with each episode's *true* constants
(``PlantModel.of_env``), the model-based feedforward of the envelope-tracking controller with the
*nominal* ones (``PlantModel.nominal``), as a real controller would. Every constant is an array
of shape (n,) (one per environment) keyed by the dotted names of ``envs.params.PERTURBABLE``.

Sign convention as in the simulator: x > 0 on the run-out side, v > 0 away from the dock,
dv/dt = (H(v) - 2 g(x) T) / m with T >= 0 the exit tension of one cable leg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from envs import geometry, hydraulics, hydrodynamics
from envs.arresting_gear import ArrestingGearVectorEnv
from envs.friction import stribeck_mu
from envs.params import EnvParams
from envs.scenarios import nominal_values


@dataclass(frozen=True)
class PlantModel:
    values: dict[str, np.ndarray]  # dotted name -> (n,) constants
    params: EnvParams  # limits, modes and the nominal inner loop

    @classmethod
    def nominal(cls, params: EnvParams, n: int = 1) -> "PlantModel":
        return cls({k: np.full(n, v, dtype=float) for k, v in nominal_values(params).items()}, params)

    @classmethod
    def of_env(cls, env: ArrestingGearVectorEnv) -> "PlantModel":
        """The constants each environment of ``env`` runs with now (after its reset draws)."""
        return cls({k: v.copy() for k, v in env.values.items()}, env.params)

    @property
    def n(self) -> int:
        return self.values["uuv.mass"].size

    def take(self, idx) -> "PlantModel":
        """The model of a subset (or a repetition) of the environments."""
        return PlantModel({k: v[idx] for k, v in self.values.items()}, self.params)

    # ------------------------------------------------------------------ pieces
    def hydro(self, v):
        """H(v) [N]: propulsion minus resistance, positive outward."""
        V = self.values
        return hydrodynamics.net_hydro_force(v, V["hydro.thrust"], V["hydro.drag_coeff"], V["hydro.rel_water_speed"],
                                             V["hydro.bias"], self.params.hydro.mode == "towing")

    def g(self, x):
        """Direction cosine g(x) [-] of a cable leg."""
        return geometry.direction_cosine(x, self.values["geometry.half_span"])

    def mu(self, w):
        """Stribeck friction coefficient [-] at slip speed w [m/s] (mu_s held >= mu_c, as in the env)."""
        V = self.values
        mu_s = np.maximum(V["friction.mu_s"], V["friction.mu_c"])
        delta = V["friction.delta"]
        delta = 1.0 if np.all(delta == 1.0) else delta
        return stribeck_mu(w, mu_s, V["friction.mu_c"], V["friction.v_s"], delta, V["friction.viscous"])

    def tension_ratio(self, w):
        """Exit tension / drive force [-] at cable speed w [m/s]: exp(-mu phi) reeling in (w >= 0,
        w = 0 meaning breakaway into reel-in, at mu_s), exp(+mu phi) paying out (w < 0)."""
        sign = np.where(w < 0.0, -1.0, 1.0)
        return np.exp(-sign * self.mu(w) * self.values["friction.wrap_angle"])

    def drive_force_max(self, w):
        """Steady drive force [N] at full command and cable speed w [m/s]: the nominal inner
        loop's current for F_max into the true valve and motor, relief valve at +-P_s."""
        p, V = self.params, self.values
        d = p.drive
        if d.model == "ideal":
            return np.full(np.shape(w), d.force_max)
        i = hydraulics.valve_current(d.force_max, w, d.K_q, d.K_c + d.C_tm, d.D_m, d.eta_m, d.drum_radius, d.current_max)
        K_ce = V["drive.K_c"] + V["drive.C_tm"]
        P = np.clip(hydraulics.steady_pressure(i, w, V["drive.K_q"], K_ce, V["drive.D_m"], V["drive.drum_radius"]),
                    0.0, d.supply_pressure)
        return hydraulics.drive_force(P, V["drive.D_m"], V["drive.eta_m"], V["drive.drum_radius"])

    def accel(self, x, v, tension):
        """dv/dt [m/s^2] for exit tension [N] per leg."""
        return (self.hydro(v) - 2.0 * self.g(x) * tension) / self.values["uuv.mass"]

    def max_tension(self, x, v):
        """Largest exit tension [N] the drive can put on the UUV at (x, v)."""
        w = geometry.cable_speed(x, v, self.values["geometry.half_span"])
        return self.drive_force_max(w) * self.tension_ratio(w)
