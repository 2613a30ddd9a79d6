"""Algorithm 1, phases 2 and 3: advantage estimation and the clipped-surrogate update.

Reads top to bottom like CleanRL's ppo_continuous_action.py, one idea per block, but with
separate actor and critic optimisers (Table 4) and GAE that bootstraps on truncation only.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from wsr_ppo.gae import gae
from wsr_ppo.losses import approx_kl, clip_fraction, clipped_surrogate, explained_variance, normalize, value_loss
from wsr_ppo.rollout import Rollout


@dataclass(frozen=True)
class PPOSettings:
    """The update's hyperparameters (conf/algo/*.yaml documents each value and its source)."""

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


@dataclass
class Batch:
    """Flat training batch of the valid transitions of a rollout."""

    obs: torch.Tensor
    actions: torch.Tensor
    logp: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor
    values: torch.Tensor

    def __len__(self) -> int:
        return self.obs.shape[0]


@torch.no_grad()
def make_batch(rollout: Rollout, actor, critic: nn.Module, s: PPOSettings) -> Batch:
    """Phase 2: V on every state, GAE, and the old log-probs of the stored actions."""
    T, B = rollout.rewards.shape
    v_all = critic(rollout.obs.reshape((T + 1) * B, -1)).reshape(T + 1, B)
    values, next_values = v_all[:T], v_all[1:]  # next_values[t]: V of the state step t reached
    adv, ret = gae(rollout.rewards, values, next_values, rollout.terminated, rollout.truncated, s.gamma, s.gae_lambda)
    if s.value_target == "td":  # one-step target, no bootstrap past a termination
        ret = rollout.rewards + s.gamma * next_values * (~rollout.terminated)
    m = rollout.valid
    obs, act = rollout.obs[:T][m], rollout.actions[m]
    return Batch(obs=obs, actions=act, logp=actor.log_prob(obs, act), advantages=adv[m], returns=ret[m], values=values[m])


def _check_finite(name: str, value: torch.Tensor, where: str) -> None:
    if not torch.isfinite(value):
        raise FloatingPointError(f"non-finite {name} ({value.item()}) at {where}; the last checkpoint is left as it was")


def update(actor, critic, opt_actor, opt_critic, batch: Batch, s: PPOSettings, generator: torch.Generator, where: str = "update") -> dict[str, float]:
    """Phase 3: K epochs of minibatch updates. Returns the iteration's loss metrics (means over
    all minibatches) under CleanRL's TensorBoard tags."""
    n = len(batch)
    adv_all = normalize(batch.advantages) if s.normalize_advantages else batch.advantages
    sums = dict.fromkeys(("policy_loss", "value_loss", "entropy", "approx_kl", "clipfrac"), 0.0)
    count, epochs_run, first_ratio_dev = 0, 0, None
    for epoch in range(s.update_epochs):
        perm = torch.randperm(n, generator=generator)
        epoch_kl = []
        for k, idx in enumerate(torch.tensor_split(perm, min(s.num_minibatches, n))):
            at = f"{where}, epoch {epoch}, minibatch {k}"
            obs, adv = batch.obs[idx], adv_all[idx]

            # --- actor: clipped surrogate + entropy bonus (Algorithm 1, lines 21-25)
            dist = actor.dist(obs)
            logp = dist.log_prob(batch.actions[idx]).sum(-1)
            entropy = dist.entropy().sum(-1).mean()
            pg_loss, ratio = clipped_surrogate(logp, batch.logp[idx], adv, s.clip_coef)
            actor_loss = pg_loss - s.ent_coef * entropy if s.ent_coef else pg_loss
            _check_finite("policy loss", actor_loss, at)
            if first_ratio_dev is None:
                first_ratio_dev = (ratio - 1.0).abs().max().item()
            opt_actor.zero_grad(set_to_none=True)
            actor_loss.backward()
            if s.max_grad_norm:
                nn.utils.clip_grad_norm_(actor.parameters(), s.max_grad_norm)
            opt_actor.step()

            # --- critic: squared error to the GAE returns (line 23, 26)
            v_loss = value_loss(critic(obs), batch.returns[idx], batch.values[idx], s.clip_value)
            _check_finite("value loss", v_loss, at)
            opt_critic.zero_grad(set_to_none=True)
            v_loss.backward()
            if s.max_grad_norm:
                nn.utils.clip_grad_norm_(critic.parameters(), s.max_grad_norm)
            opt_critic.step()

            kl = approx_kl(logp.detach(), batch.logp[idx])
            epoch_kl.append(kl.item())
            for key, val in (("policy_loss", pg_loss.detach()), ("value_loss", v_loss.detach()), ("entropy", entropy.detach()), ("approx_kl", kl), ("clipfrac", clip_fraction(ratio.detach(), s.clip_coef))):
                sums[key] += val.item()
            count += 1
        epochs_run += 1
        if s.target_kl is not None and sum(epoch_kl) / len(epoch_kl) > s.target_kl:
            break
    out = {f"losses/{k}": v / count for k, v in sums.items()}
    out["losses/explained_variance"] = float(explained_variance(batch.values, batch.returns))
    out["losses/epochs"] = epochs_run
    out["losses/first_ratio_dev"] = first_ratio_dev  # |ratio - 1| on the first minibatch: must be ~0
    out["charts/policy_std"] = actor.log_std.exp().mean().item()
    return out
