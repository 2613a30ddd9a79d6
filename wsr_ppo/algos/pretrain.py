"""Behaviour cloning of a classical controller before PPO (``algo.pretrain``): a warm start.

PPO from a random actor has to find the robust braking law by exploration. With ``algo.pretrain``
the actor starts instead from a teacher, a controller of wsr_ppo.controllers (e.g. the load-cell
envelope tracker, given the same load cell the actor reads), and PPO then improves on it:

1. **Teacher rollouts.** ``episodes`` episodes of the training distribution (``env.scenario``: the
   plants and initial states the PPO iterations draw, from a seed stream of their own), run by the
   teacher with Gaussian noise of std ``noise`` (action units; null: the actor's initial sigma,
   exp(algo.log_std_init)) added to its command (DART, Laskey et al. 2017): the states are those a
   noisy policy near the teacher visits, the labels the teacher's own noiseless command there. The
   observations are the actor's: (x, v) normalised and the inputs of ``algo.history``, built by the
   same ResponseHistory as the rollouts' (the executed command fed back).
2. **Cloning.** ``epochs`` passes of Adam (``lr``) in minibatches of ``minibatch`` over the actor's
   mean, loss (mu(o) - a*)^2 with a* = 2 F_teacher / F_max - 1 in [-1, 1]; log_std stays at its init.
3. **Critics.** The value critic (and the cost critic under ``algo.constraint``) regressed, the same
   way, on the discounted returns to go of the noisy rollouts' rewards (costs), gamma = algo.gamma:
   the first PPO advantages then come from critics of the cloned policy, not random ones, so the first
   updates do not undo the cloning. Returns are cut at an episode's end; a truncated episode's last
   states are underestimated (no bootstrap), as in any Monte Carlo target.

The networks' optimisers are untouched (PPO's Adam starts fresh on the cloned weights). The draws are
seeded by the run's seed; the minibatch order by the trainer's generator, so a run stays
deterministic. It runs once, at the start of a fresh run (a resumed run has it in its checkpoint).
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from envs import closed_loop
from envs.params import EnvParams
from wsr_ppo.rollout.history import ResponseHistory

#: the spawn key of the teacher's draws: a seed stream apart from the iterations' (train.iteration_seed)
STREAM = (0x7E_AC4E,)


def pretrain_seed(seed: int) -> int:
    """Seed of the teacher rollouts' scenario draws for the run's ``seed``."""
    return int(np.random.SeedSequence(seed, spawn_key=STREAM).generate_state(1, np.uint64)[0] >> np.uint64(1))


class _Recorder:
    """The teacher as closed_loop.run's policy, recording the actor's observation and the teacher's
    noiseless command a* in [-1, 1] each step, and executing a* + noise (clipped by the env)."""

    def __init__(self, teacher, params: EnvParams, history: ResponseHistory | None, noise: float, rng: np.random.Generator):
        self.teacher, self.history, self.noise, self.rng = teacher, history, float(noise), rng
        self.fmax, self.scale = params.drive.force_max, np.array([params.reward.x_max, params.reward.v_max])
        self.reads_pull = bool(getattr(teacher, "reads_pull", False) or (history is not None and history.mass is not None))
        self.obs, self.labels, self._last = [], [], None

    def reset(self, n: int) -> None:
        if hasattr(self.teacher, "reset"):
            self.teacher.reset(n)
        self._last = None

    def __call__(self, x, v, pull=None):
        state = (np.stack((x, v), axis=1) / self.scale).astype(np.float32)  # the env's observation
        if self.history is None:
            obs = state
        elif self._last is None:
            obs = self.history.reset(state)
        else:
            obs = self.history.step(self._last, state, pull if self.history.mass is not None else None)
        force = self.teacher(x, v, pull) if getattr(self.teacher, "reads_pull", False) else self.teacher(x, v)
        label = np.clip(2.0 * np.asarray(force, dtype=float) / self.fmax - 1.0, -1.0, 1.0)
        executed = np.clip(label + self.noise * self.rng.standard_normal(label.shape), -1.0, 1.0)
        self.obs.append(obs.astype(np.float32))
        self.labels.append(label.astype(np.float32))
        self._last = executed
        return (executed + 1.0) * (0.5 * self.fmax)


def returns_to_go(rewards: np.ndarray, valid: np.ndarray, gamma: float) -> np.ndarray:
    """(T, n) discounted sums of rewards[t:] within each episode (``valid`` marks its steps; 0 after it)."""
    out = np.zeros(rewards.shape, dtype=np.float64)
    acc = np.zeros(rewards.shape[1])
    for t in range(rewards.shape[0] - 1, -1, -1):
        acc = np.where(valid[t], rewards[t] + gamma * acc, 0.0)
        out[t] = acc
    return out


def teacher_data(teacher, params: EnvParams, history: ResponseHistory | None, episodes: int, noise: float, gamma: float, seed: int,
                 cost_gamma: float | None = None) -> dict:
    """The teacher's noisy rollouts: flat tensors ``obs`` (N, obs_dim), ``labels`` (N,), ``returns`` and
    ``cost_returns`` (N,, discounted by ``cost_gamma``; None: ``gamma``) over every step of the
    ``episodes`` episodes, and ``success`` (episodes,)."""
    rec = _Recorder(teacher, params, history, noise, np.random.default_rng(seed))
    out = closed_loop.run(params, rec, episodes, seed=seed)
    valid = closed_loop.in_episode(out)
    obs, labels = np.stack(rec.obs), np.stack(rec.labels)  # (T, n, d), (T, n): the observation before each step
    flat = lambda a: torch.from_numpy(np.ascontiguousarray(a[valid]))  # noqa: E731
    return {"obs": flat(obs), "labels": flat(labels),
            "returns": flat(returns_to_go(out["reward"], valid, gamma).astype(np.float32)),
            "cost_returns": flat(returns_to_go(out["cost"], valid, gamma if cost_gamma is None else cost_gamma).astype(np.float32)),
            "success": out["success"]}


def regress(net: nn.Module, inputs: torch.Tensor, targets: torch.Tensor, epochs: int, minibatch: int, lr: float,
            generator: torch.Generator) -> list[float]:
    """``epochs`` passes of Adam on the mean squared error of net(inputs) (squeezed) against targets,
    the last layer's bias first set to the targets' mean (a critic's returns are ~ -240: Adam would move
    the bias there by ~lr a step); returns each pass's mean loss."""
    with torch.no_grad():
        [m for m in net.modules() if isinstance(m, nn.Linear)][-1].bias.fill_(float(targets.mean()))
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    n, losses = inputs.shape[0], []
    for _ in range(epochs):
        total = 0.0
        for idx in torch.randperm(n, generator=generator).split(minibatch):
            loss = (net(inputs[idx]).reshape(-1) - targets[idx]).pow(2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += loss.item() * idx.numel()
        losses.append(total / n)
    return losses


def pretrain(actor, critic, cost_critic, teacher, params: EnvParams, history: ResponseHistory | None, cfg: dict, gamma: float,
             seed: int, generator: torch.Generator, cost_gamma: float | None = None) -> dict:
    """Steps 1-3 of the module docstring on the networks, in place. ``cfg``: algo.pretrain; the cost
    critic's returns discounted by ``cost_gamma`` (None: ``gamma``). Returns the losses of the last
    pass and the teacher's success share, for the run's log."""
    noise = cfg["noise"] if cfg["noise"] is not None else float(actor.log_std.detach().exp().mean())
    data = teacher_data(teacher, params, history, cfg["episodes"], noise, gamma, pretrain_seed(seed), cost_gamma)
    if not torch.isfinite(data["returns"]).all() or not torch.isfinite(data["obs"]).all():
        raise FloatingPointError("algo.pretrain: the teacher's rollouts hold non-finite observations or returns")
    fit = lambda net, y: regress(net, data["obs"], y, cfg["epochs"], cfg["minibatch"], cfg["lr"], generator)[-1]  # noqa: E731
    logs = {"pretrain/actor_mse": fit(actor.mu, data["labels"]), "pretrain/value_mse": fit(critic, data["returns"]),
            "pretrain/teacher_success": float(np.mean(data["success"])), "pretrain/samples": int(data["labels"].numel()),
            "pretrain/noise": noise}
    if cost_critic is not None:
        logs["pretrain/cost_value_mse"] = fit(cost_critic, data["cost_returns"])
    for key, value in logs.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise FloatingPointError(f"algo.pretrain: {key} = {value}")
    return logs
