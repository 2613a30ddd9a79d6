"""Envelope tracking with a load cell on the cable: the braking curve of the plant it measures.

The tracker of wsr_ppo.controllers.envelope follows the *nominal* plant's in-envelope braking curve.
Near the dock the cable has no braking authority left (g(x) -> 0), so a plant with less outward push
at rest than the nominal one coasts across the dock faster than the envelope allows. With the cable's
pull measured (the load cell the learned policies of ``algo.history_pull`` read), a disturbance
observer gives the plant's net hydrodynamic force over the last W steps,

    H_hat = m_nom (mean dv/dt + mean F_arrest / m_nom)        (wsr_ppo.rollout.history: the same numbers)

and from it the net force at rest A_hat = A_nom + H_hat - H_nom(v_bar) [N] (v_bar the window's mean velocity) (A = F_P + b - c u_w^2, the
nominal plant's b = 100 N). The controller is the nominal tracker with A_hat in place of A_nom:
  * reference: margin x the in-envelope braking curve of the nominal plant whose bias gives A_hat,
    interpolated linearly between curves solved once on a grid of A (``A_GRID``), held at its ends;
  * feedforward: the exit tension with H_nom(v) + A_hat - A_nom in place of H_nom(v);
  * feedback: a_d = du_ref/dt + k (u_ref - u), as the nominal tracker's.
Until W steps have passed it is the nominal tracker (the window holds no measurement yet). Only the
offset of H is measured: the drag's shape, the mass, the drive and the friction stay nominal.
``hold`` and ``slew`` shape the command as the nominal tracker's do (wsr_ppo.controllers.envelope).

``EnvelopeLoadCellFit`` is the same tracker with the offset estimate replaced by a least-squares fit of
the whole force balance since the episode began (wsr_ppo.controllers.push_fit): A_hat is the value whose
nominal-shaped H(v) has the fitted push at the dock speed, H(-v_min), as the told tracker of
wsr_ppo.analysis.lost_plants has the true one. Deployable: it reads only the state and the load cell.
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams
from envs.scenarios import nominal_dock_push
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.envelope import CommandShaper, EnvelopeTracking, track
from wsr_ppo.controllers.model import PlantModel
from wsr_ppo.controllers.push_fit import PushFit
from wsr_ppo.rollout.history import ResponseHistory

#: net forces at rest [N] whose braking curves are solved: below about -69 N a plant cannot cross
#: the dock inside the envelope at all (H(-v_min) <= 0); the compound +-10% draws span ~-190 to 390 N
A_GRID = np.array([-60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 130.0, 160.0, 200.0, 260.0, 330.0, 400.0])

_CURVES: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def force_at_rest(push, A_nom: float, push_nom: float) -> np.ndarray:
    """A [N] (held to A_GRID): the net force at rest of the nominal-shaped H(v) = H_nom(v) + A - A_nom whose
    push at the dock speed, H(-v_min), is ``push`` [N]; ``A_nom``, ``push_nom``: the nominal plant's [N]."""
    return np.clip(A_nom + push - push_nom, A_GRID[0], A_GRID[-1])


def braking_curves(params: EnvParams):
    """(x [m] ascending (K,), u_ref [m/s] (K, len(A_GRID)), du_ref/dx [1/s] (K, len(A_GRID))): the
    in-envelope braking curve of the nominal plant with each net force at rest of A_GRID (its bias
    shifted), on one x grid; cached per parameter set, read-only."""
    key = repr(params)
    if key not in _CURVES:
        model = PlantModel.nominal(params, A_GRID.size)
        A_nom = float(model.hydro(np.zeros(1))[0])
        model.values["hydro.bias"] = model.values["hydro.bias"] + (A_GRID - A_nom)
        sol = time_optimal.solve(model, params.episode.x0, params.episode.v0, params, envelope=True)
        x = sol.x[::-1, 0].copy()  # every column starts from the same state: one grid
        U = np.empty((x.size, A_GRID.size))
        for j in range(A_GRID.size):
            ok = ~np.isnan(sol.braking[::-1, j])
            U[:, j] = np.interp(x, x[ok], sol.braking[::-1, j][ok], left=0.0, right=sol.braking[::-1, j][ok][-1])
        curves = (x, U, np.gradient(U, x, axis=0))
        for a in curves:
            a.setflags(write=False)
        _CURVES[key] = curves
    return _CURVES[key]


class EnvelopeLoadCell:
    PARAMS = {**EnvelopeTracking.PARAMS, "window": (lambda w: w >= 1 and float(w).is_integer(), "an integer >= 1 [steps]")}
    reads_pull = True  # envs.closed_loop.run passes the arresting force of each step

    def __init__(self, params: EnvParams, margin: float = 1.0, k: float = 2.0, window: float = 40, slew: float = np.inf, hold: float = 0.0):
        self.margin, self.k = np.asarray(margin, dtype=float), np.asarray(k, dtype=float)
        self.shape = CommandShaper(params, slew, hold)
        w = np.unique(np.asarray(window, dtype=float))  # a tuning grid passes arrays: one window per batch
        if w.size != 1:
            raise ValueError(f"window: one value per batch of environments, got {sorted(w)}")
        self.fmax, self.window = params.drive.force_max, int(w[0])
        self.model = PlantModel.nominal(params, 1)
        self.A_nom = float(self.model.hydro(np.zeros(1))[0])
        self.mass = float(self.model.values["uuv.mass"][0])
        self._x, self._U, self._dU = braking_curves(params)
        self._scale = np.array([params.reward.x_max, params.reward.v_max])
        self.history = ResponseHistory(self.window, params.episode.dt, params.reward.v_max, self.mass, response=False, pull_scale=1.0)
        self._t = None  # steps since the batch started; None: the next call starts one

    def reset(self, n: int) -> None:
        self._t = None
        self.shape.reset()

    def estimate(self, x, v, pull):
        """A_hat [N] per environment, the net force at rest the load cell reads (A_nom until W steps)."""
        obs = np.stack((x, v), axis=1) / self._scale
        if self._t is None or pull is None:
            inputs, self._t = self.history.reset(obs), 0
            self.shape.reset()  # a new batch: its first command is free
        else:
            inputs, self._t = self.history.step(np.zeros(x.shape[0]), obs, pull), self._t + 1
        if self._t < self.window:
            return np.full(x.shape, self.A_nom)
        H_hat = self.mass * inputs[:, -1].astype(float)  # the drift estimate [m/s^2] x the nominal mass
        # beside the nominal H at the window's mean velocity, not the current one: while the water brakes
        # at ~1.4 mm/s^2, H_nom changes by ~30 N over a 4 s window (B = 2 c u_w = 11600 N s/m)
        return np.clip(self.A_nom + H_hat - self.model.hydro(self.history.mean_velocity()), A_GRID[0], A_GRID[-1])

    def reference(self, x, A):
        """(u_ref [m/s], du_ref/dx [1/s]) at positions x [m] for plants with net force at rest A [N]."""
        j = np.clip(np.searchsorted(A_GRID, A, side="right") - 1, 0, A_GRID.size - 2)
        w = (A - A_GRID[j]) / (A_GRID[j + 1] - A_GRID[j])
        u = np.empty((2, x.size))
        du = np.empty((2, x.size))
        for col in np.unique(np.concatenate((j, j + 1))):
            for side, sel in ((0, j == col), (1, j + 1 == col)):
                if sel.any():
                    u[side, sel] = np.interp(x[sel], self._x, self._U[:, col], left=0.0, right=self._U[-1, col])
                    du[side, sel] = np.interp(x[sel], self._x, self._dU[:, col], left=0.0, right=0.0)
        return self.margin * ((1 - w) * u[0] + w * u[1]), self.margin * ((1 - w) * du[0] + w * du[1])

    def __call__(self, x, v, pull=None):
        x, v = np.asarray(x, dtype=float), np.asarray(v, dtype=float)
        A = self.estimate(x, v, pull)
        u_ref, du_dx = self.reference(x, A)
        # the nominal tracker's law with the measured offset on the nominal shape of H
        return self.shape(track(self.model, self.fmax, self.k, x, v, u_ref, du_dx, self.model.hydro(v) + (A - self.A_nom)), x)


class EnvelopeLoadCellFit(EnvelopeLoadCell):
    """The load-cell tracker reading the push at the dock speed from a fit of the force balance
    (module docstring; ``PushFit`` with its fixed prior and residual). Parameters as EnvelopeLoadCell's
    (``window`` keeps only the base's bookkeeping)."""

    def __init__(self, params: EnvParams, **kwargs):
        super().__init__(params, **kwargs)
        self.fit = PushFit(params)
        self.push_nom = nominal_dock_push(params)

    def estimate(self, x, v, pull):
        """A_hat [N] per environment: the nominal-shaped H(v) through the fitted push H(-v_min)."""
        super().estimate(x, v, pull)  # the base's bookkeeping: a new batch resets its command shaper
        if self._t == 0:
            self.fit.reset(v)
        else:
            self.fit.step(v, pull)
        return force_at_rest(self.fit.push(), self.A_nom, self.push_nom)
