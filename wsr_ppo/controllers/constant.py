"""Constant tension: the passive winch of paper 5.5, a fixed command force."""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams


class ConstantTension:
    """Command ``force`` [N] at every step, whatever the state."""

    PARAMS = {"force": (lambda f: f >= 0, ">= 0 [N]")}

    def __init__(self, params: EnvParams, force: float = 800.0):
        self.force = np.asarray(force, dtype=float)
        self.force_max = params.drive.force_max

    def reset(self, n: int) -> None:
        pass

    def __call__(self, x, v):
        return np.clip(np.broadcast_to(self.force, np.shape(x)), 0.0, self.force_max)
