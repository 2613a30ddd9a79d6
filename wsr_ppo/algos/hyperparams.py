"""The agents' hyperparameters as typed settings, torch-free so that a config is validated
(wsr_ppo.run.config) before torch is imported. conf/algo/*.yaml documents each value and its source."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

#: the fixed feature layers ``algo.features`` may name (wsr_ppo.algos.features builds them)
FEATURES = ("stop_point", "stop_point_drift")
#: the Lagrange-multiplier methods ``algo.constraint.method`` may name (wsr_ppo.algos.lagrange)
LAGRANGE_METHODS = ("lagrangian", "pid_lagrangian")


@dataclass(frozen=True)
class PPOSettings:
    """The PPO update's hyperparameters (wsr_ppo.algos.ppo)."""

    KIND: ClassVar[str] = "ppo"

    gamma: float = 0.98
    gae_lambda: float = 0.90
    update_epochs: int = 10
    num_minibatches: int = 1
    clip_coef: float = 0.2
    ent_coef: float = 0.01
    normalize_advantages: bool = True
    clip_value: float | None = None
    max_grad_norm: float | None = 0.5
    target_kl: float | None = None
    value_target: str = "gae"  # "gae": A + V (lambda-return); "td": r + gamma V(s') (Algorithm 1, line 15)
    # CleanRL / Stable-Baselines3 conventions, for matched comparisons (conf/algo/cleanrl.yaml):
    adv_norm_scope: str = "batch"  # "batch": once over the whole batch (ours); "minibatch": per minibatch (theirs)
    grad_clip: str = "per_network"  # "per_network": each net's norm (separate optimisers); "joint": one norm over both
    vf_coef: float = 1.0  # weight of the value loss in the backward pass (theirs: one optimiser for both nets)
    adv_norm_std: str = "population"  # the std advantages are divided by: "population" (ours) | "unbiased" (torch's .std(): theirs)
    smooth_temporal: float = 0.0  # CAPS's temporal weight lambda_T on the deterministic command's step (0: off; wsr_ppo.algos.smoothness)
    smooth_temporal_power: int = 1  # 1: |step| (CAPS); 2: step^2 (the action-rate penalty)
    smooth_temporal_neighbours: str = "live"  # "live": both states' means in the pass; "frozen": the neighbours' at the update's start
    value_clip: str = "max"  # with clip_value: "max" of clipped and unclipped squared errors (PPO2, CleanRL) | "clipped_prediction" (SB3's clip_range_vf)


@dataclass(frozen=True)
class SACSettings:
    """The Soft Actor-Critic agent's hyperparameters (wsr_ppo.algos.sac)."""

    KIND: ClassVar[str] = "sac"

    gamma: float = 0.98
    tau: float = 0.005
    batch_size: int = 256
    buffer_size: int = 1_000_000
    learning_starts: int = 5000
    updates_per_step: int = 1
    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    alpha_lr: float = 3e-4
    alpha_init: float = 1.0
    autotune: bool = True
    target_entropy: float | None = None  # None: -act_dim
    max_grad_norm: float | None = None
