"""Two-pulley cable geometry (paper 3.1, Fig 2).

The cable runs from payout point A at (0, +L) to the UUV hook at (x, 0) and back to B at
(0, -L). Each leg has length l = sqrt(L^2 + x^2) and pulls the hook toward the dock with
tension F_L. The paper writes F_arrest = 2 F_L cos(theta), theta = arctan(L/S); we use the
signed form g(x) = x / sqrt(L^2 + x^2) (= cos theta for x > 0), so that the arresting force
reverses when the UUV overshoots the dock instead of pushing it further (deviation noted in
docs/reproduction.md).
"""

from __future__ import annotations

import numpy as np


def direction_cosine(x, half_span):
    """g(x) = x / sqrt(L^2 + x^2) [-]: the x-component of a unit vector along one cable leg.
    x [m]; half_span L [m]."""
    return x / np.sqrt(half_span * half_span + x * x)


def arresting_force(tension, x, half_span):
    """F_arrest = 2 F_L g(x) [N], positive toward the dock (i.e. acting in -x).
    tension F_L [N] per leg at the hook."""
    return 2.0 * tension * direction_cosine(x, half_span)


def cable_speed(x, v, half_span):
    """Speed at which each leg is reeled in, w = -dl/dt = -g(x) v [m/s] (> 0 reeling in).
    The cable is inextensible, so this is also the slip speed through the outlet and the drum's
    surface speed."""
    return -direction_cosine(x, half_span) * v
