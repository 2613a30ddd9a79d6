"""Temporal smoothness of the deterministic command (``algo.smooth_temporal``): CAPS's temporal term
(Mysore et al. 2021, "Regularizing Action Policies for Smooth Control with Reinforcement Learning").

The actor's loss gains lambda_T E[|clip(mu(s_t)) - clip(mu(s_t+1))|] over the rollout's consecutive states
of one episode. clip(mu, -1, 1) is the deterministic policy, an affine map of the force command
(F = F_max (a + 1) / 2), so the term is the mean step of the command along the visited states [action
units]: the force's total variation per step, over F_max / 2. It acts on the policy's mean only: the
reward, the exploration noise and the critics are untouched. Where the command has no effect (the cable
has no braking authority at the dock, g(x) -> 0), the surrogate leaves the mean free to chatter; this term
is then all that shapes it, on the states training visits (on round 23's safe-docking rung it did not bring
the force within issue 19's target: conf/ladder_safe_round24.yaml, _round25.yaml).

With ``algo.smooth_temporal_power: 2`` the step is squared, E[(clip(mu(s_t)) - clip(mu(s_t+1)))^2]: the
action-rate penalty of legged-robot RL (e.g. legged_gym's ``action_rate``), here on the mean. On a monotone
ramp |step| sums to the drop however steep the ramp is, so the first power cannot prefer a gentler one; the
square can (n steps of d/n cost d^2/n), and leaves small steps nearly free (the gradient 2 lambda_T x step).
"""

from __future__ import annotations

import torch

__all__ = ["pairs", "temporal_loss"]


def pairs(obs: torch.Tensor, next_obs: torch.Tensor | None, terminated: torch.Tensor, truncated: torch.Tensor,
          valid: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """For each valid transition of a rollout (``valid``'s order): the state it reached and whether
    that state is the next one of the same episode (False where the episode ended at the step).
    ``obs``: (T + 1, B, d), ``next_obs``: (T, B, d) or None (fixed-length rollouts, where obs[t + 1]
    may start the next episode, carry it); the flags (T, B) bool."""
    T = terminated.shape[0]
    reached = obs[1:T + 1] if next_obs is None else next_obs
    return reached[valid], ~(terminated | truncated)[valid]


def temporal_loss(mu: torch.Tensor, mu_reached: torch.Tensor, same_episode: torch.Tensor, power: int = 1) -> torch.Tensor:
    """Mean |clip(mu(s)) - clip(mu(s'))|^power (summed over action dimensions) over the pairs of one
    episode; 0 when the minibatch holds none. ``mu``, ``mu_reached``: the actor's means at the states
    and at the states they reached (the PPO update computes both in one pass), differentiable;
    ``power``: 1 (CAPS) or 2 (the squared step)."""
    diff = mu.clamp(-1.0, 1.0) - mu_reached.clamp(-1.0, 1.0)
    step = (diff.abs() if power == 1 else diff.square()).sum(-1)
    w = same_episode.to(step.dtype)
    return (step * w).sum() / w.sum().clamp(min=1.0)
