"""Capstan friction with a Stribeck coefficient at the bell-shaped outlet (paper 3.2).

A cable slipping over a curved surface with wrap angle phi keeps the tension ratio
T_tight / T_slack = exp(mu phi) (Euler-Eytelwein, the paper's T = T_A e^{mu theta}). The
drive pulls on the drum side with force F_d, the UUV sees the exit tension T:

  reeling in (w > 0, the drum side is tight):  T = F_d exp(-mu(w) phi)
  paying out (w < 0, the UUV side is tight):   T = F_d exp(+mu(w) phi)
  stuck (w = 0): any T in the band [F_d exp(-mu_s phi), F_d exp(+mu_s phi)] is held.

mu(w) = mu_c + (mu_s - mu_c) exp(-(|w|/v_s)^delta) + viscous |w| (paper's Stribeck curve,
written as a friction coefficient; its F_c, F_s are mu_c, mu_s times the normal load).
"""

from __future__ import annotations

import numpy as np


def stribeck_mu(slip_speed, mu_s, mu_c, v_s, delta, viscous=0.0):
    """Friction coefficient [-] at slip speed [m/s] (sign ignored). v_s [m/s], viscous [s/m]."""
    s = np.abs(slip_speed)
    if isinstance(delta, float) and delta == 1.0:  # the paper's shape factor: no pow
        decay = np.exp(-s / v_s)
    else:
        decay = np.exp(-((s / v_s) ** delta))
    return mu_c + (mu_s - mu_c) * decay + viscous * s


def capstan_ratio(slip_speed, mu, wrap_angle):
    """Exit tension / drive force [-] while slipping: exp(-mu phi) reeling in (w > 0),
    exp(+mu phi) paying out (w < 0). mu [-], wrap_angle phi [rad]."""
    return np.exp(-np.sign(slip_speed) * mu * wrap_angle)


def stiction_band(drive_force, mu_s, wrap_angle):
    """(lowest, highest) exit tension [N] that a stuck cable holds for a drive force [N]."""
    k = np.exp(mu_s * wrap_angle)
    return drive_force / k, drive_force * k
