"""Trajectory collection of complete episodes (Algorithm 1, phase 1): B episodes per iteration.

``Collector`` runs the policy batched in the trainer on a backend (wsr_ppo/rollout/backends.py)
until every environment's episode has ended; ``Rollout`` is the time-major batch that the GAE
and the PPO update read (also filled by the fixed-length collector, wsr_ppo/rollout/fixed_steps.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from wsr_ppo.algos.saute import reshaped_rewards
from wsr_ppo.rollout.braking_curve import BrakingCurveInput
from wsr_ppo.rollout.history import ResponseHistory
from wsr_ppo.rollout.worker import ROW, ROWS


@dataclass
class Rollout:
    """B complete episodes, time-major (T = longest episode). Entries past an environment's
    episode end are invalid (``valid`` False) and must not be used."""

    obs: torch.Tensor  # (T + 1, B, obs_dim) float32; obs[t + 1] is what step t reached
    actions: torch.Tensor  # (T, B, act_dim) the unclipped Gaussian samples
    rewards: torch.Tensor  # (T, B) float32
    terminated: torch.Tensor  # (T, B) bool
    truncated: torch.Tensor  # (T, B) bool
    valid: torch.Tensor  # (T, B) bool
    # complete-episode rollouts (the arresting gear): the batch's episode statistics
    lengths: np.ndarray | None = None  # (B,) steps
    returns: np.ndarray | None = None  # (B,) undiscounted episode return
    success: np.ndarray | None = None  # (B,) bool: entered the success box
    parts: dict[str, np.ndarray] | None = None  # (B,) undiscounted sums of r_base, r_pbrs, r_final
    first_success: np.ndarray | None = None  # (B,) steps to the first entry into the box (0: never; = length when success ends episodes)
    costs: torch.Tensor | None = None  # (T, B) float32: the env's per-step cost, info["cost"] (0 past an episode's end)
    cost_returns: np.ndarray | None = None  # (B,) undiscounted episode cost J_c
    budget_left: np.ndarray | None = None  # (B,) algo.saute: the share z of the safety budget left at the episode's end
    # fixed-length rollouts (wsr_ppo.rollout.fixed_steps): (T, B, obs_dim) the state each step reached,
    # the final observation where an episode ended (obs[t + 1] is then the next episode's first)
    next_obs: torch.Tensor | None = None


class Collector:
    """Runs the actor on a backend for one batch of complete episodes (one per environment)."""

    def __init__(self, backend, max_steps: int, history: ResponseHistory | None = None, residual=None, saute=None, told_push: float | None = None,
                 braking_curve: BrakingCurveInput | None = None):
        """``history``: the plant-response inputs appended to each observation (``algo.history``);
        ``residual``: the base controller the actor corrects (``algo.residual``, wsr_ppo.algos.residual);
        ``saute``: the safety budget appended to each observation, its reward replaced where the budget
        is spent (``algo.saute``, wsr_ppo.algos.saute.SafetyBudget; the episode statistics keep the env's);
        ``told_push``: the unit [N] of a third input, each plant's true water force at the dock speed
        (``algo.told_push``, privileged: the worker's ``push`` row, envs.scenarios.dock_push); with ``saute``
        the budget's share follows it: [x, v, push, z]; ``braking_curve``: a third input, the speed the measured
        plant's braking curve allows at x, from the load cell's fitted push (``algo.braking_curve``,
        wsr_ppo.rollout.braking_curve; deployable), [x, v, curve, z] with ``saute``."""
        if saute is not None and history is not None:
            raise ValueError("saute: the safety budget does not combine with the plant-response inputs (algo.history)")
        if told_push is not None and (history is not None or residual is not None):
            raise ValueError("told_push: the told push is implemented without algo.history and algo.residual")
        if braking_curve is not None and (history is not None or residual is not None or told_push is not None):
            raise ValueError("braking_curve: the braking curve's input is implemented without algo.history, algo.residual and algo.told_push")
        self.backend, self.T, self.history, self.residual, self.saute = backend, int(max_steps), history, residual, saute
        self.told_push = None if told_push is None else float(told_push)
        self.braking_curve = braking_curve
        B = backend.block.shape[1]
        third = (told_push is not None) + (braking_curve is not None)
        self._obs = np.zeros((self.T + 1, B, 2 + (history.inputs if history else 0) + (saute is not None) + third), dtype=np.float32)
        self._z = np.zeros((self.T, B)) if saute is not None else None  # saute: the budget left after each step
        self._act = np.zeros((self.T, B), dtype=np.float32)
        self._out = np.zeros((self.T, len(ROWS) - ROW["reward"], B))

    def collect(self, actor, seed: int | None, generator: torch.Generator) -> Rollout:
        with torch.no_grad():
            blk, obs, act, out = self.backend.block, self._obs, self._act, self._out
            self.backend.reset(seed)
            h, res, xv = self.history, self.residual, lambda: blk[ROW["obs_x"] : ROW["obs_v"] + 1].T  # noqa: E731
            state = xv
            B = blk.shape[1]
            if self.told_push is not None:  # the plant's push at the dock speed, set by the reset (privileged)
                scale = self.told_push
                state = lambda: np.concatenate((xv(), blk[ROW["push"], :, None] / scale), axis=1)  # noqa: E731
            bc, curve = self.braking_curve, None
            if bc is not None:  # the measured plant's braking curve at x: its value for the state the last step reached
                curve = [bc.reset(xv())]
                state = lambda: np.concatenate((xv(), curve[0][:, None]), axis=1)  # noqa: E731
            sb, inner = self.saute, state
            if sb is not None:  # the observation carries the budget's share left, z (wsr_ppo.algos.saute), last
                state = lambda: np.concatenate((inner(), sb.observed()[:, None]), axis=1)  # noqa: E731
                sb.reset(B)
            obs[0] = state() if h is None else h.reset(state())
            if res is not None:
                res.reset(B)
            alive = np.ones(B, dtype=bool)
            valid = np.zeros((self.T, B), dtype=bool)
            for t in range(self.T):
                act[t] = actor.sample(torch.from_numpy(obs[t]), generator)[:, 0].numpy()
                if res is None:
                    blk[ROW["action"]] = act[t]
                else:  # the base controller's command on the measured state, corrected by the actor within its bound
                    x, v = (state() * res.obs_scale).T
                    blk[ROW["action"]] = res.command(x, v, blk[ROW["arresting_force"]].copy() if t else None, act[t])
                self.backend.step()
                if bc is not None:  # the load cell's pull of the step, and the state it reached
                    curve[0] = bc.step(xv(), blk[ROW["arresting_force"]])
                if sb is not None:  # the cost of the state the step reached, spent before that state is observed
                    self._z[t] = sb.step(blk[ROW["cost"]])
                if h is not None:  # the cable's pull of the step (a load cell) where the history reads it
                    obs[t + 1] = h.step(act[t], state(), blk[ROW["arresting_force"]] if h.mass else None)
                else:
                    obs[t + 1] = state()
                out[t] = blk[ROW["reward"] :]
                valid[t] = alive
                alive &= (out[t, ROW["terminated"] - ROW["reward"]] == 0) & (out[t, ROW["truncated"] - ROW["reward"]] == 0)
                if not alive.any():
                    T = t + 1
                    break
            if alive.any():  # else T is the step count of the longest episode
                raise RuntimeError(f"environments {np.flatnonzero(alive).tolist()} did not end within {self.T} steps (env.episode.max_steps)")
            o = out[:T] * valid[:T, None, :]
            col = lambda name: o[:, ROW[name] - ROW["reward"]]  # noqa: E731
            rewards = col("reward") if sb is None else reshaped_rewards(col("reward"), self._z[:T], sb.unsafe_reward) * valid[:T]
            lengths = valid[:T].sum(0)
            return Rollout(
                obs=torch.from_numpy(obs[: T + 1].copy()),
                actions=torch.from_numpy(act[:T, :, None].copy()),
                rewards=torch.from_numpy(rewards.astype(np.float32)),
                terminated=torch.from_numpy(col("terminated") > 0),
                truncated=torch.from_numpy(col("truncated") > 0),
                valid=torch.from_numpy(valid[:T].copy()),
                lengths=lengths,
                returns=col("reward").sum(0),
                success=col("success").sum(0) > 0,
                first_success=np.where(col("success").any(0), np.argmax(col("success") > 0, axis=0) + 1, 0),
                parts={k: col(k).sum(0) for k in ("r_base", "r_pbrs", "r_final")},
                costs=torch.from_numpy(col("cost").astype(np.float32)),
                cost_returns=col("cost").sum(0),
                budget_left=None if sb is None else self._z[lengths - 1, np.arange(B)].copy(),
            )
