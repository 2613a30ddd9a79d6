"""The time-optimal bound: the shortest recovery any controller can reach from a given start.

Minimum-time docking of a 1-D mass under bounded pull is a speed-profile problem (as in time-optimal
path tracking, Bobrow et al. 1985): along the approach, the speed u = -v toward the dock can at no
position x exceed
  * the forward curve  F(x): full pull from the start (x0, v0), the most speed any force history
    can have built up by x,
  * the backward curves B_e(x): maximum braking, integrated backwards from entering the success
    box at x_e with |v| = delta_v, the most speed from which the box can still be entered at x_e,
  * the velocity envelope of paper 4.2 (``envelope=True``) and the safe speed; with the envelope
    also the dock-crossing curve: the slack-cable coast backwards from (0, v_min). An exit before
    the dock still coasts across it afterwards, where the cable cannot brake and the envelope is
    v_min; a plant whose water cannot slow it to v_min there (a net inward push at rest) has no
    bound inside the envelope, though it may enter the box at delta_v.
So every trajectory takes at least  T_e = integral dx / min(F, B_e, envelope)  to dock at x_e, and
the bound is min over x_e of T_e. "Full pull" is the largest steady drive force of the hydraulics
at full command, times the capstan ratio at the slip speed (breakaway at mu_s); "maximum braking"
is a slack cable on the run-out side (a cable cannot push) and full pull past the dock, where it
pulls back. All with the episode's true constants, on the simulator's own force laws.

Assumptions, stated: the approach is monotone (no excursion away from the dock, none past the
box and back; an initial outward speed is first stopped at full pull, which is the fastest way to
stop it), and the drive force never exceeds its steady full-command value (the hydraulic lag only
delays it). Exits x_e are a grid across the box; each T_e is integrated only up to the next
shallower exit, so the minimum stays a lower bound between grid points. The quadrature
(Heun in u^2/2 over ``grid`` steps, dt = 2 dx / (u_k + u_k+1)) is second-order accurate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from envs.params import EnvParams
from envs.reward import velocity_limit
from wsr_ppo.controllers.model import PlantModel


def _pull(model: PlantModel, x, u):
    """Largest du/dt [m/s^2] toward the dock at position x with approach speed u (>= 0)."""
    v = -u
    T = np.where(model.g(x) > 0.0, model.max_tension(x, v), 0.0)
    return -model.accel(x, v, T)


def _brake(model: PlantModel, x, u, before_dock: bool | None = None):
    """Largest deceleration -du/dt [m/s^2] of the approach: slack cable before the dock, full
    pull past it (where the cable pulls back toward x = 0). ``before_dock``: whether every x > 0,
    if the caller knows it already."""
    v = -u
    if before_dock is None:
        before_dock = bool(np.all(x > 0.0))
    if before_dock:  # the common case: before the dock the cable goes slack
        return model.hydro(v) / model.values["uuv.mass"]
    T = np.where(model.g(x) < 0.0, model.max_tension(x, v), 0.0)
    return model.accel(x, v, T)


def _stop_outward(model: PlantModel, x0, v0, h: float = 0.005):
    """Full pull on an initially outward-moving UUV until it stops: (time [s], position [m])."""
    x, v, t = x0.astype(float).copy(), v0.astype(float).copy(), np.zeros_like(x0, dtype=float)
    moving = v > 0.0

    def a(xx, vv):
        return model.accel(xx, vv, model.max_tension(xx, vv))

    while moving.any():
        a1 = a(x, v)
        a2 = a(x + v * h, v + a1 * h)
        v_new = v + 0.5 * h * (a1 + a2)
        frac = np.where(v_new < 0.0, v / np.where(v - v_new == 0.0, 1.0, v - v_new), 1.0)  # part of h to rest
        step = np.where(moving, frac * h, 0.0)
        x = x + np.where(moving, 0.5 * (v + np.maximum(v_new, 0.0)) * step, 0.0)
        t = t + step
        v = np.where(moving, np.maximum(v_new, 0.0), v)
        moving &= v > 0.0
    return t, x


@dataclass(frozen=True)
class Solution:
    """The bound and its speed profiles, per environment (columns)."""

    time: np.ndarray  # (n,) [s] the bound; inf where no monotone docking exists
    x: np.ndarray  # (grid+1, n) [m] positions, from the start (stopped) to the far edge of the box
    speed: np.ndarray  # (grid+1, n) [m/s] min(F, B_e*, caps): the time-optimal approach speed
    braking: np.ndarray  # (grid+1, n) [m/s] min(B_e*, caps): the fastest speed from which the box is still reached
    k_exit: np.ndarray  # (n,) grid index of the best exit e* (nan in the profiles beyond it)


def solve(model: PlantModel, x0, v0, params: EnvParams, envelope: bool = True, grid: int = 4000, exits: int = 81,
          speed_cap=None) -> Solution:
    """The bound per environment and the speed profiles that attain it (see the module).
    ``speed_cap``: an extra cap on the approach speed, u(x) [m/s] of positions x [m] (a callable on
    arrays), e.g. a coast curve that other plants keep (wsr_ppo.analysis.frontier)."""
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (model.n,)).copy()
    v0 = np.broadcast_to(np.asarray(v0, dtype=float), (model.n,)).copy()
    e, r = params.episode, params.reward
    t0, xs = _stop_outward(model, x0, v0)
    us = np.maximum(-v0, 0.0)
    X = xs + (-e.success_x_tol - xs) * (np.arange(grid + 1)[:, None] / grid)  # (K+1, n), descending
    dx = (xs + e.success_x_tol) / grid  # (n,) > 0
    cap = np.full_like(X, 0.5 * e.safe_v_max**2)
    if envelope:
        cap = np.minimum(cap, 0.5 * velocity_limit(X, r) ** 2)
        cap = np.minimum(cap, _dock_crossing(model, X, dx, velocity_limit(0.0, r)))
    if speed_cap is not None:
        cap = np.minimum(cap, 0.5 * np.asarray(speed_cap(X), dtype=float) ** 2)

    # --- forward curve: full pull from the start, never above the caps (energies per mass, u^2 / 2)
    Ef = np.empty_like(X)
    Ef[0] = np.minimum(0.5 * us**2, cap[0])
    for k in range(grid):
        a0 = _pull(model, X[k], np.sqrt(2.0 * Ef[k]))
        pred = np.maximum(Ef[k] + a0 * dx, 0.0)
        a1 = _pull(model, X[k + 1], np.sqrt(2.0 * pred))
        Ef[k + 1] = np.clip(Ef[k] + 0.5 * (a0 + a1) * dx, 0.0, cap[k + 1])

    # --- exits across the box, shallow to deep; the backward curves of all exits at once,
    # columns j * n + i for exit j of environment i; then the best exit's profiles again, stored
    J, n = exits, model.n
    k_first = np.argmax(X < e.success_x_tol, axis=0)  # first grid point inside the box
    k_exit = np.round(k_first + (grid - k_first) * np.linspace(0.0, 1.0, J)[:, None]).astype(int)  # (J, n)
    k_prev = np.concatenate([k_first[None, :] - 1, k_exit[:-1]])  # the next shallower exit
    cols = np.tile(np.arange(n), J)
    T = _backward(model.take(cols), X, dx, cap, Ef, cols, k_exit.reshape(-1), k_prev.reshape(-1), e.success_v_tol)[0]
    j_best = np.argmin(T.reshape(J, n), axis=0)
    i = np.arange(n)
    T, U, Ub = _backward(model, X, dx, cap, Ef, i, k_exit[j_best, i], k_prev[j_best, i], e.success_v_tol, store=True)
    return Solution(time=t0 + T, x=X, speed=U, braking=Ub, k_exit=k_exit[j_best, i])


def dock_crossing_speed(model: PlantModel, X, v_dock: float) -> np.ndarray:
    """(K, n) [m/s]: at positions X [m] ((K, n), descending from the start to the dock or past it,
    evenly spaced per column), the fastest approach speed of each plant from which the slack-cable coast
    still crosses the dock no faster than v_dock [m/s]; inf at and past the dock."""
    X = np.asarray(X, dtype=float)
    return np.sqrt(2.0 * _dock_crossing(model, X, X[0] - X[1], v_dock))


def _dock_crossing(model: PlantModel, X, dx, v_dock: float):
    """u^2 / 2 [m^2/s^2] of the fastest approach at each grid position X before the dock from which
    the UUV still crosses it no faster than v_dock [m/s]: maximum braking (``_backward``, uncapped)
    integrated backwards from (0, v_dock); inf at and past the dock. 0 where even a UUV at rest there
    would arrive faster (a net inward force at rest, H(0) < 0: the cable cannot push back)."""
    n = X.shape[1]
    k0 = np.argmax(X <= 0.0, axis=0)  # first grid point at or past the dock: the "exit" of the coast
    free = np.full(X.shape, np.inf)
    Ub = _backward(model, X, dx, free, free, np.arange(n), k0, k0, v_dock, store=True)[2]
    return np.where(np.arange(X.shape[0])[:, None] < k0, 0.5 * Ub**2, np.inf)


def _backward(model, X, dx, cap, Ef, cols, kx, kp, v_tol: float, store: bool = False):
    """Maximum braking backwards from each column's exit index kx; the time of min(F, B, caps)
    from the start up to index kp. Column c belongs to environment cols[c]. Returns (time (c,),
    and with ``store`` the profiles min(F, B, caps) and min(B, caps), nan beyond the exit).

    The hot loop of every bound: one step per grid point, so the number of array operations per
    step is its cost. What does not change along the loop is computed once (2 dx, the exit's
    energy, which rows lie before the dock), and a mask is applied only on the steps where it can
    select anything (a column whose exit lies at or above k; one whose time stops below k): the same
    arithmetic on every element, so the same bits."""
    grid = X.shape[0] - 1
    dxc, two_dxc = dx[cols], 2.0 * dx[cols]
    e_exit = 0.5 * v_tol**2
    before_dock = np.all(X[:, np.unique(cols)] > 0.0, axis=1)  # (K+1,) every column's x > 0 at row k
    kx_min, kp_min, kp_max = (int(kx.min()), int(kp.min()), int(kp.max())) if cols.size else (grid, 0, 0)
    exits = set(kx.tolist())
    Eb, T = np.full(cols.size, np.inf), np.zeros(cols.size)
    U = Ub = None
    if store:
        U, Ub = np.full((grid + 1, cols.size), np.nan), np.full((grid + 1, cols.size), np.nan)
    u_next = x_next = None
    with np.errstate(divide="ignore"):
        for k in range(grid, -1, -1):
            xk, capk = X[k, cols], cap[k, cols]
            if k < grid:  # brake backwards from k + 1 to k (columns whose exit lies deeper than k)
                live = k < kx
                E0 = np.where(live, Eb, 0.0) if k >= kx_min else Eb
                b0 = _brake(model, x_next, np.sqrt(2.0 * E0), bool(before_dock[k + 1]))
                b1 = _brake(model, xk, np.sqrt(2.0 * np.maximum(E0 + b0 * dxc, 0.0)), bool(before_dock[k]))
                Eb_new = np.minimum(np.maximum(Eb + 0.5 * (b0 + b1) * dxc, 0.0), capk)  # np.clip's arithmetic
                Eb = np.where(live, Eb_new, Eb) if k >= kx_min else Eb_new
            if k in exits:  # (above its exit a column's Eb is still the inf it started with: no step is live there)
                Eb = np.where(k == kx, np.minimum(e_exit, capk), Eb)
            u = np.sqrt(2.0 * np.minimum(Eb, Ef[k, cols]))
            if store:
                U[k] = np.where(k <= kx, u, np.nan)
                Ub[k] = np.where(k <= kx, np.sqrt(2.0 * np.minimum(Eb, capk)), np.nan)
            if u_next is not None and k < kp_max:  # time over [k, k + 1], up to the next shallower exit only
                dt = two_dxc / (u + u_next)
                T += dt if k < kp_min else np.where(k < kp, dt, 0.0)
            u_next, x_next = u, xk
    return T, U, Ub


def bound(model: PlantModel, x0, v0, params: EnvParams, envelope: bool = True, **kw) -> np.ndarray:
    """Minimum recovery time [s] per environment (inf: no monotone docking is possible)."""
    return solve(model, x0, v0, params, envelope, **kw).time


def trajectory(sol: Solution, i: int = 0):
    """The time-optimal motion of environment i as time series: (t [s], x [m], v [m/s]), from
    the start (after stopping any outward motion) to the best exit."""
    k = int(sol.k_exit[i]) + 1
    x, u = sol.x[:k, i], sol.speed[:k, i]
    with np.errstate(divide="ignore"):
        dt = 2.0 * np.abs(np.diff(x)) / (u[:-1] + u[1:])
    return np.concatenate([[0.0], np.cumsum(dt)]), x, -u
