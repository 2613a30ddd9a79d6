"""The measured plant's braking curve as one more policy input (``algo.braking_curve``), torch-free.

A policy of (x, v) drives every plant through the same states, so it must brake every plant as if its
water pushed as the nominal one does at the dock speed; the plants that push less coast across the
dock too fast (docs/results/safe_docking/lost_plants.md). Told that push outright (``algo.told_push``,
privileged) the learned policy still had to learn what a push means for the braking. This input gives
it the answer a load-cell tracker acts on, from the sensors it has:

    u_ref(x; push_hat) / v_max

the speed [m/s] the in-envelope braking curve of the plant whose water pushes push_hat at the dock
speed allows at the measured x (wsr_ppo.controllers.envelope_load_cell: the nominal plant's curve with
its bias shifted, solved once on a grid of net forces at rest, interpolated bilinearly), with push_hat
the least-squares fit of the force balance from the load cell since the episode began
(wsr_ppo.controllers.push_fit.PushFit: deployable). On the first step the fit is its prior, the
nominal plant.

The braking curve ends where the UUV enters the success box (|x| < 0.1 m): inside it the tracker's
reference is 0 (``box="zero"``, the tracker's and the twenty-second round's). A policy that tracks the input
then stops at the box's edge, outside it (docs/results/safe_docking/round22). ``box="exit"`` holds instead, inside
the box, each curve's speed at its exit, the speed with which the plant may enter the box and still coast into
the dock inside the envelope, capped by the envelope v_limit(x) itself. The cap binds only within ~2 mm of the
dock (on the nominal plant v_limit(x) < its ~10 mm/s exit speed for |x| < 2 mm), and v_limit is symmetric in |x|, so
there the input notches down to v_min and back up as the UUV crosses the dock; the twenty-third round's rung followed
the notch with its command (seed 0 on the nominal plant: 1785 -> 612 -> 1800 N within 3.6 s, most of its force's total
variation), where the cable has no authority (g(x) ~ 0). ``box="exit_uncapped"`` holds each curve's exit speed
inside the box without the cap: no notch. The envelope itself stays a constraint of the training (its cost), not
of this input.

It reads the normalised observation (the env's float32 (x / x_max, v / v_max)) and the cable's pull of
each step, so the rollout (wsr_ppo.rollout.episodes) and every evaluation
(wsr_ppo.analysis.evaluation.force_policy) build it from the same numbers.
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams
from envs.reward import velocity_limit
from envs.scenarios import nominal_dock_push
from wsr_ppo.controllers.envelope_load_cell import A_GRID, braking_curves, force_at_rest
from wsr_ppo.controllers.model import PlantModel
from wsr_ppo.controllers.push_fit import PushFit


class BrakingCurveInput:
    """Per environment of a batch: the braking curve's speed at x for the fitted push, / v_max [-]."""

    BOXES = ("zero", "exit", "exit_uncapped")

    def __init__(self, params: EnvParams, box: str = "zero"):
        if box not in self.BOXES:
            raise ValueError(f"box: one of {self.BOXES}, got {box!r}")
        self.scale = np.array([params.reward.x_max, params.reward.v_max])
        self.fit = PushFit(params)
        self.A_nom = float(PlantModel.nominal(params, 1).hydro(np.zeros(1))[0])
        self.push_nom = nominal_dock_push(params)
        self._x, self._U, _ = braking_curves(params)
        self.box, self.reward_params = box, params.reward
        if box != "zero":  # each column's leading zeros (inside the box) hold its first speed, at the exit
            U = self._U.copy()
            for j in range(U.shape[1]):
                k = int(np.argmax(U[:, j] > 0))
                U[:k, j] = U[k, j]
            self._U = U

    def _value(self, obs) -> np.ndarray:
        x = np.asarray(obs, dtype=np.float64)[:, 0] * self.scale[0]
        A = force_at_rest(self.fit.push(), self.A_nom, self.push_nom)
        j = np.clip(np.searchsorted(A_GRID, A, side="right") - 1, 0, A_GRID.size - 2)
        wa = (A - A_GRID[j]) / (A_GRID[j + 1] - A_GRID[j])
        i = np.clip(np.searchsorted(self._x, x, side="right") - 1, 0, self._x.size - 2)
        wx = np.clip((x - self._x[i]) / (self._x[i + 1] - self._x[i]), 0.0, 1.0)
        U = self._U
        u = (1 - wx) * ((1 - wa) * U[i, j] + wa * U[i, j + 1]) + wx * ((1 - wa) * U[i + 1, j] + wa * U[i + 1, j + 1])
        if self.box == "exit":
            return np.minimum(u, velocity_limit(x, self.reward_params)) / self.scale[1]
        if self.box == "exit_uncapped":
            return u / self.scale[1]
        return np.where(x < self._x[0], 0.0, u) / self.scale[1]  # past the dock's end of the grid: 0, as the tracker's

    def reset(self, obs) -> np.ndarray:
        """A new batch at normalised observations ``obs`` (n, 2): the input on the prior (the nominal plant)."""
        self.fit.reset(np.asarray(obs, dtype=np.float64)[:, 1] * self.scale[1])
        return self._value(obs)

    def step(self, obs, pull) -> np.ndarray:
        """The input after a step that reached ``obs`` (n, 2) while the load cell read ``pull`` [N] (n,)."""
        self.fit.step(np.asarray(obs, dtype=np.float64)[:, 1] * self.scale[1], pull)
        return self._value(obs)
