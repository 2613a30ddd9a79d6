"""The plant's recent response as two more policy inputs (``algo.history``), torch-free.

A policy of the state (x, v) alone drives every plant through the same states. On the compound
+-10% draws the thrust-drag balance of the towing model differs by up to +-290 N (+-0.64 mm/s^2
on the 450 t UUV): that decides how fast the UUV drifts into the dock once the cable is slack,
and so how early the braking must end (docs/results/safe_docking/round4). The response shows it:
with ``window`` W steps of dt [s], the inputs appended to the normalised observation are

    (v_t - v_{t-W}) / (W dt) / ACCEL_SCALE    the mean acceleration over the last W steps
    mean(a_{t-W}, ..., a_{t-1})               the mean command over them, a in [-1, 1] (clipped)

With a load cell on the cable (``algo.history_pull``, ``mass`` given) a third input is appended:

    (v_t - v_{t-W}) / (W dt) + mean(F_arrest) / m_nominal, over the same window, / pull_scale

the drift H/m the UUV would have without the cable (a disturbance observer: dv/dt = (H - F_arrest) / m,
F_arrest = 2 g(x) T the cable's measured pull toward the dock [N], envs.geometry), in units of
``pull_scale`` [m/s^2] (``algo.history_pull_scale``; ACCEL_SCALE by default). The command alone
cannot give it while the cable pulls: the drive's and the mass's +-10% are mixed in. Without the
response inputs (``algo.history_response: false``) the drift estimate is the only one: unlike the mean
command, it does not feed the policy's own (exploring) actions back to it.

Before W steps have passed the window holds the first velocity, a = -1 (no force: the drive
starts unpressurised) and a pull of 0. ``ResponseHistory`` builds the inputs in the rollout
(wsr_ppo.rollout.episodes) and in every evaluation (wsr_ppo.analysis.evaluation.force_policy),
so training and evaluation read the same numbers.
"""

from __future__ import annotations

import numpy as np

#: scale of the acceleration input [m/s^2]: the full force (1800 N) accelerates the nominal UUV by
#: 4 mm/s^2, a +-10% thrust-drag mismatch by up to +-0.64 mm/s^2
ACCEL_SCALE = 1.0e-3
#: the number of inputs ``ResponseHistory`` appends (one more reading the cable: ``ResponseHistory.inputs``)
INPUTS = 2


class ResponseHistory:
    """Per environment of a batch: the last W + 1 velocities and W commands (and pulls), and the
    inputs they give. ``window`` W [steps] >= 1, ``dt`` [s], ``v_max`` [m/s] (the observation's
    scale); ``mass`` [kg] (the nominal UUV's): read the cable's pull too, a third input, the drift
    estimate in units of ``pull_scale`` [m/s^2]. ``response`` False: without the first two (the drift
    estimate alone; needs ``mass``)."""

    def __init__(self, window: int, dt: float, v_max: float, mass: float | None = None, response: bool = True,
                 pull_scale: float = ACCEL_SCALE):
        if int(window) < 1:
            raise ValueError(f"window must be >= 1 step, got {window}")
        if mass is not None and not mass > 0:
            raise ValueError(f"mass must be > 0 kg, got {mass}")
        if not response and mass is None:
            raise ValueError("response: without the response inputs the history needs the pull (mass) or it has no input")
        if not pull_scale > 0:
            raise ValueError(f"pull_scale must be > 0 m/s^2, got {pull_scale}")
        self.window, self.dt, self.v_max = int(window), float(dt), float(v_max)
        self.mass, self.response = None if mass is None else float(mass), bool(response)
        self.inputs = INPUTS * self.response + (self.mass is not None)
        self._pull_gain = ACCEL_SCALE / float(pull_scale)  # 1.0 (bitwise the unscaled input) by default

    def reset(self, obs: np.ndarray) -> np.ndarray:
        """Start every environment from its first normalised observation (n, 2) -> (n, 2 + inputs)."""
        n, W = obs.shape[0], self.window
        # rings, each uniform at the start (so where they start does not matter): W + 1 velocities,
        # the newest at _k; W commands and pulls, the next one goes to _j
        self._v = np.repeat(obs[:, 1, None].astype(np.float64), W + 1, axis=1)
        self._a = np.full((n, W), -1.0)
        self._f = np.zeros((n, W))
        self._k = self._j = 0
        return self._inputs(obs)

    def step(self, action: np.ndarray, obs: np.ndarray, pull: np.ndarray | None = None) -> np.ndarray:
        """Record the command of the step just taken (n,) (clipped to [-1, 1] here), the normalised
        observation it led to (n, 2) and, reading the cable, its pull F_arrest [N] (n,) -> (n, 2 + inputs)."""
        if (pull is None) != (self.mass is None):
            raise ValueError("pull: given exactly when the history reads the cable (mass set)")
        self._a[:, self._j] = np.clip(action, -1.0, 1.0)
        if pull is not None:
            self._f[:, self._j] = pull
        self._j = (self._j + 1) % self._a.shape[1]
        self._k = (self._k + 1) % self._v.shape[1]
        self._v[:, self._k] = obs[:, 1]
        return self._inputs(obs)

    def mean_velocity(self) -> np.ndarray:
        """(n,) the mean of the window's W + 1 velocities [m/s]: where its mean acceleration and pull were read."""
        return self._v.mean(1) * self.v_max

    def _inputs(self, obs: np.ndarray) -> np.ndarray:
        oldest = self._v[:, (self._k + 1) % self._v.shape[1]]
        accel = (self._v[:, self._k] - oldest) * (self.v_max / (self.window * self.dt * ACCEL_SCALE))
        cols = (obs, accel, self._a.mean(1)) if self.response else (obs,)
        if self.mass is not None:
            cols += ((accel + self._f.mean(1) / (self.mass * ACCEL_SCALE)) * self._pull_gain,)
        return np.column_stack(cols).astype(np.float32)
