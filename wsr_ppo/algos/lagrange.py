"""Lagrange multipliers for a cost constraint E[J_c] <= d (constrained RL, PPO-Lagrangian).

The constrained problem  max_pi J_r(pi)  s.t.  J_c(pi) <= d  (J_c: the expected episode cost, the
sum of the env's per-step ``info["cost"]``; d: ``cost_limit``) becomes the saddle point of
L(pi, lambda) = J_r - lambda (J_c - d), lambda >= 0. The policy step maximises L for the current
lambda (wsr_ppo.algos.ppo: the advantage (A_r - lambda A_c) / (1 + lambda)); the multiplier is
moved once per iteration from the batch's mean episode cost, by one of:

``Lagrange``       gradient ascent on lambda with Adam, then clamped to [0, lambda_max]
                   (OmniSafe's common/lagrange.py: loss = -lambda (J_c - d)).
``PIDLagrange``    lambda from a PID controller on the cost error (Stooke, Achiam and Abbeel 2020,
                   "Responsive safety in RL by PID Lagrangian methods"; OmniSafe's
                   common/pid_lagrange.py): the integral term alone is the plain Lagrangian; the
                   proportional and derivative terms damp its oscillation.

``Lagrange`` uses torch only for Adam (a one-parameter optimiser); ``PIDLagrange`` is plain
Python. Both keep all their state in ``state_dict``, so a resumed run continues exactly.
"""

from __future__ import annotations

from collections import deque

import torch



class Lagrange:
    """lambda <- clamp(lambda + Adam step on -lambda (J_c - d), 0, lambda_max)."""

    def __init__(self, cost_limit: float, lambda_init: float = 0.0, lambda_lr: float = 0.035, lambda_max: float | None = None):
        self.cost_limit, self.lambda_max = float(cost_limit), lambda_max
        self._lam = torch.nn.Parameter(torch.tensor(float(lambda_init), dtype=torch.float64))
        self._opt = torch.optim.Adam([self._lam], lr=lambda_lr)

    @property
    def value(self) -> float:
        return float(self._lam.detach())

    def update(self, mean_episode_cost: float) -> float:
        """One ascent step from the batch's mean episode cost J_c; returns the new lambda."""
        self._opt.zero_grad()
        loss = -self._lam * (float(mean_episode_cost) - self.cost_limit)
        loss.backward()
        self._opt.step()
        with torch.no_grad():
            self._lam.clamp_(0.0, self.lambda_max if self.lambda_max is not None else float("inf"))
        return self.value

    def state_dict(self) -> dict:
        return {"lambda": self.value, "opt": self._opt.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        with torch.no_grad():
            self._lam.fill_(state["lambda"])
        self._opt.load_state_dict(state["opt"])


class PIDLagrange:
    """lambda = clamp(kp EMA(delta) + I + kd (EMA(J_c) - EMA(J_c) d_delay iterations ago)^+, 0, lambda_max),
    I <- clamp(I + ki delta, 0, lambda_max), delta = J_c - d (Stooke et al. 2020, Algorithm 2).

    The clamp of I at lambda_max is anti-windup (not in OmniSafe, which clamps only the output):
    an untrained policy's cost may exceed the limit by 100x, and an integral wound up that far
    would take 100x as many compliant iterations to unwind."""

    def __init__(self, cost_limit: float, lambda_init: float = 0.0, kp: float = 0.1, ki: float = 0.01, kd: float = 0.01,
                 d_delay: int = 10, delta_p_ema_alpha: float = 0.95, delta_d_ema_alpha: float = 0.95, lambda_max: float | None = None):
        self.cost_limit, self.lambda_max = float(cost_limit), lambda_max
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.alpha_p, self.alpha_d = float(delta_p_ema_alpha), float(delta_d_ema_alpha)
        self.d_delay = int(d_delay)
        self.integral = float(lambda_init)
        self.delta_p = 0.0  # EMA of the cost error
        self.cost_d = 0.0  # EMA of the episode cost
        self.cost_ds = deque([0.0], maxlen=self.d_delay)  # its last d_delay values
        self.lam = float(lambda_init)

    @property
    def value(self) -> float:
        return self.lam

    def update(self, mean_episode_cost: float) -> float:
        """One PID step from the batch's mean episode cost J_c; returns the new lambda."""
        jc = float(mean_episode_cost)
        delta = jc - self.cost_limit
        self.integral = max(0.0, self.integral + self.ki * delta)
        if self.lambda_max is not None:
            self.integral = min(self.integral, self.lambda_max)
        self.delta_p = self.alpha_p * self.delta_p + (1.0 - self.alpha_p) * delta
        self.cost_d = self.alpha_d * self.cost_d + (1.0 - self.alpha_d) * jc
        derivative = max(0.0, self.cost_d - self.cost_ds[0])
        lam = max(0.0, self.kp * self.delta_p + self.integral + self.kd * derivative)
        self.lam = min(lam, self.lambda_max) if self.lambda_max is not None else lam
        self.cost_ds.append(self.cost_d)
        return self.lam

    def state_dict(self) -> dict:
        return {"integral": self.integral, "delta_p": self.delta_p, "cost_d": self.cost_d, "cost_ds": list(self.cost_ds), "lambda": self.lam}

    def load_state_dict(self, state: dict) -> None:
        self.integral, self.delta_p, self.cost_d, self.lam = state["integral"], state["delta_p"], state["cost_d"], state["lambda"]
        self.cost_ds = deque(state["cost_ds"], maxlen=self.d_delay)


def make_multiplier(c: dict):
    """The multiplier of an ``algo.constraint`` mapping (validated by wsr_ppo.run.config)."""
    if c["method"] == "lagrangian":
        return Lagrange(c["cost_limit"], c["lambda_init"], c["lambda_lr"], c["lambda_max"])
    return PIDLagrange(c["cost_limit"], c["lambda_init"], c["pid_kp"], c["pid_ki"], c["pid_kd"], c["pid_d_delay"],
                       c["pid_delta_p_ema_alpha"], c["pid_delta_d_ema_alpha"], c["lambda_max"])
