"""Propulsion minus hydrodynamic resistance acting on the UUV along x.

Sign convention of the whole package: x > 0 on the run-out side, the dock at x = 0, and
v > 0 moving away from the dock; H > 0 pushes the UUV outward (away from the dock).
"""

from __future__ import annotations

import numpy as np

TOWING, LITERAL = 0, 1


def net_hydro_force(v, thrust, drag_coeff, rel_water_speed, bias, towing):
    """H(v) [N] for velocity v [m/s].

    towing:  H = F_P + b - c (u_w + v)|u_w + v|  (station keeping in a relative flow u_w;
             F_P = c u_w^2 makes H(0) = b)
    literal: H = F_P - c v|v|                   (constant thrust, resistance on v)

    ``towing`` is a bool or a boolean array (per environment); the other arguments are floats
    or arrays broadcastable with v. thrust [N], drag_coeff [N s^2/m^2], rel_water_speed [m/s],
    bias [N].
    """
    if isinstance(towing, bool):  # one mode for the whole batch: no per-element select
        if towing:
            u = rel_water_speed + v
            return thrust + bias - drag_coeff * u * np.abs(u)
        return thrust - drag_coeff * v * np.abs(v)
    u = np.where(towing, rel_water_speed + v, v)
    return thrust + np.where(towing, bias, 0.0) - drag_coeff * u * np.abs(u)
