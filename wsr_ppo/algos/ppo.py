"""Algorithm 1, phases 2 and 3: advantage estimation and the clipped-surrogate update.

Reads top to bottom like CleanRL's ppo_continuous_action.py, one idea per block, but with
separate actor and critic optimisers (Table 4) and GAE that bootstraps on truncation only.

With a cost constraint (``algo.constraint``, PPO-Lagrangian as OmniSafe's PPOLag): a cost critic
V_c learns the discounted episode cost, the cost advantages A_c come from the same GAE, and the
actor's surrogate reads (A_r - lambda A_c) / (1 + lambda) for the iteration's multiplier lambda
(wsr_ppo.algos.lagrange). A_c is centred, not scaled (OmniSafe), so lambda weighs it in cost units;
with ``standardize_cost_advantages`` it is also divided by its std, as the reward's (lambda then weighs
two advantages of unit spread, whatever the cost's discount).

With ``smooth_temporal`` > 0 the actor's loss also carries CAPS's temporal term on the deterministic
command (wsr_ppo.algos.smoothness): the batch then holds the state each transition reached, or with
``smooth_temporal_neighbours: frozen`` its two neighbours' means at the update's start.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import torch
from torch import nn

from wsr_ppo.algos.gae import gae
from wsr_ppo.algos.hyperparams import PPOSettings
from wsr_ppo.algos.losses import approx_kl, clip_fraction, clipped_surrogate, explained_variance, normalize, value_loss
from wsr_ppo.algos.smoothness import frozen_neighbours, neighbour_loss, pairs, temporal_loss
from wsr_ppo.rollout.episodes import Rollout

__all__ = ["Batch", "PPOSettings", "anneal_lr", "critics_apart", "fit_critics", "make_batch", "start_update", "update"]


@dataclass
class Batch:
    """Flat training batch of the valid transitions of a rollout."""

    obs: torch.Tensor
    actions: torch.Tensor
    logp: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor
    values: torch.Tensor
    # the cost constraint only (None otherwise): GAE of the per-step cost, its targets and V_c
    cost_advantages: torch.Tensor | None = None
    cost_returns: torch.Tensor | None = None
    cost_values: torch.Tensor | None = None
    # algo.smooth_temporal only (None otherwise): the state each transition reached, and whether it is the
    # next state of the same episode (wsr_ppo.algos.smoothness)
    reached: torch.Tensor | None = None
    same_episode: torch.Tensor | None = None
    # smooth_temporal_neighbours: frozen (None otherwise): the means, without gradient, at the state each
    # transition reached (its flag: same_episode) and at the state before it, and whether that one is of its episode
    mu_next: torch.Tensor | None = None
    mu_prev: torch.Tensor | None = None
    prev_same_episode: torch.Tensor | None = None

    def __len__(self) -> int:
        return self.obs.shape[0]


def _values(critic: nn.Module, rollout: Rollout):
    """(V(s_t), V of the state step t reached), both (T, B)."""
    T, B = rollout.rewards.shape
    v_all = critic(rollout.obs.reshape((T + 1) * B, -1)).reshape(T + 1, B)
    values, next_values = v_all[:T], v_all[1:]  # next_values[t]: V of the state step t reached
    if rollout.next_obs is not None:  # fixed-length rollouts: obs[t + 1] may start the next episode
        next_values = critic(rollout.next_obs.reshape(T * B, -1)).reshape(T, B)
    return values, next_values


def make_batch(rollout: Rollout, actor, critic: nn.Module, s: PPOSettings, cost_critic: nn.Module | None = None,
               cost_gamma: float | None = None) -> Batch:
    """Phase 2: V on every state, GAE, and the old log-probs of the stored actions; with a
    ``cost_critic`` also the cost advantages and targets of ``rollout.costs``, discounted by
    ``cost_gamma`` (None: the reward's gamma)."""
    with torch.no_grad():
        T, B = rollout.rewards.shape
        values, next_values = _values(critic, rollout)
        adv, ret = gae(rollout.rewards, values, next_values, rollout.terminated, rollout.truncated, s.gamma, s.gae_lambda)
        if s.value_target == "td":  # one-step target, no bootstrap past a termination
            ret = rollout.rewards + s.gamma * next_values * (~rollout.terminated)
        m = rollout.valid
        obs, act = rollout.obs[:T][m], rollout.actions[m]
        batch = Batch(obs=obs, actions=act, logp=actor.log_prob(obs, act), advantages=adv[m], returns=ret[m], values=values[m])
        if s.smooth_temporal and s.smooth_temporal_neighbours == "frozen":  # one pass of the rollout policy's mean
            mu_obs = actor.mu(rollout.obs.reshape((T + 1) * B, -1)).reshape(T + 1, B, -1)
            mu_next = mu_obs[1:] if rollout.next_obs is None else actor.mu(rollout.next_obs.reshape(T * B, -1)).reshape(T, B, -1)
            batch.mu_next, batch.same_episode, batch.mu_prev, batch.prev_same_episode = frozen_neighbours(
                mu_obs, mu_next, rollout.terminated, rollout.truncated, m)
        elif s.smooth_temporal:
            batch.reached, batch.same_episode = pairs(rollout.obs, rollout.next_obs, rollout.terminated, rollout.truncated, m)
        if cost_critic is not None:
            if rollout.costs is None:
                raise ValueError("algo.constraint: the rollout has no per-step cost (the env reports no info['cost'])")
            cv, cnext = _values(cost_critic, rollout)
            cg = s.gamma if cost_gamma is None else cost_gamma
            cadv, cret = gae(rollout.costs, cv, cnext, rollout.terminated, rollout.truncated, cg, s.gae_lambda)
            batch.cost_advantages, batch.cost_returns, batch.cost_values = cadv[m], cret[m], cv[m]
        return batch


def _check_finite(losses: dict[str, torch.Tensor], where: str) -> None:
    """One check for all losses (a single sync); names the offending one."""
    if not torch.isfinite(sum(losses.values())):
        bad = ", ".join(f"{k} = {v.item()}" for k, v in losses.items() if not torch.isfinite(v))
        raise FloatingPointError(f"non-finite {bad} at {where}; the last checkpoint is left as it was")


def anneal_lr(opt_actor, opt_critic, algo: dict, iteration: int, num_iterations: int) -> None:
    """``algo.anneal_lr``: both learning rates fall linearly to 0 over the run (CleanRL), set from
    the iteration's index (a resumed run continues the schedule)."""
    frac = 1.0 - iteration / num_iterations
    for opt, key in ((opt_actor, "actor_lr"), (opt_critic, "critic_lr")):
        for group in opt.param_groups:
            group["lr"] = frac * algo[key]


STATS = ("policy_loss", "value_loss", "entropy", "approx_kl", "clipfrac")


def critics_apart(s: PPOSettings) -> bool:
    """Whether the critics' epochs can run apart from the actor's: per-network clipping and no KL
    early stop (a joint norm or the actor's KL would couple them within the update)."""
    return s.grad_clip == "per_network" and s.target_kl is None


def _minibatches(n: int, s: PPOSettings, generator: torch.Generator):
    """One epoch's shuffled minibatch indices (the generator advances by one permutation)."""
    return torch.tensor_split(torch.randperm(n, generator=generator), min(s.num_minibatches, n))


def _clip(nets: list[nn.Module], s: PPOSettings) -> None:
    """Clip each network's gradient norm to ``max_grad_norm``; ``grad_clip: joint``: one norm
    over the first two (actor and critic, CleanRL's and SB3's one optimiser), the rest each alone."""
    if s.max_grad_norm:
        groups = [list(net.parameters()) for net in nets]
        if s.grad_clip == "joint" and len(groups) > 1:
            groups = [groups[0] + groups[1], *groups[2:]]
        for group in groups:
            nn.utils.clip_grad_norm_(group, s.max_grad_norm)


def fit_critics(critics: list[tuple], obs: torch.Tensor, s: PPOSettings, generator: torch.Generator, where: str) -> list[torch.Tensor]:
    """The critics' half of phase 3 on its own (wsr_ppo.algos.critic_process runs it in a second
    process): each ``(net, optimiser, targets, old values, name, weight)`` takes the K epochs of
    minibatch steps that ``update`` gives it, on the minibatches of ``generator`` (a copy of the
    update's). Per-network clipping and no KL early stop only (``update`` checks). Returns each
    critic's minibatch losses, in order (K x minibatches each)."""
    losses = [[] for _ in critics]
    for epoch in range(s.update_epochs):
        for k, idx in enumerate(_minibatches(len(obs), s, generator)):
            o = obs[idx]
            for i, (net, opt, targets, old, name, weight) in enumerate(critics):
                loss = value_loss(net(o), targets[idx], old[idx], s.clip_value, s.value_clip)
                _check_finite({name: loss}, f"{where}, epoch {epoch}, minibatch {k}")
                opt.zero_grad(set_to_none=True)
                (weight * loss).backward()
                _clip([net], s)
                opt.step()
                losses[i].append(loss.detach())
    return [torch.stack(ls) for ls in losses]


def update(actor, critic, opt_actor, opt_critic, batch: Batch, s: PPOSettings, generator: torch.Generator, where: str = "update",
           cost: tuple | None = None, critic_process=None, standardize_cost_advantages: bool = False) -> dict[str, float]:
    """Phase 3: K epochs of minibatch updates. Returns the iteration's loss metrics (means over
    all minibatches) under CleanRL's TensorBoard tags. ``cost``: (cost critic, its optimiser,
    lambda) for the constrained update (the batch then carries the cost advantages), whose A_c is
    centred, or with ``standardize_cost_advantages`` normalised over the batch as the reward's.
    ``critic_process`` (wsr_ppo.algos.critic_process.CriticProcess): the critics' epochs run there,
    concurrently with the actor's here, on the same minibatches; the networks share no parameters,
    so every weight and statistic is bitwise that of the one-process update. Used only where the
    two halves are independent (per-network clipping, no KL early stop)."""
    return start_update(actor, critic, opt_actor, opt_critic, batch, s, generator, where, cost, critic_process, standardize_cost_advantages)()


def start_update(actor, critic, opt_actor, opt_critic, batch: Batch, s: PPOSettings, generator: torch.Generator, where: str = "update",
                 cost: tuple | None = None, critic_process=None, standardize_cost_advantages: bool = False) -> Callable[[], dict[str, float]]:
    """``update`` up to the critics' result: the actor's epochs (with one process the critics' too)
    are done when it returns; the function it returns waits for the critic process, loads the critics'
    new weights and gives ``update``'s metrics (once: the result is kept). Between the two the actor
    is final and the critics are not, so a rollout may run while the critic process works."""
    n = len(batch)
    per_minibatch = s.normalize_advantages and s.adv_norm_scope == "minibatch"
    unbiased = s.adv_norm_std == "unbiased"
    adv_all = normalize(batch.advantages, unbiased=unbiased) if s.normalize_advantages and not per_minibatch else batch.advantages
    # each critic: (net, optimiser, targets, old values, loss name, weight in the backward pass)
    critics = [(critic, opt_critic, batch.returns, batch.values, "value loss", s.vf_coef)]  # vf_coef 1.0 (the paper's) is exact
    if cost is not None:  # PPO-Lagrangian: the penalised advantage, scaled back by 1 + lambda (OmniSafe)
        cost_critic, opt_cost, lam = cost
        adv_c = batch.cost_advantages
        adv_c = normalize(adv_c, unbiased=unbiased) if standardize_cost_advantages else adv_c - adv_c.mean()
        adv_all = (adv_all - lam * adv_c) / (1.0 + lam)
        critics.append((cost_critic, opt_cost, batch.cost_returns, batch.cost_values, "cost value loss", 1.0))
    apart = critic_process is not None and critics_apart(s)
    if apart:  # the critics' epochs start there, on a copy of the generator: the same permutations
        critic_process.submit(critics, batch.obs, s, generator.get_state(), where)
    sums, no_value = torch.zeros(len(STATS)), torch.zeros(())  # the value loss is summed apart, below
    critic_losses = [[] for _ in critics]  # each critic's minibatch losses, in order
    count, epochs_run, first_ratio_dev = 0, 0, None
    smooth_sum = torch.zeros(())
    frozen = bool(s.smooth_temporal) and s.smooth_temporal_neighbours == "frozen"
    for epoch in range(s.update_epochs):
        epoch_kl = torch.zeros(())
        chunks = _minibatches(n, s, generator)
        for k, idx in enumerate(chunks):
            obs, adv, logp_old = batch.obs[idx], adv_all[idx], batch.logp[idx]
            if per_minibatch:
                adv = normalize(adv, unbiased=unbiased)

            # --- actor: clipped surrogate + entropy bonus (Algorithm 1, lines 21-25)
            if s.smooth_temporal:  # one pass of the mean network over the states and (live) the states they reached
                mu_all = actor.mu(obs if frozen else torch.cat((obs, batch.reached[idx])))
                mu, mu_reached = mu_all[:len(idx)], mu_all[len(idx):]
                dist = actor.dist_at(mu)
            else:
                dist = actor.dist(obs)
            logp = dist.log_prob(batch.actions[idx]).sum(-1)
            entropy = dist.entropy().sum(-1).mean()
            pg_loss, ratio = clipped_surrogate(logp, logp_old, adv, s.clip_coef)
            actor_loss = pg_loss - s.ent_coef * entropy if s.ent_coef else pg_loss
            if s.smooth_temporal:  # CAPS's temporal term on the deterministic command (wsr_ppo.algos.smoothness)
                if frozen:
                    smooth, step = neighbour_loss(mu, batch.mu_next[idx], batch.same_episode[idx], batch.mu_prev[idx],
                                                  batch.prev_same_episode[idx], s.smooth_temporal_power)
                else:
                    smooth = temporal_loss(mu, mu_reached, batch.same_episode[idx], s.smooth_temporal_power)
                    step = smooth.detach()
                actor_loss = actor_loss + s.smooth_temporal * smooth
                smooth_sum += step
            losses = {"policy loss": actor_loss}

            # --- critics: squared error to their targets (lines 23, 26), here or in the critic process
            if not apart:
                c_losses = [value_loss(net(obs), targets[idx], old[idx], s.clip_value, s.value_clip) for net, _, targets, old, _, _ in critics]
                losses.update({c[4]: loss for c, loss in zip(critics, c_losses)})
            _check_finite(losses, f"{where}, epoch {epoch}, minibatch {k}")
            if first_ratio_dev is None:
                first_ratio_dev = (ratio - 1.0).abs().max().item()

            # --- a backward pass per network: they share no parameters, so each receives exactly
            # the gradient of its own loss (bitwise that of one pass over the sum); separate
            # clipping and Adam steps
            nets = [(actor, opt_actor, actor_loss, 1.0)] + ([] if apart else [(c[0], c[1], loss, c[5]) for c, loss in zip(critics, c_losses)])
            for _, opt, _, _ in nets:
                opt.zero_grad(set_to_none=True)
            for _, _, loss, weight in nets:
                (weight * loss).backward()  # x 1.0 is exact
            _clip([net for net, _, _, _ in nets], s)
            for _, opt, _, _ in nets:
                opt.step()
            if not apart:
                for i, loss in enumerate(c_losses):
                    critic_losses[i].append(loss.detach())

            with torch.no_grad():
                kl = approx_kl(logp, logp_old)
                epoch_kl += kl
                sums += torch.stack((pg_loss, no_value, entropy, kl, clip_fraction(ratio, s.clip_coef)))
            count += 1
        epochs_run += 1
        if s.target_kl is not None and epoch_kl.item() / len(chunks) > s.target_kl:
            break
    policy_std = actor.log_std.exp().mean().item()  # now: the actor may change before the critics' result is read

    @functools.cache
    def finish() -> dict[str, float]:
        losses = critic_process.result(critics) if apart else critic_losses
        for v_loss in losses[0]:  # the sum in float32, in minibatch order
            sums[1] += v_loss
        out = {f"losses/{k}": v / count for k, v in zip(STATS, sums.tolist())}
        out["losses/explained_variance"] = float(explained_variance(batch.values, batch.returns))
        out["losses/epochs"] = epochs_run
        out["losses/first_ratio_dev"] = first_ratio_dev  # |ratio - 1| on the first minibatch: must be ~0
        out["charts/policy_std"] = policy_std
        if s.smooth_temporal:
            out["losses/smoothness"] = smooth_sum.item() / count  # mean command step (power 2: squared) along the pairs [action units]
        if cost is not None:
            out["losses/cost_value_loss"] = sum(float(c) for c in losses[1]) / count
            out["losses/cost_explained_variance"] = float(explained_variance(batch.cost_values, batch.cost_returns))
        return out

    return finish
