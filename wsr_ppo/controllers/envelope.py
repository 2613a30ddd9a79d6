"""The strong classical reference: track the time-optimal braking curve with model feedforward.

What a control engineer with the plant model would build (the paper's comparison lacks one):
  * reference: margin x the braking curve of the time-optimal bound on the *nominal* model,
    u_ref(x) = margin * min(B(x), envelope(x)) (wsr_ppo.controllers.time_optimal): the fastest
    approach speed from which the box can still be entered, inside the velocity envelope. Before
    the curve is reached the reference is above any reachable speed, so the drive saturates at
    F_max: the bang phase of the time-optimal control comes out of the same law.
  * feedforward: the exit tension that gives the reference's acceleration du_ref/dt =
    (du_ref/dx) v with the nominal hydrodynamics and geometry, T = (H(v) + m a_d) / (2 g(x)),
    divided by the capstan ratio at the measured slip speed (Stribeck mu, breakaway at mu_s) to
    get the drive force: friction compensation.
  * feedback: a_d = du_ref/dt + k (u_ref - u), k [1/s] the speed-error bandwidth.
The controller knows only the nominal constants; perturbed plants see a mismatched model.

Two switches shape the command as a PLC would before the valve (``CommandShaper``, both off by default):
  * ``hold`` [m]: within hold of the dock (x < hold) the command is the full drive force. There the cable's
    geometry leaves the drive little authority (g(x) -> 0); the law, asking for braking the cable cannot give,
    cuts the drive to 0 and slams it to full at the dock (the learned policies ramp it up instead);
  * ``slew`` [N/s]: each step's command lies within slew x dt of the last one (the first step is free): a ramp
    on the set-point. Without it the law steps the full 1800 N where it saturates.
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.model import PlantModel


#: the nominal braking curve per set of parameters (repr: every field): each tuning of the tracker
#: (nominal, robust, robust_feasible) in one comparison shares one solve (~3 s)
_CURVES: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def _braking_curve(params: EnvParams, model: PlantModel):
    """(x [m] ascending, u_ref [m/s], du_ref/dx [1/s]) of the nominal in-envelope braking curve, read-only."""
    key = repr(params)
    if key not in _CURVES:
        sol = time_optimal.solve(model, params.episode.x0, params.episode.v0, params, envelope=True)
        ok = ~np.isnan(sol.braking[:, 0])
        x, ub = sol.x[ok, 0][::-1].copy(), sol.braking[ok, 0][::-1].copy()  # ascending x
        curve = (x, ub, np.gradient(ub, x))
        for a in curve:
            a.setflags(write=False)
        _CURVES[key] = curve
    return _CURVES[key]


def track(model: PlantModel, fmax: float, k, x, v, u_ref, du_dx, H):
    """The tracker's law, drive force [N]: a_d = du_ref/dt + k (u_ref - u) with u = -v [m/s], the
    exit tension T = (H + m a_d) / (2 g(x)) for the net hydrodynamic force H [N] the controller assumes,
    divided by the capstan ratio at the cable speed; (n,) arrays, ``model`` nominal."""
    u = -v
    a_d = du_dx * v + k * (u_ref - u)  # du_ref/dt = (du_ref/dx)(dx/dt), plus feedback
    g = model.g(x)
    tension = (H + model.values["uuv.mass"] * a_d) / np.where(np.abs(g) < 1e-6, 1e-6, 2.0 * g)
    w = -g * v
    drive = np.maximum(tension, 0.0) / model.tension_ratio(w)
    return np.clip(drive, 0.0, fmax)


class CommandShaper:
    """The trackers' ``hold`` [m] and ``slew`` [N/s] (module docstring); off (hold 0, slew inf): the
    command passes unchanged. Parameters may be arrays broadcastable to the batch, as the trackers'."""

    PARAMS = {"slew": (lambda s: s > 0, "> 0 [N/s] (.inf: no limit)"), "hold": (lambda h: h >= 0, ">= 0 [m] (0: off)")}

    def __init__(self, params: EnvParams, slew: float = np.inf, hold: float = 0.0):
        self.max_step = np.asarray(slew, dtype=float) * params.episode.dt  # N per step
        self.hold = np.asarray(hold, dtype=float)
        self.fmax = params.drive.force_max
        self.on = bool(np.isfinite(self.max_step).any() or (self.hold > 0).any())
        self._last = None  # the last command [N] per environment; None: the next step is an episode's first

    def reset(self) -> None:
        self._last = None

    def __call__(self, force, x):
        """The command [N] (n,) for the law's ``force`` [N] at positions ``x`` [m]."""
        if not self.on:
            return force
        force = np.where(x < self.hold, self.fmax, force)
        if self._last is not None:
            force = np.clip(force, self._last - self.max_step, self._last + self.max_step)
        self._last = force
        return force


class EnvelopeTracking:
    PARAMS = {"margin": (lambda m: 0 < m <= 1, "in (0, 1]"), "k": (lambda k: k >= 0, ">= 0 [1/s]"), **CommandShaper.PARAMS}

    def __init__(self, params: EnvParams, margin: float = 0.95, k: float = 0.5, slew: float = np.inf, hold: float = 0.0):
        self.margin, self.k = np.asarray(margin, dtype=float), np.asarray(k, dtype=float)
        self.fmax = params.drive.force_max
        self.model = PlantModel.nominal(params, 1)
        self._x, self._u, self._du = _braking_curve(params, self.model)
        self.shape = CommandShaper(params, slew, hold)

    def reset(self, n: int) -> None:
        self.shape.reset()

    def reference(self, x):
        """(u_ref [m/s], du_ref/dx [1/s]) at positions x [m] (0 past the curve's end)."""
        u = np.interp(x, self._x, self._u, left=0.0, right=self._u[-1])
        du = np.interp(x, self._x, self._du, left=0.0, right=0.0)
        return self.margin * u, self.margin * du

    def __call__(self, x, v):
        x, v = np.asarray(x, dtype=float), np.asarray(v, dtype=float)
        u_ref, du_dx = self.reference(x)
        return self.shape(track(self.model, self.fmax, self.k, x, v, u_ref, du_dx, self.model.hydro(v)), x)
