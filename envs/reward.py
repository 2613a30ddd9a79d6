"""The hybrid reward of paper 4.2 (Table 1): base penalty + PBRS + terminal bonus.

    r_base  = -k1 |x| - k2 max(0, |v| - v_limit(x)),  v_limit = clip(sqrt(2 a_p |x|), v_min, v_max)
    r_pbrs  = gamma Phi(x_t) - Phi(x_{t-1}),            Phi(x) = k3 max(0, 1 - |x| / x_max)
    r_final = k4 if |x| < delta_x and |v| < delta_v else 0

Base and bonus are evaluated on the state reached by the step. The reward knows nothing of
the simulator or the trainer; it is a pure function of states.
"""

from __future__ import annotations

import numpy as np

from envs.params import RewardParams


def velocity_limit(x, p: RewardParams):
    """Velocity envelope v_limit(x) [m/s] for position x [m]."""
    return np.clip(np.sqrt(2.0 * p.a_p * np.abs(x)), p.v_min, p.v_max)


def potential(x, p: RewardParams):
    """Phi(x) [-]: k3 at the dock, falling linearly to 0 at |x| = x_max."""
    return p.k3 * np.maximum(0.0, 1.0 - np.abs(x) / p.x_max)


def base_penalty(x, v, p: RewardParams):
    return -p.k1 * np.abs(x) - p.k2 * np.maximum(0.0, np.abs(v) - velocity_limit(x, p))


def reward_terms(phi_prev, x, v, success, terminated, p: RewardParams):
    """Per-term rewards of one step (arrays): (base, pbrs, final, total, phi_new).

    phi_prev is Phi of the state the step started from; x, v [m, m/s] the state reached.
    Terms switched off in ``p`` are reported as zero and left out of the total.
    """
    phi_new = potential(x, p)
    phi_next = np.where(terminated, 0.0, phi_new) if p.pbrs_terminal == "zero" else phi_new
    zero = np.zeros_like(x)
    base = base_penalty(x, v, p) if p.use_base else zero
    pbrs = p.gamma * phi_next - phi_prev if p.use_pbrs else zero
    final = np.where(success, p.k4, 0.0) if p.use_terminal else zero
    return base, pbrs, final, base + pbrs + final, phi_new
