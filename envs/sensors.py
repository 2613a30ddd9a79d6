"""What a real arresting gear measures and how late its valve acts: the sensor and actuator
switches of ``env.scenario`` (all off by default; conf/scenario/sensor_*.yaml).

The plant always evolves with the true state and the reward, the cost and every metric read the
true state. Only what the controller sees (the observation, and the (x, v) that
``envs.closed_loop.run`` hands a policy) and when its command acts change:

- ``x_noise`` [m], ``v_noise`` [m/s]: standard deviations of white Gaussian errors on the x and v
  readings, one independent N(0, 1) pair per reading;
- ``x_drift`` [m/s]: a slow bias of the x reading, b(t) = r t with the rate r drawn per episode
  uniformly in [-x_drift, x_drift];
- ``sensor_latency`` [steps]: the controller sees the reading of L steps ago (before the start:
  the reading at the start);
- ``command_delay`` [steps]: the force command reaches the valve D steps after it is issued
  (before the start: no command, 0 N).

The reading taken after step k (k = 0 at reset) is x_k + r k dt + x_noise n_k, v_k + v_noise m_k.
The noise stream and the drift rate are drawn at each episode's reset from the environment's own
generator (after the scenario's draws), so they are reproducible per global environment index
and independent of the number of environments or workers.
"""

from __future__ import annotations

import numpy as np

from envs.params import ScenarioParams


def active(s: ScenarioParams) -> bool:
    """True when any sensor or actuator switch is on."""
    return bool(s.x_noise or s.v_noise or s.x_drift or s.sensor_latency or s.command_delay)


class Sensors:
    """The readings and the delayed commands of n environments (episodes of at most ``max_steps``)."""

    def __init__(self, s: ScenarioParams, n: int, max_steps: int, dt: float):
        self.x_noise, self.v_noise, self.x_drift = s.x_noise, s.v_noise, s.x_drift
        self.latency, self.delay, self.dt = s.sensor_latency, s.command_delay, dt
        self.hist_x = np.zeros((n, self.latency + 1))  # true x of steps k - L .. k [m]
        self.hist_v = np.zeros((n, self.latency + 1))  # true v [m/s]
        self.rate = np.zeros(n)  # drift rate of the x reading [m/s]
        self.noise = np.zeros((n, max_steps + 1, 2)) if (self.x_noise or self.v_noise) else None
        self.cmd = np.zeros((n, self.delay))  # commands issued, not yet at the valve [N], oldest first
        self._rows = np.arange(n)

    def reset(self, idx: np.ndarray, rngs, x: np.ndarray, v: np.ndarray) -> None:
        """Start the episodes of environments ``idx`` at the true state (x, v): draw their drift
        rates and noise streams from their generators ``rngs[i]``, fill the latency buffer with
        the starting state, empty the command buffer."""
        for i in idx:  # only at resets, never in the step
            if self.x_drift:
                self.rate[i] = self.x_drift * (2.0 * rngs[i].random() - 1.0)
            if self.noise is not None:
                self.noise[i] = rngs[i].standard_normal(self.noise.shape[1:])
        self.hist_x[idx] = x[idx, None]
        self.hist_v[idx] = v[idx, None]
        self.cmd[idx] = 0.0

    def command(self, force: np.ndarray) -> np.ndarray:
        """The force [N] that reaches the valve in this step when ``force`` is issued now."""
        if not self.delay:
            return force
        out = self.cmd[:, 0].copy()
        self.cmd[:, :-1] = self.cmd[:, 1:]
        self.cmd[:, -1] = force
        return out

    def push(self, x: np.ndarray, v: np.ndarray) -> None:
        """Record the true state after a step."""
        if self.latency:
            self.hist_x[:, :-1] = self.hist_x[:, 1:]
            self.hist_v[:, :-1] = self.hist_v[:, 1:]
        self.hist_x[:, -1] = x
        self.hist_v[:, -1] = v

    def read(self, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x [m], v [m/s]) the controller sees after ``steps`` steps of each episode: the
        reading taken L steps ago (at the start, before that)."""
        k = np.maximum(steps - self.latency, 0)
        x, v = self.hist_x[:, 0] + self.rate * (k * self.dt), self.hist_v[:, 0].copy()
        if self.noise is not None:
            k = np.minimum(k, self.noise.shape[1] - 1)  # past max_steps the last sample is held
            x += self.x_noise * self.noise[self._rows, k, 0]
            v += self.v_noise * self.noise[self._rows, k, 1]
        return x, v
