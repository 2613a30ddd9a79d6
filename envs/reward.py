"""The hybrid reward of paper 4.2 (Table 1): base penalty + PBRS + terminal bonus.

    r_base  = -k1 |x| - k2 max(0, |v| - v_limit(x)),  v_limit = clip(sqrt(2 a_p |x|), v_min, v_max)
    r_pbrs  = gamma Phi(x_t) - Phi(x_{t-1}),            Phi(x) = k3 max(0, 1 - |x| / x_max)
    r_final = k4 if |x| < delta_x and |v| < delta_v else 0

Base and bonus are evaluated on the state reached by the step. The reward knows nothing of
the simulator or the trainer; it is a pure function of states.

Beyond the paper (off by default): ``penalty_position`` / ``pbrs_position: stop_point`` make the
k1 |x| penalty / the potential read the stop point x_s (envs.braking: where the UUV would rest if
the cable went slack now) instead of x. Coasting leaves x_s unchanged, pulling too hard moves it
past the dock at once, so the consequence of a braking decision ~50 s before docking shows in the
reward of the step that makes it. The envelope term and the bonus always read the true state.
"""

from __future__ import annotations

import numpy as np

from envs.params import RewardParams


def velocity_limit(x, p: RewardParams):
    """Velocity envelope v_limit(x) [m/s] for position x [m]."""
    return np.clip(np.sqrt(2.0 * p.a_p * np.abs(x)), p.v_min, p.v_max)


def envelope_excess(x, v, p: RewardParams):
    """|v| - v_limit(x) [m/s] for x [m], v [m/s]: > 0 above the velocity envelope. The k2 penalty
    and the cost both read it (the env computes it once per step)."""
    return np.abs(v) - velocity_limit(x, p)


def envelope_cost(x, v, p: RewardParams, excess=None):
    """Per-step cost [cost units]: max(0, |v| - v_limit(x) + cost_margin) / cost_unit, the excess of
    the speed over the velocity envelope (x [m], v [m/s]; ``excess``: envelope_excess, if known);
    what a constrained agent keeps small."""
    excess = envelope_excess(x, v, p) if excess is None else excess
    return np.maximum(0.0, excess + p.cost_margin) / p.cost_unit


def potential(x, p: RewardParams):
    """Phi(x) [-]: k3 at the dock, falling linearly to 0 at |x| = x_max."""
    return p.k3 * np.maximum(0.0, 1.0 - np.abs(x) / p.x_max)


def base_penalty(x, v, p: RewardParams, x_pen=None, excess=None):
    """-k1 |x_pen| - k_overshoot max(0, -x_pen) - k2 (|v| - v_limit(x))^+ [-]; x_pen is the position the
    penalty reads (x itself unless given: the stop point of ``penalty_position``); ``excess``:
    envelope_excess(x, v), if known."""
    x_pen = x if x_pen is None else x_pen
    excess = envelope_excess(x, v, p) if excess is None else excess
    over = p.k_overshoot * np.maximum(0.0, -x_pen) if p.k_overshoot else 0.0
    return -p.k1 * np.abs(x_pen) - over - p.k2 * np.maximum(0.0, excess)


def reward_terms(phi_prev, x, v, success, terminated, p: RewardParams, x_stop=None, excess=None):
    """Per-term rewards of one step (arrays): (base, pbrs, final, total, phi_new).

    phi_prev is Phi of the state the step started from; x, v [m, m/s] the state reached;
    x_stop [m] its stop point (needed only where ``p`` reads it); ``excess``: envelope_excess(x, v),
    if already computed. Terms switched off in ``p`` are reported as zero and left out of the total.
    """
    phi_new = potential(x_stop if p.pbrs_position == "stop_point" else x, p)
    phi_next = np.where(terminated, 0.0, phi_new) if p.pbrs_terminal == "zero" else phi_new
    zero = np.zeros_like(x)
    base = base_penalty(x, v, p, x_stop if p.penalty_position == "stop_point" else x, excess) if p.use_base else zero
    pbrs = p.gamma * phi_next - phi_prev if p.use_pbrs else zero
    final = np.where(success, p.k4, 0.0) if p.use_terminal else zero
    return base, pbrs, final, base + pbrs + final, phi_new
