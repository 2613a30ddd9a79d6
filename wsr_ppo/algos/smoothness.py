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

With ``algo.smooth_temporal_neighbours: frozen`` each state's mean is held against its two neighbours' means in
the episode, frozen at the update's start (the rollout policy's, one pass without gradient over the batch):
lambda_T [sum_t d(mu(s_t), m_t+1) + d(mu(s_t), m_t-1)] / (pairs), d the step (power 1 or 2). The term is
symmetric in its two states, so at the update's start the gradient an epoch sums is the live form's (each
pair's two sides reach the network in the minibatches of its two states), and the mean network runs over the
minibatch's rows alone instead of twice as many (the live form's pass over the states and the states they
reached). Within the update the neighbours stay where the rollout policy put them, and that is its flaw: the
live term is blind to a shift of the mean shared by a pair's two states, the frozen one charges it (2 lambda_T
x 2 c per state for a shift c), so it anchors the mean to the rollout policy's. On experiment=safe_docking_curve
(round 28, conf/ladder_safe_round28.yaml) the policy barely moved (approx_kl ~10x below the live form's) and
docked at 1.64-1.67 x the bound, above the envelope: kept as the measured negative, not used.
"""

from __future__ import annotations

import torch

__all__ = ["frozen_neighbours", "neighbour_loss", "pairs", "temporal_loss"]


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
    step = _step(mu, mu_reached, power)
    w = same_episode.to(step.dtype)
    return (step * w).sum() / w.sum().clamp(min=1.0)


def _step(mu: torch.Tensor, other: torch.Tensor, power: int) -> torch.Tensor:
    diff = mu.clamp(-1.0, 1.0) - other.clamp(-1.0, 1.0)
    return (diff.abs() if power == 1 else diff.square()).sum(-1)


def frozen_neighbours(mu_obs: torch.Tensor, mu_next: torch.Tensor, terminated: torch.Tensor, truncated: torch.Tensor,
                      valid: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """For each valid transition (``valid``'s order), its two neighbours' means, without gradient: at the
    state it reached and at the state before it, each with whether that neighbour is of the same episode.
    ``mu_obs``: (T + 1, B, k) the means at the rollout's states; ``mu_next``: (T, B, k) at the states each
    step reached (``mu_obs[1:]``, or at ``next_obs`` for fixed-length rollouts); the flags (T, B) bool.
    Returns (mean next, same episode, mean before, same episode)."""
    done = terminated | truncated
    prev = torch.zeros_like(mu_next)
    prev[1:] = mu_obs[:-2]
    prev_same = torch.zeros_like(done)
    prev_same[1:] = ~done[:-1] & valid[:-1]  # step t - 1 of the same episode: it did not end there
    return mu_next[valid].detach(), ~done[valid], prev[valid].detach(), prev_same[valid]


def neighbour_loss(mu: torch.Tensor, mu_next: torch.Tensor, next_same: torch.Tensor, mu_prev: torch.Tensor,
                   prev_same: torch.Tensor, power: int = 1) -> tuple[torch.Tensor, torch.Tensor]:
    """The frozen-neighbour form of ``temporal_loss`` on a minibatch: (the term, differentiable through
    ``mu`` alone, and the mean step to the next state, what ``temporal_loss`` reports). The steps to both
    neighbours, divided by the number of pairs to the next state, so that an epoch's gradient at the frozen
    means is the live form's; 0 when the minibatch holds no pair."""
    w_next, w_prev = next_same.to(mu.dtype), prev_same.to(mu.dtype)
    n = w_next.sum().clamp(min=1.0)
    to_next = (_step(mu, mu_next, power) * w_next).sum()
    return (to_next + (_step(mu, mu_prev, power) * w_prev).sum()) / n, to_next.detach() / n
