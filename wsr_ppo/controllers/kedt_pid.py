"""KEDT+PID (paper 5.5, its ref. [19]): a kinetic-energy-decay velocity reference tracked by a PID.

The reference (ref. [19] is not given; this is the standard construction): cruise toward the dock
at v_c, and within the braking distance x_b let the kinetic energy decay linearly with the
remaining distance, (1/2) m u_ref^2 = (1/2) m v_c^2 |x| / x_b, i.e.

    u_ref(x) = v_c sqrt(min(1, max(x, 0) / x_b))     (approach speed u = -v, constant deceleration
                                                      v_c^2 / (2 x_b) in the braking zone)

The PID acts on the speed error e = u_ref - u with output limits [0, F_max] (a cable cannot push):
    F = Kp e + I + D,   I += Ki e dt only while that does not drive a saturated output further
    into saturation (conditional-integration anti-windup), D = -Kd du/dt on the measurement
    (no derivative kick) through a first-order filter of time constant tf.
Units: v_c [m/s], x_b [m], Kp [N s/m], Ki [N/m], Kd [N s^2/m], tf [s].
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams


def kedt_reference(x, v_c, x_b):
    """Approach-speed reference u_ref [m/s] at position x [m]."""
    return v_c * np.sqrt(np.clip(x / x_b, 0.0, 1.0))


class PID:
    """Discrete PID with output limits, conditional-integration anti-windup and a filtered
    derivative on the measurement. Gains and limits may be arrays (one per environment)."""

    def __init__(self, kp, ki, kd, dt: float, u_min, u_max, tf: float = 0.5):
        self.kp, self.ki, self.kd = (np.asarray(g, dtype=float) for g in (kp, ki, kd))
        self.dt, self.u_min, self.u_max, self.tf = float(dt), u_min, u_max, np.asarray(tf, dtype=float)
        self.reset(1)

    def reset(self, n: int) -> None:
        self.integral = np.zeros(n)  # [N]
        self.d_filt = np.zeros(n)  # filtered d(measurement)/dt
        self.prev = None

    def __call__(self, error, measurement):
        """Output (clipped to the limits) for the error and the measured variable."""
        if self.prev is None:
            self.prev = np.array(measurement, dtype=float)
        raw = (measurement - self.prev) / self.dt
        self.prev = np.array(measurement, dtype=float)
        self.d_filt = self.d_filt + self.dt / (self.tf + self.dt) * (raw - self.d_filt)
        pd = self.kp * error - self.kd * self.d_filt
        trial = self.integral + self.ki * error * self.dt
        unsat = pd + trial
        # integrate unless the output is saturated and the error pushes it further out
        winding = ((unsat > self.u_max) & (error > 0)) | ((unsat < self.u_min) & (error < 0))
        self.integral = np.where(winding, self.integral, trial)
        return np.clip(pd + self.integral, self.u_min, self.u_max)


class KEDTPID:
    """KEDT reference + PID on the approach speed. See the module docstring."""

    PARAMS = {
        "v_c": (lambda x: x > 0, "> 0 [m/s]"), "x_b": (lambda x: x > 0, "> 0 [m]"),
        "kp": (lambda x: x >= 0, ">= 0 [N s/m]"), "ki": (lambda x: x >= 0, ">= 0 [N/m]"),
        "kd": (lambda x: x >= 0, ">= 0 [N s^2/m]"), "tf": (lambda x: x > 0, "> 0 [s]"),
    }

    def __init__(self, params: EnvParams, v_c=0.045, x_b=1.5, kp=3e4, ki=3e3, kd=0.0, tf=0.5):
        self.v_c, self.x_b = np.asarray(v_c, dtype=float), np.asarray(x_b, dtype=float)
        self.pid = PID(kp, ki, kd, params.episode.dt, 0.0, params.drive.force_max, tf)

    def reset(self, n: int) -> None:
        self.pid.reset(n)

    def __call__(self, x, v):
        u = -np.asarray(v, dtype=float)
        return self.pid(kedt_reference(x, self.v_c, self.x_b) - u, u)
