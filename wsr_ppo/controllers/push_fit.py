"""The water's push at the dock speed, fitted from the load cell: a deployable estimate.

Near the dock the cable has no braking authority left (g(x) -> 0), so the last decimetres are a
coast braked by the water alone, by the push H(-v_min) [N] (envs.scenarios.dock_push). The load-cell
tracker (wsr_ppo.controllers.envelope_load_cell) estimates only the *offset* of H at the current speed
and extrapolates with the nominal drag's shape; a +-10% drag or water speed moves the slope of H by
+-20% (+-2300 N s/m), so the extrapolation from 0.04 m/s to 6 mm/s can be off by tens of newtons (an estimate:
that slope change times the 0.034 m/s between the speeds), the size of the pushes that decide the lost plants (docs/results/safe_docking/lost_plants.md).

``PushFit`` instead fits the UUV's whole force balance over the episode so far. Each step of dt [s]
gives, with the pull F [N] the load cell read over it (the arresting force toward the dock),

    m (v_k - v_{k-1}) / dt = H(v_bar) - F,   v_bar = (v_k + v_{k-1}) / 2,   H(v) = a0 + a1 v + a2 v^2

exact for the towing model while the UUV moves slower than the water (u_w + v > 0; the literal one
too while v < 0). The four unknowns (a0 [N], a1 [N s/m], a2 [N s^2/m^2], the mass m [kg]) are a
linear least-squares problem, solved each step from running sums (Bayesian linear regression, a
Gaussian prior at the nominal plant), so the estimate uses every step since the episode began and
needs no window. The push it gives is H(-v_min) = a0 - a1 v_min + a2 v_min^2.

Choices fixed in advance, by physics, not tuned: the prior's standard deviation ``prior_rel`` (0.3)
x the nominal value of each term (a0's: x the nominal thrust F_P, of which a0 is a small difference),
and the residual's ``sd`` (10 N per step: a load cell's error and the step's model error). Only
the hydrodynamic force is fitted; the cable's friction is behind the load cell, so it needs none.
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams
from envs.scenarios import nominal_values
from wsr_ppo.controllers.model import PlantModel

#: the acceleration regressor's scale [m/s^2] (1 mm/s^2: the nominal UUV's full-force acceleration is 4)
ACCEL_SCALE = 1.0e-3


def nominal_terms(params: EnvParams) -> np.ndarray:
    """(a0 [N], a1 [N s/m], a2 [N s^2/m^2], m [kg]) of the nominal plant: H's quadratic through -v_max, 0, v_max."""
    model = PlantModel.nominal(params, 1)
    s = params.reward.v_max
    h_minus, h0, h_plus = (float(model.hydro(np.array([v]))[0]) for v in (-s, 0.0, s))
    return np.array([h0, (h_plus - h_minus) / (2 * s), (h_plus + h_minus - 2 * h0) / (2 * s * s), nominal_values(params)["uuv.mass"]])


class PushFit:
    """Per environment of a batch, the least-squares force balance of the steps seen (module docstring).
    ``prior_rel`` [-]: the prior's standard deviation / each nominal term; ``sd`` [N]: a step's residual."""

    def __init__(self, params: EnvParams, prior_rel: float = 0.3, sd: float = 10.0):
        if not prior_rel > 0 or not sd > 0:
            raise ValueError(f"prior_rel and sd must be > 0, got {prior_rel}, {sd}")
        self.dt, self.v_min = params.episode.dt, params.reward.v_min
        # regressors in units that make the four columns comparable: theta' = (a0, a1 v_max, a2 v_max^2, m ACCEL_SCALE) [N]
        self._scale = np.array([1.0, params.reward.v_max, params.reward.v_max ** 2, ACCEL_SCALE])
        self.nominal = nominal_terms(params)
        theta0 = self.nominal * self._scale
        prior_sd = prior_rel * np.abs(theta0)
        prior_sd[0] = prior_rel * abs(nominal_values(params)["hydro.thrust"])
        self._P0 = np.diag(1.0 / prior_sd ** 2)  # prior precision [1/N^2]
        self._b0 = self._P0 @ theta0
        self._w = 1.0 / sd ** 2
        self._S = self._r = self._v = None

    def reset(self, v) -> None:
        """A new batch whose UUVs are at velocities ``v`` [m/s]: the prior alone."""
        v = np.asarray(v, dtype=float)
        self._S = np.broadcast_to(self._P0, (v.size, 4, 4)).copy()
        self._r = np.broadcast_to(self._b0, (v.size, 4)).copy()
        self._v = v.copy()

    def step(self, v, pull) -> None:
        """One step more: the velocities ``v`` [m/s] it ended at and the pull [N] the load cell read over it."""
        v = np.asarray(v, dtype=float)
        a = (v - self._v) / self.dt
        vb = 0.5 * (v + self._v) / self._scale[1]
        phi = np.stack((np.ones_like(v), vb, vb * vb, -a / ACCEL_SCALE), axis=1)
        self._S += self._w * phi[:, :, None] * phi[:, None, :]
        self._r += self._w * phi * np.asarray(pull, dtype=float)[:, None]
        self._v = v

    def terms(self) -> np.ndarray:
        """(n, 4): the posterior mean of (a0 [N], a1 [N s/m], a2 [N s^2/m^2], m [kg]) per environment."""
        return np.linalg.solve(self._S, self._r[:, :, None])[:, :, 0] / self._scale

    def push(self) -> np.ndarray:
        """(n,) the fitted H(-v_min) [N]."""
        t = self.terms()
        return t[:, 0] - t[:, 1] * self.v_min + t[:, 2] * self.v_min ** 2
