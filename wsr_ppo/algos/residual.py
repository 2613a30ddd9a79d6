"""A residual policy (``algo.residual``): the actor corrects a classical controller, within a bound.

The command, in the environment's normalised action (force F = (a + 1) F_max / 2 [N]):

    a = clip(a_base + b(x) * clip(u, -1, 1), -1, 1),    a_base = 2 F_base(x, v, pull) / F_max - 1
    b(x) = scale * min(1, |x| / fade)   (b = scale with fade = 0, the default)

F_base [N] the command of a controller of wsr_ppo.controllers (``base``, a config mapping as in
conf/compare.yaml: e.g. the robust load-cell envelope tracker), u the actor's output (its Gaussian
sample in training, its mean in evaluation), ``scale`` the bound of the correction in action units
(0.25: at most +-0.125 F_max = +-225 N on the 1800 N drive), ``fade`` [m] the distance from the dock
over which that bound falls linearly to 0, so the base alone flies the last of the approach. Residual policy learning (Silver et al.
2018; Johannink et al. 2019): the untrained actor (mu ~ 0) is the base controller, and PPO learns
only where to leave it, by at most the bound.

From the policy's side the base and the bound are part of the environment: the actor's u is what is
stored and what the log-probabilities refer to, as the env's clip is (wsr_ppo.algos.networks). The
same composition runs in the rollouts (wsr_ppo.rollout.episodes.Collector) and in every evaluation
(wsr_ppo.analysis.evaluation.force_policy), on the measured state and the load cell's pull of the
step just taken (None on an episode's first step), as envs.closed_loop.run gives a controller.
"""

from __future__ import annotations

import numpy as np

from envs.params import EnvParams


class Residual:
    """The base controller of ``spec`` = algo.residual ({base: {kind: ..., <parameters>}, scale, fade})
    and the composition of the module docstring, batched over (n,) environments."""

    def __init__(self, spec: dict, params: EnvParams):
        from wsr_ppo.controllers import make  # here: wsr_ppo.controllers imports the rollout's history module

        self.base = make(dict(spec["base"]), params, "algo.residual.base")
        self.scale, self.fmax = float(spec["scale"]), float(params.drive.force_max)
        self.fade = float(spec["fade"])  # m (0: off)
        self.reads_pull = bool(getattr(self.base, "reads_pull", False))
        self.obs_scale = np.array([params.reward.x_max, params.reward.v_max])  # the env's observation scaling

    def reset(self, n: int) -> None:
        """Before a batch of n episodes (a stateful base controller clears)."""
        self.base.reset(n)

    def command(self, x, v, pull, u) -> np.ndarray:
        """a in [-1, 1] (n,) at the measured (x [m], v [m/s]), ``pull`` the arresting force [N] of the
        step just taken (None on the first step), for the actor's outputs u (n,)."""
        force = self.base(x, v, pull) if self.reads_pull else self.base(x, v)
        a_base = 2.0 * np.asarray(force, dtype=np.float64) / self.fmax - 1.0
        return np.clip(a_base + self.bound(x) * np.clip(np.asarray(u, dtype=np.float64), -1.0, 1.0), -1.0, 1.0)

    def bound(self, x):
        """b(x) [action units]: the correction's bound at the measured x [m] (``scale`` without a fade)."""
        if self.fade == 0.0:
            return self.scale
        return self.scale * np.minimum(1.0, np.abs(np.asarray(x, dtype=np.float64)) / self.fade)
