"""GAE, PPO losses and the actor-critic against small hand-computed cases."""

import math

import pytest
import torch

from wsr_ppo.algos.gae import gae
from wsr_ppo.algos.losses import approx_kl, clip_fraction, clipped_surrogate, explained_variance, normalize, value_loss
from wsr_ppo.algos.networks import Actor, Critic

R = torch.tensor([[1.0], [2.0], [3.0]])
V = torch.tensor([[0.5], [1.0], [1.5]])
F = torch.zeros(3, 1, dtype=torch.bool)


def _flags(t=None):
    f = F.clone()
    if t is not None:
        f[t, 0] = True
    return f


def test_gae_without_episode_end():
    # gamma = lambda = 0.5: deltas 1.0, 1.75, 2.5; A = 1.59375, 2.375, 2.5
    adv, ret = gae(R, V, torch.tensor([[1.0], [1.5], [2.0]]), F, F, 0.5, 0.5)
    torch.testing.assert_close(adv[:, 0], torch.tensor([1.59375, 2.375, 2.5]))
    torch.testing.assert_close(ret, adv + V)


def test_gae_termination_does_not_bootstrap():
    # episode terminates at t = 1: V(s_2') is ignored (set to 99 to prove it) and A_0 stops there
    adv, _ = gae(R, V, torch.tensor([[1.0], [99.0], [2.0]]), _flags(1), F, 0.5, 0.5)
    torch.testing.assert_close(adv[:, 0], torch.tensor([1.25, 1.0, 2.5]))


def test_gae_truncation_bootstraps_the_final_observation():
    # truncated at t = 1 with V(final obs) = 4: delta_1 = 2 + 0.5 * 4 - 1 = 3; no carry into t = 2
    adv, _ = gae(R, V, torch.tensor([[1.0], [4.0], [2.0]]), F, _flags(1), 0.5, 0.5)
    torch.testing.assert_close(adv[:, 0], torch.tensor([1.75, 3.0, 2.5]))


def test_gae_limits():
    nv = torch.tensor([[1.0], [1.5], [2.0]])
    adv0, _ = gae(R, V, nv, F, _flags(2), 0.9, 0.0)  # lambda = 0: the TD error (truncated: bootstrapped)
    torch.testing.assert_close(adv0[:, 0], R[:, 0] + 0.9 * nv[:, 0] - V[:, 0])
    adv1, _ = gae(R, V, nv, _flags(2), F, 0.9, 1.0)  # lambda = 1, terminated: Monte-Carlo return - V
    mc = torch.tensor([1 + 0.9 * 2 + 0.81 * 3, 2 + 0.9 * 3, 3.0])
    torch.testing.assert_close(adv1[:, 0], mc - V[:, 0])


def test_normalize():
    a = normalize(torch.tensor([1.0, 2.0, 3.0, 4.0]))
    assert abs(float(a.mean())) < 1e-7 and float(a.std(unbiased=False)) == pytest.approx(1.0, abs=1e-6)


def test_ratio_one_gives_the_plain_policy_gradient():
    logp = torch.tensor([-1.0, -0.3, -2.0])
    adv = torch.tensor([0.5, -1.0, 2.0])
    loss, ratio = clipped_surrogate(logp, logp, adv, 0.2)
    assert torch.equal(ratio, torch.ones(3))
    assert float(loss) == pytest.approx(-float(adv.mean()))
    assert float(approx_kl(logp, logp)) == 0.0 and float(clip_fraction(ratio, 0.2)) == 0.0


def test_clipped_surrogate_hand_computed():
    r = torch.tensor([0.5, 1.0, 1.5, 1.1])
    adv = torch.tensor([1.0, -1.0, 1.0, -2.0])
    logp_old = torch.zeros(4)
    logp_new = torch.log(r).requires_grad_()
    loss, ratio = clipped_surrogate(logp_new, logp_old, adv, 0.2)
    # min terms: 0.5, -1, 1.2 (clipped), -2.2 -> mean -0.375
    assert loss.item() == pytest.approx(0.375)
    assert float(clip_fraction(ratio, 0.2)) == 0.5
    kl = ((r - 1) - torch.log(r)).mean()
    assert float(approx_kl(logp_new, logp_old)) == pytest.approx(float(kl))
    loss.backward()
    # d loss / d logp_i = -r_i A_i / 4 where unclipped, 0 where the clip is active (i = 2)
    torch.testing.assert_close(logp_new.grad, torch.tensor([-0.125, 0.25, 0.0, 0.55]))


def test_value_loss_plain_and_clipped():
    v, tgt, old = torch.tensor([1.0, 3.0]), torch.tensor([2.0, 2.0]), torch.tensor([0.0, 2.0])
    assert float(value_loss(v, tgt)) == pytest.approx(1.0)
    # clip 0.5: first: max(1, (0.5 - 2)^2 = 2.25); second: max(1, (2.5 - 2)^2) = 1 -> 1.625
    assert float(value_loss(v, tgt, old, 0.5)) == pytest.approx(1.625)


def test_explained_variance():
    y = torch.tensor([1.0, 2.0, 3.0, 4.0])
    assert float(explained_variance(y, y)) == 1.0
    assert float(explained_variance(torch.zeros(4) + 2.0, y)) == pytest.approx(0.0)
    # residual y - y_pred = [0, 1, 0, 1]: mean 0.5, variance 0.25; Var[y] = 1.25 -> 1 - 0.2 = 0.8
    # (the mean square of the residual would give 0.6; the arguments swapped (Var[y_pred] = 1) 0.75)
    y_pred = torch.tensor([1.0, 1.0, 3.0, 3.0])
    assert float(explained_variance(y_pred, y)) == pytest.approx(0.8)
    assert float(explained_variance(y, y_pred)) == pytest.approx(0.75)
    assert math.isnan(float(explained_variance(y, torch.ones(4))))  # Var[y] = 0


def test_actor_log_prob_and_entropy_are_gaussian():
    torch.manual_seed(0)
    actor = Actor(log_std_init=math.log(0.5))
    obs = torch.randn(5, 2)
    a = torch.randn(5, 1)
    mu = actor.mu(obs)
    expected = -0.5 * ((a - mu) / 0.5) ** 2 - math.log(0.5) - 0.5 * math.log(2 * math.pi)
    torch.testing.assert_close(actor.log_prob(obs, a), expected.sum(-1))
    torch.testing.assert_close(actor.entropy(obs), torch.full((5,), 0.5 + 0.5 * math.log(2 * math.pi) + math.log(0.5)))



def test_act_samples_by_default_from_the_generator_it_is_given():
    torch.manual_seed(0)
    actor = Actor()
    obs = torch.randn(6, 2)
    a, logp = actor.act(obs, generator=torch.Generator().manual_seed(3))
    torch.testing.assert_close(a, actor.sample(obs, torch.Generator().manual_seed(3)), rtol=0, atol=0)
    torch.testing.assert_close(logp, actor.log_prob(obs, a))
    assert not a.requires_grad and not logp.requires_grad  # the rollout keeps no graph


def test_the_deterministic_action_is_the_mean_clipped_to_the_action_space():
    torch.manual_seed(0)
    actor = Actor()
    obs = torch.randn(6, 2)
    with torch.no_grad():
        actor.mu[-1].bias.fill_(0.0)
        actor.mu[-1].weight.zero_()
        actor.mu[-1].bias += torch.tensor([3.0])  # mu = 3 everywhere: far outside [-1, 1]
    a, logp = actor.act(obs, deterministic=True)
    assert torch.equal(a, torch.ones(6, 1))
    torch.testing.assert_close(logp, actor.log_prob(obs, a))  # the log-prob of the clipped action
    with torch.no_grad():
        actor.mu[-1].bias.fill_(-0.3)  # inside: mu itself
    a, _ = actor.act(obs, deterministic=True)
    torch.testing.assert_close(a, torch.full((6, 1), -0.3))
    with torch.no_grad():
        actor.mu[-1].bias.fill_(-7.0)
    assert torch.equal(actor.act(obs, deterministic=True)[0], -torch.ones(6, 1))


def test_network_shapes_match_table_2_and_init_is_orthogonal():
    actor, critic = Actor(), Critic()
    assert [m.out_features for m in actor.mu if isinstance(m, torch.nn.Linear)] == [128, 128, 1]
    assert [m.out_features for m in critic.v if isinstance(m, torch.nn.Linear)] == [128, 64, 1]
    assert sum(isinstance(m, torch.nn.Tanh) for m in actor.mu) == 2
    w = critic.v[2].weight  # 64 x 128: orthonormal rows scaled by sqrt(2)
    torch.testing.assert_close(w @ w.T, 2.0 * torch.eye(64), atol=1e-5, rtol=0)
    assert critic(torch.zeros(7, 2)).shape == (7,)


def test_without_ortho_init_every_layer_keeps_pytorchs_default_init():
    from wsr_ppo.algos.networks import mlp

    torch.manual_seed(0)
    nets = [mlp([2, 8, 8, 1], out_gain=0.5, ortho=False), Actor(ortho_init=False).mu, Critic(ortho_init=False).v]
    for net in nets:
        for layer in (m for m in net if isinstance(m, torch.nn.Linear)):
            bound = 1.0 / layer.in_features**0.5  # nn.Linear's U(-1/sqrt(fan_in), 1/sqrt(fan_in))
            assert layer.bias.abs().max() > 0.0 and layer.bias.abs().max() <= bound  # not zeroed
            assert layer.weight.abs().max() <= bound
    w = nets[1][2].weight  # 128 x 128, as orthogonal init would give it: W W^T = 2 I. Not here
    assert not torch.allclose(w @ w.T, 2.0 * torch.eye(128), atol=0.1)


def test_mlp_of_any_depth_and_the_output_gains_of_table_2():
    from wsr_ppo.algos.networks import mlp

    net = mlp([2, 8, 16, 4, 1], out_gain=0.5)
    assert [(m.in_features, m.out_features) for m in net if isinstance(m, torch.nn.Linear)] == [(2, 8), (8, 16), (16, 4), (4, 1)]
    # orthogonal init: a 1-row output layer has norm equal to its gain
    torch.testing.assert_close(net[-1].weight.norm(), torch.tensor(0.5))
    actor, critic = Actor(), Critic()
    torch.testing.assert_close(actor.mu[-1].weight.norm(), torch.tensor(0.01))
    torch.testing.assert_close(critic.v[-1].weight.norm(), torch.tensor(1.0))


def test_networks_take_a_single_observation():
    torch.manual_seed(0)
    actor, critic = Actor(), Critic()
    obs, act = torch.tensor([0.4, -0.2]), torch.tensor([0.1])
    assert critic(obs).shape == () and actor.log_prob(obs, act).shape == () and actor.entropy(obs).shape == ()
    torch.testing.assert_close(critic(obs), critic(obs[None])[0])
    torch.testing.assert_close(actor.log_prob(obs, act), actor.log_prob(obs[None], act[None])[0])


def test_unbiased_normalisation_divides_from_two_samples_on_and_centres_a_single_one():
    torch.testing.assert_close(normalize(torch.tensor([1.0, 3.0]), unbiased=True), torch.tensor([-1.0, 1.0]) / 2.0**0.5)  # std_{n-1} = sqrt(2)
    assert torch.equal(normalize(torch.tensor([4.0]), unbiased=True), torch.tensor([0.0]))  # n = 1: std_{n-1} would be nan


def test_clip_fraction_counts_only_ratios_strictly_outside_the_band():
    assert clip_fraction(torch.tensor([1.5, 0.5, 1.0, 2.0, 0.25]), 0.5).item() == pytest.approx(0.4)  # |r - 1| = 0.5 is inside


def test_normalize_adds_eps_to_the_std():
    # std 5e-9 against eps 1e-8: (A - mean) / (5e-9 + 1e-8) = +-1/3
    adv = torch.tensor([0.0, 1e-8], dtype=torch.float64)
    torch.testing.assert_close(normalize(adv), torch.tensor([-1 / 3, 1 / 3], dtype=torch.float64))


def test_clipped_value_loss_clips_both_ways():
    # V_old 2, V 1: the change -1 is clipped to -0.5 (V_clip 1.5); target 0: max(1, 2.25) = 2.25
    assert float(value_loss(torch.tensor([1.0]), torch.tensor([0.0]), torch.tensor([2.0]), 0.5)) == pytest.approx(2.25)
    # V_old 2, V 3: +1 clipped to +0.5 (2.5); target 5: max(4, 6.25) = 6.25
    assert float(value_loss(torch.tensor([3.0]), torch.tensor([5.0]), torch.tensor([2.0]), 0.5)) == pytest.approx(6.25)
