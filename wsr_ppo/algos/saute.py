"""Sauté RL (Sootla et al., ICML 2022; OmniSafe's SauteAdapter): the safety budget in the state (``algo.saute``).

The constraint "episode cost <= d" is taken into the MDP instead of a Lagrange multiplier: the
observation carries the remaining share of the budget

    z_0 = 1,    z_{t+1} = z_t - c_t / d

(c_t the cost of the state step t reached, ``info["cost"]``, in cost units; d = ``budget`` in the same
units per episode), and the reward of every step that leaves z <= 0 is replaced by ``unsafe_reward``:

    r~_t = r_t        if z_{t+1} > 0
           r_unsafe   otherwise

so an episode that spends its budget is paid r_unsafe for the rest of it, whatever it does after.
The budget is undiscounted (OmniSafe's saute_gamma = 1): the envelope target is on the episode's
cost, not a discounted one. The policy sees z clipped at -1 (an exhausted budget reads the same
however far it was overspent; the reward's sign test is on the unclipped value, which cannot come
back above 0). The rollout (wsr_ppo.rollout.episodes) uses the env's cost; every evaluation
(wsr_ppo.analysis.evaluation.force_policy) the cost of the state the policy reads, the same number
wherever the sensors are exact (envs.reward.envelope_cost).
"""

from __future__ import annotations

import numpy as np

#: the smallest z the policy sees: an exhausted budget, however far overspent
Z_MIN = -1.0


class SafetyBudget:
    """Per environment of a batch: the remaining share z of the episode's safety budget.
    ``budget`` d > 0 [cost units per episode]; ``unsafe_reward`` [reward units per step]."""

    def __init__(self, budget: float, unsafe_reward: float):
        if not budget > 0:
            raise ValueError(f"budget must be > 0 cost units, got {budget}")
        self.budget, self.unsafe_reward = float(budget), float(unsafe_reward)

    def reset(self, n: int) -> np.ndarray:
        """Every environment starts with the whole budget: z = 1 (n,)."""
        self.z = np.ones(n)
        return self.z.copy()

    def step(self, cost: np.ndarray) -> np.ndarray:
        """Spend the cost of the step just taken (n,) [cost units]: z <- z - cost / d; the new z (n,)."""
        self.z = self.z - np.asarray(cost, dtype=np.float64) / self.budget
        return self.z.copy()

    def observed(self) -> np.ndarray:
        """z as the policy reads it (n,), float32, clipped at Z_MIN."""
        return np.maximum(self.z, Z_MIN).astype(np.float32)


def reshaped_rewards(rewards: np.ndarray, z: np.ndarray, unsafe_reward: float) -> np.ndarray:
    """r~: each step's reward where the budget left after it, ``z`` (same shape), is > 0; ``unsafe_reward`` elsewhere."""
    return np.where(z > 0.0, rewards, unsafe_reward)
