"""Where the UUV would come to rest if the cable went slack now: the braking problem in one number.

The cable cannot push, so the only brake is the water: with zero tension the UUV, moving toward
the dock at speed s = -v > 0, is slowed by H(v) = F_P + b - c (u_w - s)^2 = A + B s - c s^2 > 0
(towing reading, envs.hydrodynamics; A = F_P + b - c u_w^2 = b when thrust balances drag at u_w,
B = 2 c u_w). Its coast distance to rest is

    d(s) = m * integral_0^s sigma / (A + B sigma - c sigma^2) dsigma
         = m / (c (r2 - r1)) * [r1 ln((s - r1) / -r1) - r2 ln((r2 - s) / r2)]

with r1 < 0 < r2 the roots of A + B sigma - c sigma^2 (partial fractions; valid for s < r2, the
speed at which drag would balance thrust). From 0.05 m/s, nominally, d = 1.36 m and the coast
takes 76 s (tests/test_docking.py): this is the decision a 5 s discount horizon cannot see.

``stop_point(x, v) = x - d(max(-v, 0))`` is that rest position [m] for motion in -x (the reel-in
direction on the run-out side, and away from the dock after an overshoot, where H slows it too);
moving in +x the water does not stop the UUV (H accelerates it to the outward drift speed), so
there it is x itself. The reward variants (``env.reward.*_position: stop_point``) and the policy
feature (``algo.features: stop_point``) read it, always with the *nominal* constants: a
controller does not know the perturbed plant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from envs.params import ConfigError, EnvParams


@dataclass(frozen=True)
class CoastModel:
    """Constants of d(s): scale m / (c (r2 - r1)) [s], roots r1 < 0 < r2 [m/s]."""

    scale: float  # m / (c (r2 - r1)) [s]
    r1: float  # [m/s], < 0
    r2: float  # [m/s], > 0: the coast formula holds for s < r2

    @classmethod
    def nominal(cls, p: EnvParams) -> "CoastModel":
        """From the nominal constants of ``p`` (towing reading only)."""
        if p.hydro.mode != "towing":
            raise ConfigError("env.hydro.mode: the stop-point reading needs the towing model (the literal thrust never lets the UUV coast to rest)")
        c, u = p.drag_coeff, p.hydro.rel_water_speed
        A, B = p.hydro.thrust + p.hydro.bias - c * u * u, 2.0 * c * u
        if A <= 0.0:
            raise ConfigError(f"env.hydro.bias: the stop point needs an outward net force at rest (F_P + b - c u_w^2 = {A:g} N)")
        disc = math.sqrt(B * B + 4.0 * c * A)
        r1, r2 = (B - disc) / (2.0 * c), (B + disc) / (2.0 * c)
        return cls(scale=p.uuv.mass / (c * (r2 - r1)), r1=r1, r2=r2)

    def distance(self, s):
        """Coast distance to rest [m] from speed s [m/s] toward the dock (array); s is held in
        [0, 0.99 r2]. wsr_ppo.algos.features.StopPointFeature writes the same line in torch."""
        s = np.clip(s, 0.0, 0.99 * self.r2)
        return self.scale * (self.r1 * np.log((s - self.r1) / -self.r1) - self.r2 * np.log((self.r2 - s) / self.r2))

    def stop_point(self, x, v, speed_cap=None):
        """Rest position [m] if the cable went slack now, x - d(max(-v, 0)); x [m], v [m/s].
        ``speed_cap`` [m/s] (array or None): the approach speed is first capped at it (the reward's
        ``stop_speed_cap: envelope`` passes v_limit(x), so speed above the envelope moves x_s no further)."""
        s = np.maximum(-np.asarray(v, dtype=float), 0.0)
        return x - self.distance(s if speed_cap is None else np.minimum(s, speed_cap))
