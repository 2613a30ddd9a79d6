"""Actor-critic networks of paper Table 2, orthogonally initialised.

Actor: 2 -> 128 -> 128 -> 1 (tanh), a diagonal Gaussian on the normalised action with a
state-independent log standard deviation. Critic: 2 -> 128 -> 64 -> 1 (tanh).

Action treatment: the policy samples u ~ N(mu, sigma) on the real line; u is what is stored and
what log-prob and entropy refer to. The environment clips u to [-1, 1] (its action space), so
the clipping is part of the environment's dynamics, and the stored log-probabilities stay exact
densities of the stored actions (no squashing Jacobian is needed because nothing is squashed).
The deterministic policy is clip(mu, -1, 1).
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.distributions import Normal


def _layer(n_in: int, n_out: int, gain: float, ortho: bool) -> nn.Linear:
    layer = nn.Linear(n_in, n_out)
    if ortho:
        nn.init.orthogonal_(layer.weight, gain)
        nn.init.zeros_(layer.bias)
    return layer


def mlp(sizes: list[int], out_gain: float, ortho: bool = True) -> nn.Sequential:
    """tanh MLP; hidden layers with gain sqrt(2), the output layer with out_gain (orthogonal
    weights, zero biases); ``ortho`` False keeps PyTorch's default init (SB3's ortho_init=False)."""
    layers: list[nn.Module] = []
    for a, b in zip(sizes[:-2], sizes[1:-1]):
        layers += [_layer(a, b, math.sqrt(2.0), ortho), nn.Tanh()]
    layers.append(_layer(sizes[-2], sizes[-1], out_gain, ortho))
    return nn.Sequential(*layers)


def _with_features(features: nn.Module | None, net: nn.Sequential) -> nn.Sequential:
    """``net`` behind a fixed feature layer (wsr_ppo.algos.features), or ``net`` itself."""
    return net if features is None else nn.Sequential(features, *net)


class Actor(nn.Module):
    """``features``: an optional fixed module in front of the MLP that adds ``extra`` inputs.
    ``history``: the window [steps] of the plant-response inputs the observation carries
    (wsr_ppo.rollout.history; 0: none), ``history_pull`` (whether they read the cable's pull) and
    ``history_response`` (whether they include the mean acceleration and command) and
    ``history_pull_scale`` (the drift estimate's unit [m/s^2]), kept so that an evaluation builds the
    same inputs; ``residual``: algo.residual (the base controller the actor's output corrects,
    wsr_ppo.algos.residual; None: the output is the command), kept so that an evaluation composes the same;
    ``saute``: algo.saute (the observation's last input is the safety budget left, wsr_ppo.algos.saute;
    None: off), kept so that an evaluation keeps the same budget; ``told_push``: algo.told_push (the
    observation's third input is the plant's true water force at the dock speed over the nominal plant's,
    envs.scenarios.dock_push: privileged; with ``saute`` the budget left follows it), kept so that an evaluation
    tells it the same; ``braking_curve``: algo.braking_curve (the observation's third input is the speed the
    measured plant's braking curve allows at x, from the load cell's fitted push, wsr_ppo.rollout.braking_curve)
    and ``braking_curve_box`` (its value inside the success box), kept so that an evaluation builds it the same."""

    def __init__(self, obs_dim: int = 2, act_dim: int = 1, hidden=(128, 128), log_std_init: float = 0.0, features: nn.Module | None = None, extra: int = 0,
                 ortho_init: bool = True, history: int = 0, history_pull: bool = False, history_response: bool = True,
                 history_pull_scale: float = 1.0e-3, residual: dict | None = None, saute: dict | None = None, told_push: bool = False,
                 braking_curve: bool = False, braking_curve_box: str = "zero"):
        super().__init__()
        self.told_push, self.braking_curve, self.braking_curve_box = bool(told_push), bool(braking_curve), str(braking_curve_box)
        self.residual = None if residual is None else dict(residual)
        self.saute = None if saute is None else dict(saute)
        self.history, self.history_pull, self.history_response = int(history), bool(history_pull), bool(history_response)
        self.history_pull_scale = float(history_pull_scale)
        self.mu = _with_features(features, mlp([obs_dim + extra, *hidden, act_dim], out_gain=0.01, ortho=ortho_init))
        self.log_std = nn.Parameter(torch.full((act_dim,), float(log_std_init)))

    def dist(self, obs: torch.Tensor) -> Normal:
        return self.dist_at(self.mu(obs))

    def dist_at(self, mu: torch.Tensor) -> Normal:
        """The policy's Gaussian around a mean ``mu`` = mu(obs) already computed."""
        return Normal(mu, self.log_std.exp().expand_as(mu))

    def log_prob(self, obs, act):
        """Sum over action dimensions of log N(act; mu(obs), sigma)."""
        return self.dist(obs).log_prob(act).sum(-1)

    def entropy(self, obs):
        return self.dist(obs).entropy().sum(-1)

    def sample(self, obs, generator: torch.Generator | None = None):
        """u = mu(obs) + sigma * N(0, 1), the noise drawn from ``generator`` (the trainer's
        seeded stream). The rollout hot path: no log-prob (computed batched afterwards)."""
        with torch.no_grad():
            mu = self.mu(obs)
            return mu + self.log_std.exp() * torch.randn(mu.shape, generator=generator)

    def act(self, obs, deterministic: bool = False, generator: torch.Generator | None = None):
        """(action, log-prob) for a batch of observations; deterministic: clip(mu, -1, 1)."""
        with torch.no_grad():
            a = self.mu(obs).clamp(-1.0, 1.0) if deterministic else self.sample(obs, generator)
            return a, self.log_prob(obs, a)


class Critic(nn.Module):
    def __init__(self, obs_dim: int = 2, hidden=(128, 64), features: nn.Module | None = None, extra: int = 0, ortho_init: bool = True):
        super().__init__()
        self.v = _with_features(features, mlp([obs_dim + extra, *hidden, 1], out_gain=1.0, ortho=ortho_init))

    def forward(self, obs):
        return self.v(obs).squeeze(-1)
