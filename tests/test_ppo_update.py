"""The PPO update (wsr_ppo.algos.ppo.update) on fixed batches, against hand computation: the losses of
the first epoch, the trust region after it, gradient clipping and target_kl."""

from __future__ import annotations

import copy
import math

import pytest
import torch

from wsr_ppo.algos.losses import clipped_surrogate, normalize
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.ppo import Batch, PPOSettings, update


def fixed_batch(n: int = 16, seed: int = 0) -> tuple[Actor, Critic, Batch]:
    torch.manual_seed(seed)
    actor, critic = Actor(), Critic()
    obs = torch.randn(n, 2)
    act = torch.randn(n, 1)
    with torch.no_grad():
        logp = actor.log_prob(obs, act)
        values = critic(obs)
    return actor, critic, Batch(obs=obs, actions=act, logp=logp, advantages=torch.randn(n), returns=torch.randn(n) * 5, values=values)


def _sgd_update(actor, critic, b, s, lr_actor=1.0, lr_critic=0.1):
    opts = torch.optim.SGD(actor.parameters(), lr=lr_actor), torch.optim.SGD(critic.parameters(), lr=lr_critic)
    return update(actor, critic, *opts, b, s, torch.Generator().manual_seed(0))


def test_update_losses_equal_hand_computation_on_a_fixed_batch():
    actor, critic, b = fixed_batch()
    s = PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None)
    with torch.no_grad():
        mu, sigma = actor.mu(b.obs)[:, 0], actor.log_std.exp()[0]
        a = b.actions[:, 0]
        logp = -0.5 * ((a - mu) / sigma) ** 2 - torch.log(sigma) - 0.5 * math.log(2 * math.pi)
        adv = (b.advantages - b.advantages.mean()) / (b.advantages.std(unbiased=False) + 1e-8)
        ratio = torch.exp(logp - b.logp)
        pg = -torch.minimum(ratio * adv, ratio.clamp(0.8, 1.2) * adv).mean()
        vloss = ((critic(b.obs) - b.returns) ** 2).mean()
        entropy = 0.5 + 0.5 * math.log(2 * math.pi) + torch.log(sigma)
        res = b.returns - b.values
        ev = 1.0 - ((res - res.mean()) ** 2).mean() / ((b.returns - b.returns.mean()) ** 2).mean()
    m = update(actor, critic, torch.optim.Adam(actor.parameters()), torch.optim.Adam(critic.parameters()), b, s, torch.Generator().manual_seed(0))
    assert m["losses/policy_loss"] == pytest.approx(pg.item(), abs=1e-6)
    assert m["losses/value_loss"] == pytest.approx(vloss.item(), rel=1e-6)
    assert m["losses/entropy"] == pytest.approx(entropy.item(), rel=1e-6)
    assert m["losses/explained_variance"] == pytest.approx(ev.item(), abs=1e-6)  # of the critic's old values
    assert m["losses/first_ratio_dev"] < 1e-6  # the stored log-probs are the current policy's


def test_the_second_epoch_sees_the_moved_policy_and_its_statistics_equal_hand_computation():
    # SGD makes the update reproducible by hand: epoch 1 moves the policy (theta_1), epoch 2's
    # ratio, KL, clip fraction and surrogate are those of theta_1 against the stored log-probs
    actor0, critic0, b = fixed_batch(64)
    s1 = PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None, ent_coef=0.0)
    one, c1 = copy.deepcopy(actor0), copy.deepcopy(critic0)
    m1 = _sgd_update(one, c1, b, s1)
    with torch.no_grad():
        ratio = torch.exp(one.log_prob(b.obs, b.actions) - b.logp)
        kl = ((ratio - 1) - torch.log(ratio)).mean()
        clipfrac = ((ratio - 1).abs() > 0.2).float().mean()
        adv = normalize(b.advantages)
        pg = -torch.minimum(ratio * adv, ratio.clamp(0.8, 1.2) * adv).mean()
    assert kl > 0.01 and 0.1 < clipfrac < 0.9  # the trust region binds on part of the batch

    m2 = _sgd_update(copy.deepcopy(actor0), copy.deepcopy(critic0), b, PPOSettings(**{**s1.__dict__, "update_epochs": 2}))
    assert m2["losses/epochs"] == 2
    assert m2["losses/approx_kl"] == pytest.approx((m1["losses/approx_kl"] + kl.item()) / 2, rel=1e-5)
    assert m2["losses/clipfrac"] == pytest.approx(clipfrac.item() / 2, rel=1e-6)
    assert m2["losses/policy_loss"] == pytest.approx((m1["losses/policy_loss"] + pg.item()) / 2, rel=1e-5)


def test_the_clipped_surrogate_has_no_gradient_where_the_clip_binds():
    # ratio r and advantage A per sample; the objective is min(r A, clip(r, 0.8, 1.2) A): the clipped
    # branch is taken (gradient 0) for r > 1.2 with A > 0 and for r < 0.8 with A < 0
    r = torch.tensor([0.5, 0.9, 1.1, 1.5, 0.5, 1.5, 0.9])
    adv = torch.tensor([1.0, 1.0, 1.0, 1.0, -1.0, -1.0, -2.0])
    logp = torch.log(r).requires_grad_()
    loss, ratio = clipped_surrogate(logp, torch.zeros(7), adv, 0.2)
    loss.backward()
    n = 7
    # d(-r A / n) / d log r = -r A / n where unclipped
    expect = torch.tensor([-0.5, -0.9, -1.1, 0.0, 0.0, 1.5, 1.8]) / n
    torch.testing.assert_close(logp.grad, expect)
    assert loss.item() == pytest.approx(-(0.5 + 0.9 + 1.1 + 1.2 - 0.8 - 1.5 - 1.8) / n)
    torch.testing.assert_close(ratio, r)


def test_gradients_are_clipped_to_max_grad_norm_per_network():
    actor0, critic0, b = fixed_batch(64)
    s = PPOSettings(update_epochs=1, num_minibatches=1, ent_coef=0.0)
    moves = {}
    for clip in (None, 1e-3):
        actor, critic = copy.deepcopy(actor0), copy.deepcopy(critic0)
        _sgd_update(actor, critic, b, PPOSettings(**{**s.__dict__, "max_grad_norm": clip}), lr_actor=1.0, lr_critic=1.0)
        moves[clip] = [torch.cat([(p1 - p0).flatten() for p0, p1 in zip(n0.parameters(), n1.parameters())])
                       for n0, n1 in ((actor0, actor), (critic0, critic))]
    for raw, clipped in zip(moves[None], moves[1e-3]):
        assert raw.norm() > 0.01  # the clip binds
        assert clipped.norm().item() == pytest.approx(1e-3, rel=1e-4)  # each network's own norm: clipped separately
        assert torch.nn.functional.cosine_similarity(raw, clipped, dim=0) > 0.9999  # the same direction, only shorter


@pytest.mark.parametrize("target_kl,epochs", [(None, 5), (1e-12, 1), (1e6, 5)])
def test_target_kl_stops_the_epochs_once_the_mean_kl_of_an_epoch_exceeds_it(target_kl, epochs):
    # 2 minibatches: the first epoch's second minibatch already sees a moved policy (KL > 0)
    actor, critic, b = fixed_batch(64)
    s = PPOSettings(update_epochs=5, num_minibatches=2, target_kl=target_kl)
    m = _sgd_update(actor, critic, b, s, lr_actor=0.3)
    assert m["losses/epochs"] == epochs and m["losses/approx_kl"] > 0


def test_entropy_coefficient_zero_removes_exactly_the_entropy_term():
    # with plain SGD (lr 1) the update is linear in the loss: the entropy bonus c H of a Gaussian
    # with state-independent log sigma moves log sigma by exactly +c and nothing else
    actor0, critic, b = fixed_batch()
    outs = {}
    for c in (0.0, 0.01):
        actor = copy.deepcopy(actor0)
        s = PPOSettings(update_epochs=1, num_minibatches=1, ent_coef=c, max_grad_norm=None)
        update(actor, copy.deepcopy(critic), torch.optim.SGD(actor.parameters(), lr=1.0), torch.optim.SGD(critic.parameters(), lr=0.0), b, s, torch.Generator().manual_seed(0))
        outs[c] = actor
    assert (outs[0.01].log_std - outs[0.0].log_std).item() == pytest.approx(0.01, abs=1e-6)
    for p0, p1 in zip(outs[0.0].mu.parameters(), outs[0.01].mu.parameters()):
        assert torch.equal(p0, p1)


def test_a_non_finite_loss_names_the_loss_and_where():
    from wsr_ppo.algos.ppo import _check_finite

    _check_finite({"policy loss": torch.tensor(1.0), "value loss": torch.tensor(2.0)}, "here")  # finite: nothing
    with pytest.raises(FloatingPointError, match=r"^non-finite value loss = inf at here; the last checkpoint is left as it was$"):
        _check_finite({"policy loss": torch.tensor(1.0), "value loss": torch.tensor(math.inf)}, "here")
    with pytest.raises(FloatingPointError, match=r"^non-finite policy loss = nan, value loss = inf at here;"):
        _check_finite({"policy loss": torch.tensor(math.nan), "value loss": torch.tensor(math.inf)}, "here")
    actor, critic, b = fixed_batch()
    b.returns[3] = math.nan
    with pytest.raises(FloatingPointError, match=r"^non-finite value loss = nan at update, epoch 0, minibatch 0;"):
        _sgd_update(actor, critic, b, PPOSettings())
    actor, critic, b = fixed_batch()
    b.advantages[0] = math.nan
    with pytest.raises(FloatingPointError, match=r"^non-finite policy loss = nan at update, epoch 0, minibatch 0;"):
        _sgd_update(actor, critic, b, PPOSettings())


def test_one_sgd_step_moves_each_network_down_its_own_loss_and_reports_the_means():
    # lr 0.1 on both: theta' = theta - 0.1 grad(L), with L_actor = -E[A] (ratio 1, advantages raw)
    # and L_critic the clipped value loss of old values that differ from the critic's
    actor0, critic0, b = fixed_batch(32)
    b.values = b.values + torch.linspace(-1.0, 1.0, 32)
    s = PPOSettings(update_epochs=1, num_minibatches=1, ent_coef=0.0, max_grad_norm=None, normalize_advantages=False, clip_value=0.2)
    actor, critic = copy.deepcopy(actor0), copy.deepcopy(critic0)
    m = _sgd_update(actor, critic, b, s, lr_actor=0.1, lr_critic=0.1)
    ha, hc = copy.deepcopy(actor0), copy.deepcopy(critic0)
    ratio = torch.exp(ha.log_prob(b.obs, b.actions) - b.logp)
    l_actor = -torch.minimum(ratio * b.advantages, ratio.clamp(0.8, 1.2) * b.advantages).mean()
    v = hc(b.obs)
    l_critic = torch.max((v - b.returns) ** 2, (b.values + (v - b.values).clamp(-0.2, 0.2) - b.returns) ** 2).mean()
    (l_actor + l_critic).backward()
    for net, hand in ((actor, ha), (critic, hc)):
        for p, p0 in zip(net.parameters(), hand.parameters()):
            torch.testing.assert_close(p, p0 - 0.1 * p0.grad, rtol=1e-5, atol=1e-7)
    assert m["losses/policy_loss"] == pytest.approx(-b.advantages.mean().item(), rel=1e-5)  # no normalisation
    assert m["losses/value_loss"] == pytest.approx(l_critic.item(), rel=1e-5)
    assert m["charts/policy_std"] == pytest.approx(actor.log_std.exp().mean().item())
    assert set(m) == {"losses/policy_loss", "losses/value_loss", "losses/entropy", "losses/approx_kl", "losses/clipfrac",
                      "losses/explained_variance", "losses/epochs", "losses/first_ratio_dev", "charts/policy_std"}


def test_the_logged_losses_are_means_over_all_minibatches():
    # learning rates 0: every minibatch sees the same networks, so the mean over the two equal
    # minibatches is the mean over the batch
    actor, critic, b = fixed_batch(64)
    s = PPOSettings(update_epochs=1, num_minibatches=2, ent_coef=0.0)
    m = _sgd_update(actor, critic, b, s, lr_actor=0.0, lr_critic=0.0)
    with torch.no_grad():
        assert m["losses/value_loss"] == pytest.approx(((critic(b.obs) - b.returns) ** 2).mean().item(), rel=1e-5)
    assert m["losses/policy_loss"] == pytest.approx(-normalize(b.advantages).mean().item(), abs=1e-6)


@pytest.mark.parametrize("kls,target,epochs", [
    ([0.0, 0.3, 0.0], 0.05, 1),    # the mean of the epoch (0.1), not its last minibatch, is compared
    ([0.03, 0.03, 0.03], 0.05, 3),  # the mean (0.03), not the sum
    ([0.25, 0.25, 0.25], 0.25, 3),  # strictly above the target
])
def test_target_kl_compares_the_mean_kl_of_an_epoch(monkeypatch, kls, target, epochs):
    import wsr_ppo.algos.ppo as ppo

    seq = iter(kls * 3)
    monkeypatch.setattr(ppo, "approx_kl", lambda new, old: torch.tensor(next(seq)))
    actor, critic, b = fixed_batch(30)
    m = _sgd_update(actor, critic, b, PPOSettings(update_epochs=3, num_minibatches=3, target_kl=target))
    assert m["losses/epochs"] == epochs


# ----------------------------------------------------------------------------- CleanRL / SB3 conventions (algo=cleanrl)
def _grads(actor, critic, b, s) -> tuple[torch.Tensor, torch.Tensor]:
    """The gradients the optimisers received (one minibatch, one epoch; lr 0 leaves the nets alone)."""
    _sgd_update(actor, critic, b, s, lr_actor=0.0, lr_critic=0.0)
    return tuple(torch.cat([p.grad.flatten() for p in net.parameters()]) for net in (actor, critic))


def test_joint_clipping_scales_both_networks_by_one_factor_of_their_joint_norm():
    actor0, critic0, b = fixed_batch(64)
    base = PPOSettings(update_epochs=1, num_minibatches=1, ent_coef=0.0, max_grad_norm=None)
    ga, gc = _grads(copy.deepcopy(actor0), copy.deepcopy(critic0), b, base)
    joint = torch.cat((ga, gc)).norm().item()
    assert joint > 1e-2 and ga.norm() > 1e-4 and gc.norm() > 1e-4
    ca, cc = _grads(copy.deepcopy(actor0), copy.deepcopy(critic0), b, PPOSettings(**{**base.__dict__, "max_grad_norm": 1e-3, "grad_clip": "joint"}))
    scale = 1e-3 / (joint + 1e-6)  # torch's clip_grad_norm_: max_norm / (total_norm + 1e-6)
    torch.testing.assert_close(ca, ga * scale, rtol=1e-5, atol=1e-12)
    torch.testing.assert_close(cc, gc * scale, rtol=1e-5, atol=1e-12)
    assert torch.cat((ca, cc)).norm().item() == pytest.approx(1e-3, rel=1e-4)  # per network each would be 1e-3


def test_vf_coef_scales_the_critic_gradient_and_leaves_the_actor_alone():
    actor0, critic0, b = fixed_batch(32)
    base = PPOSettings(update_epochs=1, num_minibatches=1, ent_coef=0.0, max_grad_norm=None)
    g1 = _grads(copy.deepcopy(actor0), copy.deepcopy(critic0), b, base)
    g4 = _grads(copy.deepcopy(actor0), copy.deepcopy(critic0), b, PPOSettings(**{**base.__dict__, "vf_coef": 0.25}))
    torch.testing.assert_close(g4[0], g1[0])
    torch.testing.assert_close(g4[1], 0.25 * g1[1])


def test_minibatch_advantage_normalisation_normalises_each_minibatch_on_its_own():
    # one epoch, 2 minibatches, SGD on the actor only: the policy loss of each minibatch uses
    # that minibatch's own mean and std (CleanRL, SB3), not the batch's
    actor0, critic0, b = fixed_batch(32)
    b.advantages[:16] += 5.0  # the halves differ in mean: the two scopes differ
    s = PPOSettings(update_epochs=1, num_minibatches=2, ent_coef=0.0, max_grad_norm=None, adv_norm_scope="minibatch")
    perm = torch.randperm(32, generator=torch.Generator().manual_seed(0))
    chunks = torch.tensor_split(perm, 2)
    expected = []
    with torch.no_grad():
        for idx in chunks[:1]:  # the first minibatch sees the untouched policy
            logp = actor0.log_prob(b.obs[idx], b.actions[idx])
            adv = normalize(b.advantages[idx])
            expected.append(clipped_surrogate(logp, b.logp[idx], adv, 0.2)[0].item())
    losses = []
    import wsr_ppo.algos.ppo as ppo

    real = ppo.clipped_surrogate

    def spy(logp, logp_old, adv, clip):
        out = real(logp, logp_old, adv, clip)
        losses.append((out[0].item(), adv.mean().item(), adv.std(unbiased=False).item()))
        return out

    ppo.clipped_surrogate = spy
    try:
        _sgd_update(copy.deepcopy(actor0), copy.deepcopy(critic0), b, s, lr_actor=0.1)
    finally:
        ppo.clipped_surrogate = real
    assert losses[0][0] == pytest.approx(expected[0], rel=1e-5)
    for _, mean, std in losses:  # each minibatch's advantages: mean 0, std 1
        assert mean == pytest.approx(0.0, abs=1e-6) and std == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("normalize_advantages, scope, std", [(True, "batch", "population"), (True, "batch", "unbiased"), (False, "minibatch", "population"),
                                                             (False, "batch", "population")])
def test_the_advantages_a_minibatch_sees_under_each_normalisation_setting(normalize_advantages, scope, std):
    # batch scope: the batch's normalised advantages, indexed (a minibatch's mean is not 0);
    # normalisation off: the raw advantages, whatever the scope
    actor0, critic0, b = fixed_batch(32)
    b.advantages[:16] += 5.0
    s = PPOSettings(update_epochs=1, num_minibatches=2, ent_coef=0.0, max_grad_norm=None,
                    normalize_advantages=normalize_advantages, adv_norm_scope=scope, adv_norm_std=std)
    chunks = torch.tensor_split(torch.randperm(32, generator=torch.Generator().manual_seed(0)), 2)
    full = normalize(b.advantages, unbiased=std == "unbiased") if normalize_advantages else b.advantages
    seen = []
    import wsr_ppo.algos.ppo as ppo

    real = ppo.clipped_surrogate
    ppo.clipped_surrogate = lambda logp, logp_old, adv, clip: (seen.append(adv.clone()), real(logp, logp_old, adv, clip))[1]
    try:
        _sgd_update(copy.deepcopy(actor0), copy.deepcopy(critic0), b, s, lr_actor=0.1)
    finally:
        ppo.clipped_surrogate = real
    for adv, idx in zip(seen, chunks):
        torch.testing.assert_close(adv, full[idx])
