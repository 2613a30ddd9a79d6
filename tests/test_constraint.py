"""The velocity envelope as a constraint (issue 19): the per-step cost of the env, its GAE, the
Lagrange multipliers against hand computation, the PPO-Lagrangian update, the capped stop point,
and that each switch changes only what it says."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from envs import ArrestingGearVectorEnv, load_preset
from envs.braking import CoastModel
from envs.reward import envelope_cost, velocity_limit
from wsr_ppo.algos.gae import gae
from wsr_ppo.algos.lagrange import Lagrange, PIDLagrange
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.ppo import Batch, PPOSettings, make_batch, update
from wsr_ppo.rollout.episodes import Rollout

ROOT = Path(__file__).resolve().parent.parent


# ---------------------------------------------------------------------------- the cost signal
def test_envelope_cost_is_the_excess_over_the_envelope_in_cost_units():
    p = load_preset("towing").reward
    x = np.array([2.0, 2.0, 0.05, 0.05, 0.0005, -0.3])
    v = np.array([-0.045, -0.0535, -0.02, -0.03, 0.007, 0.0551])
    # v_limit = clip(sqrt(2 * 0.01 * |x|), 0.006, 0.05): 0.05, 0.05, sqrt(0.001), same, 0.006, 0.05
    lim = np.array([0.05, 0.05, math.sqrt(0.001), math.sqrt(0.001), 0.006, 0.05])
    np.testing.assert_allclose(velocity_limit(x, p), lim)
    want = np.maximum(0.0, np.abs(v) - lim) / 0.001  # mm/s
    np.testing.assert_allclose(envelope_cost(x, v, p), want)
    assert envelope_cost(x, v, p)[0] == 0.0 and envelope_cost(x, v, p)[1] == pytest.approx(3.5)
    q = load_preset("towing", **{"reward.cost_margin": 0.005, "reward.cost_unit": 0.01}).reward
    np.testing.assert_allclose(envelope_cost(x, v, q), np.maximum(0.0, np.abs(v) - lim + 0.005) / 0.01)


def test_the_env_reports_the_cost_of_the_state_each_step_reached():
    p = load_preset("towing")
    env = ArrestingGearVectorEnv(3, p)
    env.reset(seed=0, options={"state": {"x": np.array([2.0, 1.0, 0.5]), "v": np.array([-0.06, -0.03, -0.052])}})
    for _ in range(3):
        _, _, _, _, info = env.step(np.array([[-1.0], [0.0], [-1.0]]))
        np.testing.assert_array_equal(info["cost"], envelope_cost(info["x"], info["v"], p.reward))
    assert info["cost"][0] > 0 and info["cost"][1] == 0.0


def test_the_collector_carries_the_per_step_cost_and_the_episode_cost():
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.episodes import Collector

    p = load_preset("towing", **{"episode.max_steps": 40, "episode.v0": -0.055})
    backend = make_backend(p, 2, 0, 5.0, 30.0)
    torch.manual_seed(0)
    ro = Collector(backend, 40).collect(Actor(), 3, torch.Generator().manual_seed(0))
    # the same actions stepped by hand give the same costs
    env = ArrestingGearVectorEnv(2, p, autoreset_mode="disabled")
    env.reset(seed=3)
    costs = []
    for t in range(ro.actions.shape[0]):
        costs.append(env.step(ro.actions[t].numpy().astype(np.float64))[4]["cost"])
    np.testing.assert_allclose(ro.costs.numpy(), np.array(costs, dtype=np.float32))
    np.testing.assert_allclose(ro.cost_returns, np.array(costs).sum(0))
    assert ro.cost_returns.min() > 0  # starting above the envelope costs from the first step
    backend.close()


# ---------------------------------------------------------------------------- the multipliers
def _adam_steps(grads, lr, lam0=0.0, b1=0.9, b2=0.999, eps=1e-8, lo=0.0):
    lam, m, v = lam0, 0.0, 0.0
    out = []
    for t, g in enumerate(grads, 1):
        m = b1 * m + (1 - b1) * g
        v = b2 * v + (1 - b2) * g * g
        lam = lam - lr * (m / (1 - b1**t)) / (math.sqrt(v / (1 - b2**t)) + eps)
        lam = max(lo, lam)
        out.append(lam)
    return out


def test_lagrange_multiplier_follows_adam_ascent_on_the_cost_error_and_is_clamped_at_zero():
    lag = Lagrange(cost_limit=1.0, lambda_init=0.0, lambda_lr=0.05)
    costs = [5.0, 3.0] + [0.0] * 40
    got = [lag.update(j) for j in costs]
    # d/d lambda of -lambda (J - d) is -(J - d); Adam descends it (ascent on lambda), then clamp at 0
    want = _adam_steps([-(j - 1.0) for j in costs], 0.05)
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-9)
    assert got[0] == pytest.approx(0.05, rel=1e-6)  # Adam's first step is lr in the sign of the error
    assert got[-1] == 0.0 and min(want) == 0.0  # the clamp bound: the unclamped ascent would go negative
    # compliant from the start: lambda stays at 0
    lag0 = Lagrange(cost_limit=1.0, lambda_lr=0.05)
    assert [lag0.update(0.5) for _ in range(3)] == [0.0, 0.0, 0.0]
    # lambda_max caps it
    capped = Lagrange(cost_limit=0.0, lambda_init=0.9, lambda_lr=0.5, lambda_max=1.0)
    assert capped.update(10.0) == 1.0


def test_pid_lagrange_against_hand_computation():
    pid = PIDLagrange(cost_limit=2.0, lambda_init=0.0, kp=0.5, ki=0.1, kd=0.2, d_delay=2, delta_p_ema_alpha=0.5, delta_d_ema_alpha=0.5)
    costs = [10.0, 6.0, 2.0, 0.0]
    I, dp, cd, hist, want = 0.0, 0.0, 0.0, [0.0], []
    for j in costs:
        delta = j - 2.0
        I = max(0.0, I + 0.1 * delta)
        dp = 0.5 * dp + 0.5 * delta
        cd = 0.5 * cd + 0.5 * j
        deriv = max(0.0, cd - hist[0])
        want.append(max(0.0, 0.5 * dp + I + 0.2 * deriv))
        hist = (hist + [cd])[-2:]
    got = [pid.update(j) for j in costs]
    np.testing.assert_allclose(got, want)
    # by hand, step 1: delta 8 -> I 0.8, EMA(delta) 4, EMA(J) 5, derivative 5 - 0 -> 0.5*4 + 0.8 + 0.2*5 = 3.8
    assert got[0] == pytest.approx(3.8)


def test_pid_lagrange_clamps_output_and_integral_at_zero_and_at_lambda_max():
    pid = PIDLagrange(cost_limit=1.0, kp=0.0, ki=1.0, kd=0.0, lambda_max=2.0)
    assert pid.update(101.0) == 2.0 and pid.integral == 2.0  # anti-windup: not 100
    assert pid.update(0.0) == pytest.approx(1.0)  # unwinds at once
    assert pid.update(0.0) == 0.0 and pid.update(0.0) == 0.0 and pid.integral == 0.0


@pytest.mark.parametrize("cls,kw", [(Lagrange, {"lambda_lr": 0.1}), (PIDLagrange, {"kp": 0.3, "ki": 0.05, "kd": 0.1, "d_delay": 3})])
def test_multiplier_state_round_trips(cls, kw):
    a = cls(cost_limit=1.0, **kw)
    for j in (4.0, 2.0, 0.5):
        a.update(j)
    b = cls(cost_limit=1.0, **kw)
    b.load_state_dict(copy.deepcopy(a.state_dict()))
    assert [a.update(j) for j in (3.0, 0.0, 0.0)] == [b.update(j) for j in (3.0, 0.0, 0.0)]


# ---------------------------------------------------------------------------- the cost GAE and the update
class _Zero(torch.nn.Module):
    def forward(self, obs):
        return torch.zeros(obs.shape[0])


def test_cost_advantages_are_the_gae_of_the_costs():
    T, B = 5, 2
    torch.manual_seed(0)
    obs = torch.randn(T + 1, B, 2)
    costs = torch.tensor([[0.0, 1.0], [2.0, 0.0], [0.0, 3.0], [1.0, 0.0], [4.0, 0.0]])
    term = torch.zeros(T, B, dtype=torch.bool)
    trunc = torch.zeros(T, B, dtype=torch.bool)
    term[2, 1] = True  # env 1 ends at step 2; env 0 is truncated at the end
    trunc[4, 0] = True
    valid = torch.ones(T, B, dtype=torch.bool)
    valid[3:, 1] = False
    costs[3:, 1] = 0.0
    ro = Rollout(obs=obs, actions=torch.randn(T, B, 1), rewards=torch.randn(T, B), terminated=term, truncated=trunc, valid=valid, costs=costs)
    s = PPOSettings(gamma=0.9, gae_lambda=0.5)
    b = make_batch(ro, Actor(), Critic(), s, cost_critic=_Zero())
    # V_c = 0: A_c[t] = sum_k (gamma lambda)^k c[t+k] within the episode
    gl = 0.45
    env0 = [sum(gl**k * float(costs[t + k, 0]) for k in range(T - t)) for t in range(T)]
    env1 = [sum(gl**k * float(costs[t + k, 1]) for k in range(3 - t)) for t in range(3)]
    want = torch.tensor([env0[0], env1[0], env0[1], env1[1], env0[2], env1[2], env0[3], env0[4]])
    torch.testing.assert_close(b.cost_advantages, want)
    torch.testing.assert_close(b.cost_returns, want)  # + V_c = 0
    adv, _ = gae(costs, torch.zeros(T, B), torch.zeros(T, B), term, trunc, 0.9, 0.5)
    torch.testing.assert_close(b.cost_advantages, adv[valid])
    # algo.constraint.cost_gamma: the costs' own discount, the reward's untouched
    critic = Critic()
    b98, b99 = (make_batch(ro, Actor(), critic, s, cost_critic=_Zero(), cost_gamma=g) for g in (None, 0.99))
    gl = 0.99 * 0.5
    env0 = [sum(gl**k * float(costs[t + k, 0]) for k in range(T - t)) for t in range(T)]
    env1 = [sum(gl**k * float(costs[t + k, 1]) for k in range(3 - t)) for t in range(3)]
    want = torch.tensor([env0[0], env1[0], env0[1], env1[1], env0[2], env1[2], env0[3], env0[4]])
    torch.testing.assert_close(b99.cost_advantages, want)
    torch.testing.assert_close(b99.advantages, b98.advantages, rtol=0, atol=0)
    torch.testing.assert_close(make_batch(ro, Actor(), Critic(), s, cost_critic=_Zero(), cost_gamma=0.9).cost_advantages, b.cost_advantages, rtol=0, atol=0)
    ro.costs = None  # an env that reports no cost, under a constrained algo
    with pytest.raises(ValueError, match=r"^algo\.constraint: the rollout has no per-step cost \(the env reports no info\['cost'\]\)$"):
        make_batch(ro, Actor(), Critic(), s, cost_critic=_Zero())


def _batch_with_costs(n=24, seed=0):
    torch.manual_seed(seed)
    actor, critic, cost_critic = Actor(), Critic(), Critic()
    obs, act = torch.randn(n, 2), torch.randn(n, 1)
    with torch.no_grad():
        b = Batch(obs=obs, actions=act, logp=actor.log_prob(obs, act), advantages=torch.randn(n), returns=torch.randn(n) * 5,
                  values=critic(obs), cost_advantages=torch.rand(n) * 3, cost_returns=torch.rand(n) * 10, cost_values=cost_critic(obs))
    return actor, critic, cost_critic, b


def _opts(*nets):
    return [torch.optim.Adam(n.parameters(), lr=1e-3) for n in nets]


def test_with_lambda_zero_the_constrained_update_moves_actor_and_critic_exactly_as_the_unconstrained_one():
    actor, critic, cc, b = _batch_with_costs()
    a2, c2 = copy.deepcopy(actor), copy.deepcopy(critic)
    s = PPOSettings(update_epochs=2, num_minibatches=3)
    o = _opts(actor, critic, cc)
    out = update(actor, critic, o[0], o[1], b, s, torch.Generator().manual_seed(1), cost=(cc, o[2], 0.0))
    ref = update(a2, c2, *_opts(a2, c2), b, s, torch.Generator().manual_seed(1))
    for x, y in zip(list(actor.parameters()) + list(critic.parameters()), list(a2.parameters()) + list(c2.parameters())):
        assert torch.equal(x, y)
    assert out["losses/policy_loss"] == ref["losses/policy_loss"]
    assert out["losses/cost_value_loss"] > 0


def test_the_logged_cost_critic_statistics_by_hand():
    from wsr_ppo.algos.losses import explained_variance, value_loss

    actor, critic, cc, b = _batch_with_costs()
    s = PPOSettings(update_epochs=2, num_minibatches=1, clip_value=0.3)
    losses, real = [], value_loss
    import wsr_ppo.algos.ppo as ppo

    ppo.value_loss = lambda *a, **k: (lambda v: (losses.append(v.item()), v)[1])(real(*a, **k))
    try:
        o = _opts(actor, critic, cc)
        out = update(actor, critic, o[0], o[1], b, s, torch.Generator().manual_seed(1), cost=(cc, o[2], 0.5))
    finally:
        ppo.value_loss = real
    # per minibatch: the value loss, then the cost value loss; two epochs of one minibatch
    assert out["losses/value_loss"] == pytest.approx((losses[0] + losses[2]) / 2, rel=1e-6)
    assert out["losses/cost_value_loss"] == pytest.approx((losses[1] + losses[3]) / 2, rel=1e-12)
    assert out["losses/cost_explained_variance"] == float(explained_variance(b.cost_values, b.cost_returns))


def test_standardized_cost_advantages_are_divided_by_their_std_and_the_reward_side_is_untouched():
    actor, critic, cc, b = _batch_with_costs()
    b.cost_advantages = b.cost_advantages * 40.0  # a long cost horizon: a wide spread in cost units
    lam = 1.5
    s = PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None)
    runs = {}
    for std in (False, True):
        a, c, k = copy.deepcopy(actor), copy.deepcopy(critic), copy.deepcopy(cc)
        o = _opts(a, c, k)
        update(a, c, o[0], o[1], b, s, torch.Generator().manual_seed(0), cost=(k, o[2], lam), standardize_cost_advantages=std)
        runs[std] = (a, c, k)
    # by hand: (norm A_r - lambda (A_c - mean) / std(A_c)) / (1 + lambda), population std as the reward's
    ac = b.cost_advantages
    ac_std = (ac - ac.mean()) / (torch.sqrt(((ac - ac.mean()) ** 2).mean()) + 1e-8)
    ar = (b.advantages - b.advantages.mean()) / (b.advantages.std(unbiased=False) + 1e-8)
    adv = (ar - lam * ac_std) / (1.0 + lam)
    a2, c2 = copy.deepcopy(actor), copy.deepcopy(critic)
    b2 = Batch(obs=b.obs, actions=b.actions, logp=b.logp, advantages=adv, returns=b.returns, values=b.values)
    update(a2, c2, *_opts(a2, c2), b2, PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None, normalize_advantages=False),
           torch.Generator().manual_seed(0))
    for x, y in zip(runs[True][0].parameters(), a2.parameters()):
        torch.testing.assert_close(x, y, rtol=0, atol=1e-7)
    # the switch moves the actor only: both critics take the same steps either way
    assert any(not torch.equal(x, y) for x, y in zip(runs[True][0].parameters(), runs[False][0].parameters()))
    for i in (1, 2):
        for x, y in zip(runs[True][i].parameters(), runs[False][i].parameters()):
            assert torch.equal(x, y)


def test_standardized_cost_advantages_take_the_std_the_reward_side_takes():
    """adv_norm_std: unbiased divides both advantages by the n - 1 std (SB3's), not only the reward's."""
    actor, critic, cc, b = _batch_with_costs(n=6)  # few samples: n - 1 and n differ by 20%
    lam = 0.7
    s = PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None, adv_norm_std="unbiased")
    a, c, k = copy.deepcopy(actor), copy.deepcopy(critic), copy.deepcopy(cc)
    o = _opts(a, c, k)
    update(a, c, o[0], o[1], b, s, torch.Generator().manual_seed(0), cost=(k, o[2], lam), standardize_cost_advantages=True)
    ac, ar = b.cost_advantages, b.advantages
    adv = ((ar - ar.mean()) / (ar.std(unbiased=True) + 1e-8) - lam * (ac - ac.mean()) / (ac.std(unbiased=True) + 1e-8)) / (1.0 + lam)
    a2, c2 = copy.deepcopy(actor), copy.deepcopy(critic)
    b2 = Batch(obs=b.obs, actions=b.actions, logp=b.logp, advantages=adv, returns=b.returns, values=b.values)
    update(a2, c2, *_opts(a2, c2), b2, PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None, normalize_advantages=False),
           torch.Generator().manual_seed(0))
    for x, y in zip(a.parameters(), a2.parameters()):
        torch.testing.assert_close(x, y, rtol=0, atol=1e-7)


def test_start_update_has_the_defaults_of_update():
    """The trainer calls start_update (the critics may finish later); its defaults are update's: errors
    located "at update", the cost advantages centred, not standardised."""
    from wsr_ppo.algos.ppo import start_update

    actor, critic, cc, b = _batch_with_costs()
    s = PPOSettings(update_epochs=1, num_minibatches=1, max_grad_norm=None)
    runs = []
    for go in (lambda *a, **k: start_update(*a, **k)(), lambda *a, **k: update(*a, standardize_cost_advantages=False, **k)):
        a, c, k = copy.deepcopy(actor), copy.deepcopy(critic), copy.deepcopy(cc)
        o = _opts(a, c, k)
        go(a, c, o[0], o[1], b, s, torch.Generator().manual_seed(0), cost=(k, o[2], 1.5))
        runs.append(a)
    assert all(torch.equal(x, y) for x, y in zip(runs[0].parameters(), runs[1].parameters()))
    b.returns[0] = math.nan
    a, c = copy.deepcopy(actor), copy.deepcopy(critic)
    with pytest.raises(FloatingPointError, match=r"^non-finite value loss = nan at update, epoch 0, minibatch 0;"):
        start_update(a, c, *_opts(a, c), b, s, torch.Generator().manual_seed(0))()


def test_the_cost_advantages_are_centred_by_default_and_saved_runs_read_as_centred():
    from wsr_ppo.run.config import settings, with_later_keys

    assert _compose("experiment=docking", "algo=safe_docking")["algo"]["constraint"]["cost_advantages"] == "center"  # OmniSafe's
    assert _compose("experiment=safe_docking")["algo"]["constraint"]["cost_advantages"] == "standardize"  # round 9's choice
    old = _compose("experiment=safe_docking")
    del old["algo"]["constraint"]["cost_advantages"]  # a run saved before the switch existed
    assert with_later_keys(old)["algo"]["constraint"]["cost_advantages"] == "center"
    assert settings(_compose("experiment=safe_docking", "algo.constraint.cost_advantages=standardize")).algo["constraint"]["cost_advantages"] == "standardize"


def test_joint_clipping_clips_the_cost_critic_on_its_own():
    from wsr_ppo.algos.ppo import _clip

    nets = [torch.nn.Linear(3, 2) for _ in range(3)]
    for k, net in enumerate(nets):
        for p in net.parameters():
            p.grad = torch.full_like(p, 10.0 * (k + 1))
    _clip(nets, PPOSettings(max_grad_norm=0.5, grad_clip="joint"))
    norm = lambda *ns: torch.sqrt(sum((p.grad**2).sum() for n in ns for p in n.parameters()))  # noqa: E731
    assert norm(nets[0], nets[1]).item() == pytest.approx(0.5, rel=1e-5)  # actor and critic: one norm
    assert norm(nets[2]).item() == pytest.approx(0.5, rel=1e-5)  # the cost critic alone


def test_the_actor_sees_the_penalised_advantage_and_the_cost_critic_learns_the_cost_targets():
    actor, critic, cc, b = _batch_with_costs()
    a2, c2, cc0 = copy.deepcopy(actor), copy.deepcopy(critic), copy.deepcopy(cc)
    lam = 2.5
    s = PPOSettings(update_epochs=1, num_minibatches=1, normalize_advantages=False, max_grad_norm=None)
    o = _opts(actor, critic, cc)
    update(actor, critic, o[0], o[1], b, s, torch.Generator().manual_seed(0), cost=(cc, o[2], lam))
    # by hand: (A_r - lambda (A_c - mean A_c)) / (1 + lambda), the unconstrained update on that advantage
    adv = (b.advantages - lam * (b.cost_advantages - b.cost_advantages.mean())) / (1.0 + lam)
    b2 = Batch(obs=b.obs, actions=b.actions, logp=b.logp, advantages=adv, returns=b.returns, values=b.values)
    update(a2, c2, *_opts(a2, c2), b2, s, torch.Generator().manual_seed(0))
    for x, y in zip(actor.parameters(), a2.parameters()):
        torch.testing.assert_close(x, y, rtol=0, atol=1e-7)
    # the cost critic took one Adam step on the squared error to the cost targets
    opt = torch.optim.Adam(cc0.parameters(), lr=1e-3)
    ((cc0(b.obs) - b.cost_returns) ** 2).mean().backward()
    opt.step()
    for x, y in zip(cc.parameters(), cc0.parameters()):
        torch.testing.assert_close(x, y, rtol=0, atol=1e-7)


# ---------------------------------------------------------------------------- the capped stop point
def test_capped_stop_point_reads_the_speed_capped_at_the_envelope():
    p = load_preset("towing")
    coast = CoastModel.nominal(p)
    x, v = np.array([2.0, 2.0, 0.1]), np.array([-0.04, -0.057, -0.05])
    lim = velocity_limit(x, p.reward)
    np.testing.assert_array_equal(coast.stop_point(x, v, lim)[0], coast.stop_point(x, v)[0])  # inside: unchanged
    assert coast.stop_point(x, v, lim)[1] == coast.stop_point(x[1:2], np.array([-0.05]))[0]  # 0.057 reads as 0.05
    assert coast.stop_point(x, v, lim)[2] == coast.stop_point(x[2:], -lim[2:])[0]  # near the dock the envelope is lower


def test_stop_speed_cap_changes_the_reward_only_where_the_speed_is_above_the_envelope():
    base = load_preset("towing", **{"reward.penalty_position": "stop_point", "reward.pbrs_position": "stop_point"})
    capped = base.replace(**{"reward.stop_speed_cap": "envelope"})
    x0, v_in, v_out = np.array([2.0, 1.5, 1.0]), np.array([-0.03, -0.045, -0.02]), np.array([-0.06, -0.058, -0.07])
    results = {}
    for name, p in (("base", base), ("capped", capped)):
        for what, v0 in (("in", v_in), ("out", v_out)):
            env = ArrestingGearVectorEnv(3, p)
            obs0, _ = env.reset(seed=0, options={"state": {"x": x0, "v": v0}})
            obs, rew, term, trunc, info = env.step(np.zeros((3, 1)))
            results[name, what] = (obs0, obs, rew, info["cost"])
    for i in (0, 1, 3):  # observations and costs never change; inside the envelope neither does the reward
        np.testing.assert_array_equal(results["base", "in"][i], results["capped", "in"][i])
        np.testing.assert_array_equal(results["base", "out"][i], results["capped", "out"][i])
    np.testing.assert_array_equal(results["base", "in"][2], results["capped", "in"][2])
    assert (results["capped", "out"][2] != results["base", "out"][2]).all()
    # above the envelope the reward's stop point is that of the envelope speed: more speed buys nothing
    env = ArrestingGearVectorEnv(3, capped)
    xs, vs = np.full(3, 1.5), np.array([-0.051, -0.06, -0.09])
    np.testing.assert_array_equal(env._stop_point(xs, vs), CoastModel.nominal(capped).stop_point(xs, np.full(3, -0.05)))



def test_stop_aim_moves_only_the_stop_point_reading_by_the_aim():
    """The reward's stop point is read from the aim point: x_s - stop_aim; observations, costs and
    the envelope term do not change, and a state that would rest exactly at the aim pays no k1."""
    base = load_preset("towing", **{"reward.penalty_position": "stop_point", "reward.pbrs_position": "stop_point",
                                    "reward.k_overshoot": 20.0})
    aimed = base.replace(**{"reward.stop_aim": 0.05})
    x0, v0 = np.array([2.0, 1.0, 0.3]), np.array([-0.03, -0.02, -0.01])
    out = {}
    for name, p in (("base", base), ("aimed", aimed)):
        env = ArrestingGearVectorEnv(3, p)
        obs0, _ = env.reset(seed=0, options={"state": {"x": x0, "v": v0}})
        out[name] = (obs0, *env.step(np.zeros((3, 1))), env)
    for i in (0, 1):  # observations before and after
        np.testing.assert_array_equal(out["base"][i], out["aimed"][i])
    np.testing.assert_array_equal(out["base"][5]["cost"], out["aimed"][5]["cost"])
    xs, vs = np.array([0.5, 0.2]), np.array([-0.01, -0.004])
    np.testing.assert_allclose(out["aimed"][6]._stop_point(xs, vs), out["base"][6]._stop_point(xs, vs) - 0.05, rtol=0, atol=1e-15)
    # by hand: the aimed reading shifts the k1 penalty and the potential by the aim
    from envs.reward import base_penalty, potential

    r = aimed.reward
    x_s = CoastModel.nominal(aimed).stop_point(out["aimed"][6].x, out["aimed"][6].v)
    phi0 = potential(CoastModel.nominal(aimed).stop_point(x0, v0) - 0.05, r)
    want = base_penalty(out["aimed"][6].x, out["aimed"][6].v, r, x_s - 0.05) + r.gamma * potential(x_s - 0.05, r) - phi0
    np.testing.assert_allclose(out["aimed"][2], want, rtol=1e-12)
    assert (out["aimed"][2] != out["base"][2]).all()
    # a state inside the envelope whose stop point is the aim pays no position penalty; 1 cm past it pays k1 + k_overshoot
    assert base_penalty(0.2, -0.01, r, 0.05 - 0.05) == 0.0
    assert base_penalty(0.2, -0.01, r, 0.04 - 0.05) == pytest.approx(-(5.0 + 20.0) * 0.01)


# ---------------------------------------------------------------------------- configs
#: experiment=safe_docking from the third round to the eighth (policies/safe_docking_round3_seed0-4)
ROUND3 = ("experiment=safe_docking", "algo.constraint.cost_advantages=center", "algo.constraint.cost_gamma=null")


def _compose(*overrides):
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    import wsr_ppo.run.cli  # noqa: F401 - the resolvers conf/config.yaml uses

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        c = OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=False)
    c.pop("hydra", None)
    return c



def test_the_safe_ladder_reaches_experiment_safe_docking_from_docking_and_its_branches_say_what_they_add():
    from omegaconf import OmegaConf

    ladder = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe.yaml"))
    rungs = {r["name"]: r for r in ladder["rungs"]}
    names = list(rungs)
    assert ladder["rungs"][0]["overrides"] == ["experiment=docking"]
    assert names[2:] == ["envelope_constraint", "sensors", "cost_margin", "feasible_plants", "feasible_margin"]
    upto = [o for r in ladder["rungs"][: names.index("envelope_constraint") + 1] for o in r["overrides"]]
    first = (*ROUND3, "env.scenario.feasible=all", "env.scenario.x0_range=0.0", "env.scenario.v0_range=0.0")  # before 2026-12-16
    assert _compose(*upto) == _compose(*first)
    assert _compose(*upto, *rungs["sensors"]["overrides"]) == _compose(*first, "scenario=field")
    # the branches from envelope_constraint (their base), without the sensors
    assert rungs["cost_margin"]["base"] == "envelope_constraint" and rungs["feasible_plants"]["base"] == "envelope_constraint"
    assert _compose(*upto, *rungs["cost_margin"]["overrides"]) == _compose(*first, "env.reward.cost_margin=0.004")
    feasible = [*upto, *rungs["feasible_plants"]["overrides"]]
    second = (*ROUND3, "env.scenario.x0_range=0.0", "env.scenario.v0_range=0.0")  # 2026-12-16 to 17
    assert _compose(*feasible) == _compose(*second)  # the second round's chosen rung
    assert rungs["feasible_margin"]["base"] == "feasible_plants"
    assert _compose(*feasible, *rungs["feasible_margin"]["overrides"]) == _compose(*second, "env.reward.cost_margin=0.004")
    # the third round (its own file) starts from that rung, and its chosen rung is the experiment
    third = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round3.yaml"))
    r3 = {r["name"]: r for r in third["rungs"]}
    assert list(r3) == ["feasible_plants", "initial_spread"]
    assert _compose(*r3["feasible_plants"]["overrides"]) == _compose(*feasible)  # the same runs (outputs/ladder_safe)
    assert _compose(*r3["feasible_plants"]["overrides"], *r3["initial_spread"]["overrides"]) == _compose(*ROUND3)
    assert third["export"] == {"initial_spread": "safe_docking"} and "feasible_plants" not in ladder["export"]
    # judged on its own held-out seed (committed alone before the round), chosen on the same validation seed
    first_round = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder.yaml"))["heldout"]["seed"]
    assert third["robustness"]["seed"] == "${heldout_round3.seed}" and ladder["heldout_round3"]["seed"] not in (first_round, ladder["validation"]["seed"])
    assert third["validation"]["seed"] == ladder["validation"]["seed"]
    # the fourth round: initial_spread as committed (the same runs), probes that add only the response
    # inputs, on a held-out seed of its own
    fourth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round4.yaml"))
    assert [r["name"] for r in fourth["rungs"]] == ["initial_spread"] and "export" not in fourth
    assert _compose(*fourth["rungs"][0]["overrides"]) == _compose(*ROUND3)
    for probe in fourth["probes"]:
        extra = [o for o in probe["overrides"] if o not in fourth["rungs"][0]["overrides"]]
        assert probe["overrides"][: len(fourth["rungs"][0]["overrides"])] == fourth["rungs"][0]["overrides"]
        assert extra and all(o.startswith("algo.history") for o in extra), probe["name"]
    assert fourth["robustness"]["seed"] == "${heldout_round4.seed}"
    assert ladder["heldout_round4"]["seed"] not in (first_round, ladder["heldout_round3"]["seed"], ladder["validation"]["seed"])
    assert fourth["validation"]["seed"] == ladder["validation"]["seed"]
    # the fifth round: the same rung and runs, probes that add only the history's load-cell inputs, on a
    # held-out seed of its own
    fifth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round5.yaml"))
    assert fifth["rungs"][0]["overrides"] == fourth["rungs"][0]["overrides"] and "export" not in fifth
    for probe in fifth["probes"]:
        extra = [o for o in probe["overrides"] if o not in fifth["rungs"][0]["overrides"]]
        assert probe["overrides"][: len(fifth["rungs"][0]["overrides"])] == fifth["rungs"][0]["overrides"]
        assert "algo.history_pull=true" in extra and all(o.startswith("algo.history") for o in extra), probe["name"]
    assert fifth["robustness"]["seed"] == "${heldout_round5.seed}" and fifth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round5"]["seed"] not in (first_round, ladder["heldout_round3"]["seed"], ladder["heldout_round4"]["seed"], ladder["validation"]["seed"])
    # the sixth round: the committed policies as its rung, probes that add only the load cell's inputs (and
    # one the multiplier's start) to initial_spread, on a held-out seed of its own
    sixth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round6.yaml"))
    assert [(r["name"], r["policies"]) for r in sixth["rungs"]] == [("safe_docking", "safe_docking_round3_seed{seed}")] and "export" not in sixth
    assert _compose(*sixth["rungs"][0]["overrides"]) == _compose(*ROUND3)
    for probe in sixth["probes"]:
        extra = [o for o in probe["overrides"] if o not in fifth["rungs"][0]["overrides"]]
        assert probe["overrides"][: len(fifth["rungs"][0]["overrides"])] == fifth["rungs"][0]["overrides"]
        assert "algo.history_pull=true" in extra and all(o.startswith(("algo.history", "algo.constraint.lambda_init", "algo.features=stop_point_drift")) for o in extra), probe["name"]
    assert sixth["robustness"]["seed"] == "${heldout_round6.seed}" and sixth["validation"]["seed"] == ladder["validation"]["seed"]
    earlier = (first_round, *(ladder[f"heldout_round{k}"]["seed"] for k in (3, 4, 5)), ladder["validation"]["seed"])
    assert ladder["heldout_round6"]["seed"] not in earlier
    # the seventh round: the committed policies as its rung, probes from initial_spread with the load cell's
    # drift input of round 6's probe_drift_scaled_40, started from the cloned load-cell tracker (algo.pretrain)
    seventh = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round7.yaml"))
    assert seventh["rungs"] == sixth["rungs"] and "export" not in seventh
    drift = next(p["overrides"] for p in sixth["probes"] if p["name"] == "probe_drift_scaled_40")
    for probe in seventh["probes"]:
        cloned = "algo=safe_docking_cloned" in probe["overrides"]
        swapped = [o.replace("algo=safe_docking_cloned", "algo=safe_docking") for o in probe["overrides"]]
        extra = [o for o in swapped if o not in drift]
        assert all(o.startswith(("total_episodes=", "algo.log_std_init", "algo.constraint.")) for o in extra), (probe["name"], extra)
        assert sorted(set(drift) - set(swapped)) == (["total_episodes=4200"] if cloned else []), probe["name"]  # a clone's budget: 4200 less the teacher's
        assert cloned or extra == ["algo.constraint.cost_gamma=0.999"], probe["name"]
    assert seventh["robustness"]["seed"] == "${heldout_round7.seed}" and seventh["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round7"]["seed"] not in (*earlier, ladder["heldout_round6"]["seed"])
    # the eighth round: the committed policies as its rung, probes that change only the cost's discount of
    # round 6's probe_drift_scaled_40, on a held-out seed of its own
    eighth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round8.yaml"))
    assert eighth["rungs"][0] == sixth["rungs"][0] and "export" not in eighth
    # its rung: the committed policies' config plus what the chosen probe added (its seed-0 run is the probe's)
    chosen = next(p["overrides"] for p in eighth["probes"] if p["name"] == "probe_drift_scaled_40_cost_gamma_099")
    rung = eighth["rungs"][1]
    assert rung["base"] == "safe_docking" and rung["overrides"] == [o for o in chosen if o not in fifth["rungs"][0]["overrides"]]
    for probe in eighth["probes"]:
        extra = [o for o in probe["overrides"] if o not in drift]
        assert set(drift) <= set(probe["overrides"]) and len(extra) == 1 and extra[0].startswith("algo.constraint."), (probe["name"], extra)
    assert eighth["robustness"]["seed"] == "${heldout_round8.seed}" and eighth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round8"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in (6, 7)))
    # the ninth round: the committed policies as its rung, a probe on two seeds that adds to them only the
    # cost's standardised advantages and its discount, on a held-out seed of its own
    ninth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round9.yaml"))
    assert ninth["rungs"][0] == sixth["rungs"][0]
    for probe in ninth["probes"]:
        assert probe["seeds"] == [0, 1] and probe["overrides"][0] == "experiment=safe_docking"
        assert all(o.startswith("algo.constraint.") for o in probe["overrides"][1:]), probe["name"]
    # its chosen rung (its seeds 0 and 1 the probe's runs) is experiment=safe_docking since, exported as its policies
    rung = ninth["rungs"][1]
    assert rung["base"] == "safe_docking" and ninth["export"] == {rung["name"]: "safe_docking"}
    assert _compose(*ninth["rungs"][0]["overrides"], *rung["overrides"]) == _compose("experiment=safe_docking") == _compose(*ninth["probes"][0]["overrides"])
    assert ninth["robustness"]["seed"] == "${heldout_round9.seed}" and ninth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round9"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in (6, 7, 8)))
    # the tenth round: round 9's experiment=safe_docking as its rung, probes on two seeds that each take one
    # of round 9's two keys back out of it, on a held-out seed of its own
    tenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round10.yaml"))
    assert tenth["rungs"][0]["policies"] == "safe_docking_seed{seed}" and tenth["rungs"][0]["overrides"] == ["experiment=safe_docking"]
    nine = ninth["rungs"][1]["overrides"]  # round 9's two keys
    for probe in tenth["probes"]:
        assert probe["seeds"] == [0, 1] and probe["overrides"][0] == "experiment=safe_docking" and len(probe["overrides"]) == 2, probe["name"]
        # one key undone: the probe composes as round 3's setting with the other of round 9's keys
        kept = [o for o in nine if o.split("=")[0] != probe["overrides"][1].split("=")[0]]
        assert len(kept) == 1 and _compose(*probe["overrides"]) == _compose(*ninth["rungs"][0]["overrides"], *kept), probe["name"]
    assert tenth["robustness"]["seed"] == "${heldout_round10.seed}" and tenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round10"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in (6, 7, 8, 9)))
    # the eleventh round: the same rung, probes on two seeds that give round 9's experiment=safe_docking round 6's
    # load-cell drift input (its four algo.history keys), one of them with the cost's discount too
    eleventh = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round11.yaml"))
    assert eleventh["rungs"] == tenth["rungs"] and "export" not in eleventh
    history = [o for o in drift if o.startswith("algo.history")]
    assert len(history) == 4
    for probe in eleventh["probes"]:
        assert probe["seeds"] == [0, 1] and probe["overrides"][:5] == ["experiment=safe_docking", *history], probe["name"]
        assert all(o.startswith("algo.constraint.") for o in probe["overrides"][5:]), probe["name"]
    assert eleventh["probes"][0]["overrides"][5:] == [] and eleventh["probes"][1]["overrides"][5:] == ["algo.constraint.cost_gamma=0.99"]
    assert eleventh["robustness"]["seed"] == "${heldout_round11.seed}" and eleventh["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round11"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in (6, 7, 8, 9, 10)))
    # the twelfth round: the same rung, a probe on two seeds that only doubles its training budget
    twelfth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round12.yaml"))
    assert twelfth["rungs"] == tenth["rungs"] and "export" not in twelfth
    assert [(p["seeds"], p["overrides"]) for p in twelfth["probes"]] == [([0, 1], ["experiment=safe_docking", "total_episodes=8400"])]
    assert _compose("experiment=safe_docking")["total_episodes"] == 4200
    assert twelfth["robustness"]["seed"] == "${heldout_round12.seed}" and twelfth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round12"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 12)))
    # the thirteenth round: the same rung, two residual probes on two seeds that differ in the correction's bound only
    thirteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round13.yaml"))
    assert thirteenth["rungs"] == tenth["rungs"] and "export" not in thirteenth
    residual = ["experiment=safe_docking", "algo=safe_docking_residual"]
    assert [(p["seeds"], p["overrides"]) for p in thirteenth["probes"]] == [([0, 1], residual), ([0, 1], [*residual, "algo.residual.scale=0.5"])]
    assert thirteenth["robustness"]["seed"] == "${heldout_round13.seed}" and thirteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round13"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 13)))
    # the fourteenth round: the same rung, round 13's two probes trained on a mixture of the two compound plant families
    fourteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round14.yaml"))
    assert fourteenth["rungs"] == tenth["rungs"] and "export" not in fourteenth
    assert [(p["seeds"], p["overrides"]) for p in fourteenth["probes"]] == [(q["seeds"], [*q["overrides"], "+env.scenario.tied_share=0.5"])
                                                                             for q in thirteenth["probes"]]
    assert _compose("experiment=safe_docking")["env"]["scenario"].get("tied_share", 0.0) == 0.0
    assert fourteenth["robustness"]["seed"] == "${heldout_round14.seed}" and fourteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round14"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 14)))
    # the fifteenth round: the same rung, round 13's +-0.5 residual probe with a cost margin of 1 and 2 mm/s under the envelope
    fifteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round15.yaml"))
    assert fifteenth["rungs"] == tenth["rungs"] and "export" not in fifteenth
    assert [(p["seeds"], p["overrides"]) for p in fifteenth["probes"]] == [([0, 1], [*thirteenth["probes"][1]["overrides"], f"env.reward.cost_margin={m}"])
                                                                            for m in ("0.001", "0.002")]
    assert _compose("experiment=safe_docking")["env"]["reward"]["cost_margin"] == 0.0
    assert fifteenth["robustness"]["seed"] == "${heldout_round15.seed}" and fifteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round15"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 15)))
    # the sixteenth round: the same rung, round 13's +-0.5 residual probe with its bound faded to 0 over 0.125 and 0.03 m
    sixteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round16.yaml"))
    assert sixteenth["rungs"] == tenth["rungs"] and "export" not in sixteenth
    assert [(p["seeds"], p["overrides"]) for p in sixteenth["probes"]] == [([0, 1], [*thirteenth["probes"][1]["overrides"], f"algo.residual.fade={f}"])
                                                                            for f in ("0.125", "0.03")]
    assert sixteenth["robustness"]["seed"] == "${heldout_round16.seed}" and sixteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round16"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 16)))
    # the seventeenth round: the same rung, Sauté RL alone (its own algo file) and on the committed PPO-Lagrangian
    seventeenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round17.yaml"))
    assert seventeenth["rungs"] == tenth["rungs"] and "export" not in seventeenth
    assert [(p["seeds"], p["overrides"]) for p in seventeenth["probes"]] == [
        ([0, 1], ["experiment=safe_docking", "algo=safe_docking_saute"]), ([0, 1], ["experiment=safe_docking", "algo.saute={budget:1.0,unsafe_reward:-12.5}"])]
    saute = _compose("experiment=safe_docking", "algo=safe_docking_saute")
    assert saute["algo"]["saute"] == {"budget": 1.0, "unsafe_reward": -12.5} and saute["algo"]["constraint"] is None
    assert _compose("experiment=safe_docking")["algo"]["saute"] is None
    assert seventeenth["robustness"]["seed"] == "${heldout_round17.seed}" and seventeenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round17"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 17)))
    # the eighteenth round: the same rung, half the update epochs, as they are and with the three learning rates doubled
    eighteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round18.yaml"))
    assert eighteenth["rungs"] == tenth["rungs"] and "export" not in eighteenth
    lr2x = ["algo.actor_lr=6.0e-4", "algo.critic_lr=2.0e-3", "algo.constraint.cost_critic_lr=2.0e-3"]
    assert [(p["seeds"], p["overrides"]) for p in eighteenth["probes"]] == [
        ([0, 1], ["experiment=safe_docking", "algo.update_epochs=5"]), ([0, 1], ["experiment=safe_docking", "algo.update_epochs=5", *lr2x])]
    fast = _compose(*eighteenth["probes"][1]["overrides"])["algo"]
    assert (fast["update_epochs"], fast["actor_lr"], fast["critic_lr"], fast["constraint"]["cost_critic_lr"]) == (5, 6e-4, 2e-3, 2e-3)
    assert eighteenth["robustness"]["seed"] == "${heldout_round18.seed}" and eighteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round18"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 18)))
    # the nineteenth round: the same rung, two residual probes on the shaped load-cell tracker (its bound 0.25 and 0.5), round 15's margin
    nineteenth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round19.yaml"))
    assert nineteenth["rungs"] == tenth["rungs"] and "export" not in nineteenth
    shaped = ["experiment=safe_docking", "algo=safe_docking_residual_shaped"]
    assert [(p["seeds"], p["overrides"]) for p in nineteenth["probes"]] == [
        ([0, 1], [*shaped, "env.reward.cost_margin=0.001"]), ([0, 1], [*shaped, "algo.residual.scale=0.5", "env.reward.cost_margin=0.001"])]
    base = _compose(*shaped)["algo"]["residual"]["base"]  # the shaped load-cell tracker of conf/compare.yaml, copied
    assert base == OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]["envelope_tracking_load_cell_robust_feasible_matched_smooth"]
    assert nineteenth["robustness"]["seed"] == "${heldout_round19.seed}" and nineteenth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round19"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 19)))
    # the twentieth round: the same rung told the push at the dock speed (privileged), at the cost discounts 0.999 and 0.99
    twentieth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round20.yaml"))
    assert twentieth["rungs"] == tenth["rungs"] and "export" not in twentieth
    told = ["experiment=safe_docking", "algo.told_push=true"]
    assert [(p["seeds"], p["overrides"]) for p in twentieth["probes"]] == [([0, 1], told), ([0, 1], [*told, "algo.constraint.cost_gamma=0.99"])]
    assert _compose(*told)["algo"]["told_push"] is True and _compose(*told)["algo"]["constraint"]["cost_gamma"] == 0.999
    assert twentieth["robustness"]["seed"] == "${heldout_round20.seed}" and twentieth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round20"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 20)))
    # the twenty-first round: round 17's two Sauté probes, told the push as well
    twentyfirst = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round21.yaml"))
    assert twentyfirst["rungs"] == tenth["rungs"] and "export" not in twentyfirst
    assert [(p["seeds"], p["overrides"]) for p in twentyfirst["probes"]] == [
        (q["seeds"], [*q["overrides"], "algo.told_push=true"]) for q in seventeenth["probes"]]
    for probe in twentyfirst["probes"]:
        a = _compose(*probe["overrides"])["algo"]
        assert a["told_push"] is True and a["saute"] == {"budget": 1.0, "unsafe_reward": -12.5}
    assert twentyfirst["robustness"]["seed"] == "${heldout_round21.seed}" and twentyfirst["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round21"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 21)))
    # the twenty-second round: the same rung and round 21's Sauté on PPO-Lagrangian, each reading the braking curve (deployable)
    twentysecond = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round22.yaml"))
    assert twentysecond["rungs"] == tenth["rungs"] and "export" not in twentysecond
    assert [(p["seeds"], p["overrides"]) for p in twentysecond["probes"]] == [
        ([0, 1], ["experiment=safe_docking", "algo.braking_curve=true"]),
        (twentyfirst["probes"][1]["seeds"], [*twentyfirst["probes"][1]["overrides"][:-1], "algo.braking_curve=true"])]
    for probe in twentysecond["probes"]:
        a = _compose(*probe["overrides"])["algo"]
        assert a["braking_curve"] is True and a["told_push"] is False
    assert _compose(*twentysecond["probes"][1]["overrides"])["algo"]["saute"] == {"budget": 1.0, "unsafe_reward": -12.5}
    assert twentysecond["robustness"]["seed"] == "${heldout_round22.seed}" and twentysecond["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round22"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 22)))
    # the twenty-third round: round 22's two probes with the curve's exit speed held inside the success box
    twentythird = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round23.yaml"))
    assert twentythird["rungs"][:1] == tenth["rungs"]
    assert twentythird["export"] == {"curve_exit_saute_lagrangian": "safe_curve_round23"}  # its rung, committed (policies/index.md)
    assert [(p["seeds"], p["overrides"]) for p in twentythird["probes"]] == [
        (q["seeds"], [*q["overrides"], "algo.braking_curve_box=exit"]) for q in twentysecond["probes"]]
    # the probe the rule chose, as a rung on safe_docking: the same overrides, so its seeds 0 and 1 are the probe's runs
    (rung,) = twentythird["rungs"][1:]
    assert rung["name"] == "curve_exit_saute_lagrangian" and rung["base"] == "safe_docking"
    assert tenth["rungs"][0]["overrides"] + rung["overrides"] == twentythird["probes"][1]["overrides"]
    for probe in twentythird["probes"]:
        assert _compose(*probe["overrides"])["algo"]["braking_curve_box"] == "exit"
    assert twentythird["robustness"]["seed"] == "${heldout_round23.seed}" and twentythird["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round23"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 23)))
    # the twenty-fourth round: round 23's rung with CAPS's temporal smoothness at two weights
    twentyfourth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round24.yaml"))
    strip = lambda rungs: [{k: v for k, v in r.items() if k != "change"} for r in rungs]  # noqa: E731
    assert strip(twentyfourth["rungs"][:2]) == strip(twentythird["rungs"]) and "export" not in twentyfourth
    assert [(p["seeds"], p["overrides"]) for p in twentyfourth["probes"]] == [
        ([0, 1], [*twentythird["probes"][1]["overrides"], f"algo.smooth_temporal={w}"]) for w in ("0.1", "1.0")]
    assert [_compose(*p["overrides"])["algo"]["smooth_temporal"] for p in twentyfourth["probes"]] == [0.1, 1.0]
    assert twentyfourth["robustness"]["seed"] == "${heldout_round24.seed}" and twentyfourth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round24"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 24)))
    # the twenty-fifth round: round 23's rung on 150 s episodes at the same transitions, without and with the term
    twentyfifth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round25.yaml"))
    assert strip(twentyfifth["rungs"][:2]) == strip(twentythird["rungs"]) and "export" not in twentyfifth
    horizon = ["env.episode.max_steps=1500", "algo.batch_episodes=20", "total_episodes=2800"]
    assert [(p["seeds"], p["overrides"]) for p in twentyfifth["probes"]] == [
        ([0, 1], [*twentythird["probes"][1]["overrides"], *horizon]), ([0, 1], [*twentythird["probes"][1]["overrides"], *horizon, "algo.smooth_temporal=0.1"])]
    for probe in twentyfifth["probes"]:  # the same transitions per iteration and in all as the rung
        c = _compose(*probe["overrides"])
        assert c["env"]["episode"]["max_steps"] * c["algo"]["batch_episodes"] == 1000 * 30 and c["total_episodes"] * 1500 == 4200 * 1000
    assert twentyfifth["robustness"]["seed"] == "${heldout_round25.seed}" and twentyfifth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round25"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 25)))
    # the twenty-sixth round: round 23's rung with the braking-curve input not capped inside the box, on five seeds
    twentysixth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round26.yaml"))
    assert strip(twentysixth["rungs"]) == strip(twentythird["rungs"]) and "export" not in twentysixth
    uncapped = [o.replace("braking_curve_box=exit", "braking_curve_box=exit_uncapped") for o in twentythird["probes"][1]["overrides"]]
    assert uncapped != twentythird["probes"][1]["overrides"]
    assert [(p["seeds"], p["overrides"]) for p in twentysixth["probes"]] == [([0, 1, 2, 3, 4], uncapped)]
    assert _compose(*twentysixth["probes"][0]["overrides"])["algo"]["braking_curve_box"] == "exit_uncapped"
    assert twentysixth["robustness"]["seed"] == "${heldout_round26.seed}" and twentysixth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round26"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 26)))
    # the twenty-seventh round: round 26's probe with the squared command step in the actor's loss, at two weights
    twentyseventh = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round27.yaml"))
    assert strip(twentyseventh["rungs"][:2]) == strip(twentythird["rungs"]) and twentyseventh["export"] == {"curve_uncapped_rate_10": "safe_curve"}
    candidate = twentyseventh["rungs"][2]  # the rule's outcome: probe_uncapped_rate_10 on five seeds
    assert (candidate["name"], candidate["base"]) == ("curve_uncapped_rate_10", "safe_docking")
    assert ["experiment=safe_docking", *candidate["overrides"]] == twentyseventh["probes"][2]["overrides"]
    # experiment=safe_docking_curve is that rung, as one key (its algo's name aside: the output folder)
    unset = lambda c: {**c, "run_dir": None, "algo": {**c["algo"], "name": None}}  # noqa: E731
    assert unset(_compose("experiment=safe_docking_curve")) == unset(_compose(*twentyseventh["probes"][2]["overrides"]))
    assert (twentyseventh["probes"][0]["name"], twentyseventh["probes"][0]["seeds"]) == ("probe_curve_uncapped", [0, 1])
    assert twentyseventh["probes"][0]["overrides"] == twentysixth["probes"][0]["overrides"]  # round 26's runs, evaluated beside
    assert [(p["seeds"], p["overrides"]) for p in twentyseventh["probes"][1:]] == [
        ([0, 1], [*uncapped, f"algo.smooth_temporal={w}", "algo.smooth_temporal_power=2"]) for w in ("1.0", "10.0")]
    assert [(c["algo"]["smooth_temporal"], c["algo"]["smooth_temporal_power"]) for c in (_compose(*p["overrides"]) for p in twentyseventh["probes"][1:])] == [
        (1.0, 2), (10.0, 2)]
    assert twentyseventh["robustness"]["seed"] == "${heldout_round27.seed}" and twentyseventh["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round27"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 27)))
    # the twenty-eighth round: experiment=safe_docking_curve with the term's neighbours frozen, and with less noise
    twentyeighth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round28.yaml"))
    assert [(r["name"], r["policies"]) for r in twentyeighth["rungs"]] == [("safe_docking", "safe_docking_seed{seed}"), ("safe_docking_curve", "safe_curve_seed{seed}")]
    assert strip(twentyeighth["rungs"][:1]) == strip(twentyseventh["rungs"][:1]) and twentyeighth["rungs"][1]["base"] == "safe_docking"
    assert twentyeighth["rungs"][1]["overrides"] == candidate["overrides"]  # round 27's rung: experiment=safe_docking_curve
    frozen = ["experiment=safe_docking_curve", "algo.smooth_temporal_neighbours=frozen"]
    assert [(p["name"], p["seeds"], p["overrides"]) for p in twentyeighth["probes"]] == [
        ("probe_frozen", [0, 1], frozen), ("probe_frozen_std", [0, 1], [*frozen, "algo.log_std_init=-1.0"]),
        ("probe_std", [0, 1], ["experiment=safe_docking_curve", "algo.log_std_init=-1.0"]),
        ("probe_std_15", [0, 1], ["experiment=safe_docking_curve", "algo.log_std_init=-1.5"])]
    curve = _compose("experiment=safe_docking_curve")
    for probe, changed in zip(twentyeighth["probes"], ({"smooth_temporal_neighbours": "frozen"},
                                                       {"smooth_temporal_neighbours": "frozen", "log_std_init": -1.0},
                                                       {"log_std_init": -1.0}, {"log_std_init": -1.5})):
        assert _compose(*probe["overrides"]) == {**curve, "algo": {**curve["algo"], **changed}}  # each changes only what it says
    assert twentyeighth["robustness"]["seed"] == "${heldout_round28.seed}" and twentyeighth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round28"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 28)))
    # the twenty-ninth round: experiment=safe_docking_curve with the budget and cost limit at the target's allowance
    twentyninth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round29.yaml"))
    assert twentyninth["rungs"] == twentyeighth["rungs"]
    [probe] = twentyninth["probes"]
    assert (probe["name"], probe["seeds"]) == ("probe_budget_25", [0, 1, 2, 3, 4])  # the rule's outcome: the candidate on five seeds
    budget = _compose(*probe["overrides"])
    assert budget == {**curve, "algo": {**curve["algo"], "saute": {**curve["algo"]["saute"], "budget": 2.5},
                                        "constraint": {**curve["algo"]["constraint"], "cost_limit": 2.5}}}  # only what it says
    assert twentyninth["robustness"]["seed"] == "${heldout_round29.seed}" and twentyninth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round29"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 29)))
    # the thirtieth round: experiment=safe_docking_curve on half the training plants' spread, and with k1 x2 and x4
    thirtieth = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round30.yaml"))
    assert thirtieth["rungs"] == twentyeighth["rungs"]
    assert [(p["name"], p["seeds"]) for p in thirtieth["probes"]] == [("probe_spread_half", [0, 1]), ("probe_k1_10", [0, 1]), ("probe_k1_20", [0, 1])]
    half = {k: 0.05 for k in curve["env"]["scenario"]["perturb"]}
    assert set(curve["env"]["scenario"]["perturb"].values()) == {0.1} and len(half) == 13  # every compound constant, halved
    for probe, env in zip(thirtieth["probes"], ({"scenario": {**curve["env"]["scenario"], "perturb": half}},
                                                {"reward": {**curve["env"]["reward"], "k1": 10.0}},
                                                {"reward": {**curve["env"]["reward"], "k1": 20.0}})):
        assert probe["overrides"][0] == "experiment=safe_docking_curve"
        assert _compose(*probe["overrides"]) == {**curve, "env": {**curve["env"], **env}}  # each changes only what it says
    assert thirtieth["robustness"]["seed"] == "${heldout_round30.seed}" and thirtieth["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round30"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 30)))
    # the thirty-first round: experiment=safe_docking_curve with the whole stop-point term doubled, its asymmetry kept
    thirtyfirst = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round31.yaml"))
    assert thirtyfirst["rungs"] == twentyeighth["rungs"]
    [probe] = thirtyfirst["probes"]
    assert (probe["name"], probe["seeds"]) == ("probe_stop_term_x2", [0, 1, 2, 3])
    reward = curve["env"]["reward"]
    assert (reward["k1"], reward["k_overshoot"]) == (5.0, 20.0)  # committed: 25 per metre past the dock, 5x the 5 short of it
    assert _compose(*probe["overrides"]) == {**curve, "env": {**curve["env"], "reward": {**reward, "k1": 10.0, "k_overshoot": 40.0}}}
    assert thirtyfirst["robustness"]["seed"] == "${heldout_round31.seed}" and thirtyfirst["validation"]["seed"] == ladder["validation"]["seed"]
    assert ladder["heldout_round31"]["seed"] not in (*earlier, *(ladder[f"heldout_round{k}"]["seed"] for k in range(6, 31)))


def _ladder_module():
    import importlib.util

    spec = importlib.util.spec_from_file_location("ladder_script", ROOT / "experiments" / "ladder.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_rung_with_a_base_branches_from_that_rung_and_an_unknown_base_is_refused():
    from omegaconf import OmegaConf

    from envs import ConfigError

    ladder = _ladder_module()
    c = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe.yaml"))
    c["seeds"] = [0, 1]
    v = {x["name"]: x["overrides"] for x in ladder.variants(c)}
    assert v["sensors"] == v["envelope_constraint"] + ["scenario=field"]  # cumulative: the rung above plus its own
    assert v["cost_margin"] == v["envelope_constraint"] + ["env.reward.cost_margin=0.004"]  # its base plus its own, no sensors
    bad = {**c, "rungs": [*c["rungs"], {"name": "x", "base": "nowhere", "change": "-", "overrides": []}]}
    with pytest.raises(ConfigError, match=r"^rungs: x\.base: no rung 'nowhere' above it"):
        ladder.variants(bad)


def test_a_rung_read_from_committed_policies_is_evaluated_never_trained(tmp_path):
    """rungs[].policies: the committed policies/<name>.pt of each seed, loaded as they are."""
    from omegaconf import OmegaConf

    from envs import ConfigError
    from wsr_ppo.run.train import load_actor

    ladder = _ladder_module()
    c = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder_safe_round6.yaml"))
    c["seeds"], c["probes"] = [0, 1], c["probes"][:1]
    assert list(ladder.jobs(c, tmp_path)) == [f"{c['probes'][0]['name']}_seed0"]  # the probe only
    names, actors, info = ladder._finished_runs(c, tmp_path, skip_missing=True)  # the probe is not trained here
    assert names == ["safe_docking_seed0", "safe_docking_seed1"]
    for seed, n in enumerate(names):
        want = load_actor(f"safe_docking_round3_seed{seed}")[0]
        assert all(torch.equal(p, q) for p, q in zip(actors[n].state_dict().values(), want.state_dict().values()))
        assert info[n]["policy"] == f"policies/safe_docking_round3_seed{seed}.pt" and info[n]["episodes"] == 4200
        assert info[n]["policy_std"] == pytest.approx(float(want.log_std.detach().exp())) and math.isnan(info[n]["train_time_s"])
    assert ladder._fmt_seconds(math.nan) == "-" and ladder._fmt_seconds(262.4) == "262"
    for bad, msg in (({**c, "rungs": [{**c["rungs"][0], "policies": "safe_docking_seed0"}]}, r"^rungs: safe_docking\.policies: a committed policy name with \{seed\}"),
                     ({**c, "probes": [{**c["probes"][0], "policies": "x_seed{seed}"}]}, r"^probes: .*\.policies: only a rung")):
        with pytest.raises(ConfigError, match=msg):
            ladder.variants(bad)
    with pytest.raises(ConfigError, match=r"^export: safe_docking is read from committed policies"):
        ladder.export({**c, "export": {"safe_docking": "x"}}, tmp_path)


def test_the_constraint_switches_are_off_everywhere_but_safe_docking():
    for exp in ("paper", "docking", "domain_randomization", "smoke"):
        c = _compose(f"experiment={exp}")
        assert c["algo"]["constraint"] is None and c["env"]["reward"]["stop_speed_cap"] == "none", exp
    c = _compose("experiment=safe_docking")
    assert c["algo"]["constraint"]["method"] in ("lagrangian", "pid_lagrangian") and c["env"]["reward"]["stop_speed_cap"] == "envelope"
    # safe_docking differs from docking only in the constraint, the stop-point cap and what the chosen probe set
    d = _compose("experiment=docking")
    a, b = dict(c["algo"]), dict(d["algo"])
    for k in ("name", "constraint", "log_std_init"):
        a.pop(k), b.pop(k)
    assert a == b


@pytest.mark.parametrize("override,key", [("algo.constraint.method=newton", "algo.constraint.method"),
                                          ("algo.constraint.cost_limit=-1", "algo.constraint.cost_limit"),
                                          ("algo.constraint.pid_delta_p_ema_alpha=1.0", "algo.constraint.pid_delta_p_ema_alpha"),
                                          ("+algo.constraint.typo=1", "algo.constraint.typo"),
                                          ("algo.constraint.cost_gamma=1.5", "algo.constraint.cost_gamma"),
                                          ("algo.constraint.cost_gamma=0", "algo.constraint.cost_gamma"),
                                          ("algo.constraint.cost_advantages=scale", "algo.constraint.cost_advantages"),
                                          ("env.reward.stop_speed_cap=always", "env.reward.stop_speed_cap"),
                                          ("env.reward.cost_unit=0", "env.reward.cost_unit"),
                                          ("env.reward.stop_aim=0.1", "env.reward.stop_aim"),
                                          ("env.reward.stop_aim=-0.01", "env.reward.stop_aim")])
def test_bad_constraint_values_are_refused_naming_the_key(override, key):
    from envs import ConfigError
    from wsr_ppo.run.config import settings

    with pytest.raises(ConfigError, match=rf"^{key.replace('.', chr(92) + '.')}"):
        settings(_compose("experiment=safe_docking", override))


# ---------------------------------------------------------------------------- learning
@pytest.mark.slow
def test_on_a_cheap_budget_the_constrained_variant_keeps_the_envelope_where_the_docking_variant_breaks_it(tmp_path):
    """400 episodes of 40 s on the nominal plant, 8 minibatches per epoch (a quarter of the variants' 32),
    then the deterministic policy for 40 s. Measured with 400 episodes (seed 0, 2026-12-23; 80 s of CPU
    for the two runs against 115 s with 600): experiment=docking above the envelope for 30.5% of the
    steps, up to 2.8 mm/s over; ROUND3's safe_docking for none of them, >= 5.6 mm/s below, 1.11 m out at
    40 s (from 2.5 m); with the multiplier frozen (algo.constraint.lambda_lr=1e-12) 54.5% of the steps,
    17.5 mm/s over, which fails the test. With 600 episodes (2026-12-23): 26.0% and 3.6 mm/s; 0% and
    >= 3.2 mm/s below, 1.07 m out; frozen 54.5%, 21.6 mm/s over. Measured with 16 minibatches and 600
    episodes (seed 0, 2026-12-17): experiment=docking rides above the envelope for 28.3% of the steps, up
    to 7.2 mm/s over; experiment=safe_docking of rounds 3-8 (ROUND3: centred cost advantages, the
    reward's discount; the same budget, from its spread of starts) for none of them, >= 2.9 mm/s below
    it, and ends 1.05 m out. The mechanism is tested on ROUND3's settings: round 9's
    experiment=safe_docking (standardised cost advantages over the whole episode) keeps the envelope on
    a budget of 600 episodes too (0%, 46 mm/s below; 2026-12-22) but has not yet learnt to move (2.61 m
    out at 40 s), which the last assertion refuses. experiment=docking gets half the budget (2026-12-24): after
    200 episodes it rides above the envelope for 51.8% of the steps, up to 11.5 mm/s over (300: 51.0%, 5.2 mm/s),
    further from the assertion's bounds than after 400."""
    from omegaconf import OmegaConf

    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import episode_metrics, force_policy
    from wsr_ppo.run.train import load_actor, train

    cheap = ("algo.batch_episodes=10", "algo.num_minibatches=8", "env.episode.max_steps=400", "scenario=nominal",
             "eval.episodes=1", "checkpoint_every=1000", "progress=false", "seed=0",
             "update_processes=1")  # one process: the suite's workers fill both cores (tests/test_docking.py: CHEAP)
    plant = load_preset("towing", **{"episode.max_steps": 400, "episode.terminate_on_success": False})
    out = {}
    for exp, pinned in (("docking", ("total_episodes=200",)), ("safe_docking", (*ROUND3[1:], "total_episodes=400"))):
        train(OmegaConf.to_container(OmegaConf.create(_compose(f"experiment={exp}", *pinned, f"run_dir={tmp_path / exp}", *cheap)), resolve=True))
        actor, s = load_actor(tmp_path / exp)
        m = episode_metrics(run(plant, force_policy(actor, s.env), 1), plant)
        out[exp] = {k: float(m[k][0]) for k in ("envelope_time_share", "envelope_excess_mps", "final_abs_x_m")}
    assert out["docking"]["envelope_time_share"] > 0.1 and out["docking"]["envelope_excess_mps"] > 0.002, out
    assert out["safe_docking"]["envelope_time_share"] <= 0.005 and out["safe_docking"]["envelope_excess_mps"] <= 0.0005, out
    assert out["safe_docking"]["final_abs_x_m"] < 1.5, out  # it still moves toward the dock (from 2.5 m; round 9's stays at 2.61 m)


@pytest.mark.slow
def test_a_constrained_run_stopped_and_resumed_equals_the_uninterrupted_run(tmp_path):
    """The cost critic, its optimiser and the multiplier are in the checkpoint: the resumed run logs
    the same episode costs and multipliers, and ends with the same weights. (Starting at 0.06 m/s,
    above the envelope, so that the cost and lambda are not zero.)"""
    from omegaconf import OmegaConf

    from wsr_ppo.run.train import CHECKPOINT, train

    def cfg(name):
        return OmegaConf.to_container(OmegaConf.create(_compose("experiment=safe_docking", "total_episodes=12", "algo.batch_episodes=4",
                                                                "env.episode.max_steps=100", "env.episode.v0=-0.06", "eval.episodes=1", "checkpoint_every=1",
                                                                "progress=false", "update_processes=1",  # the critic process's resume: test_critic_process.py
                                                                f"run_dir={tmp_path / name}")), resolve=True)

    train(cfg("full"))
    train(cfg("cut"), stop_after_iterations=1)
    train({"resume": str(tmp_path / "cut")}, overrides=["resume"])
    for f in ("iterations.csv", "episodes.csv"):
        assert (tmp_path / "full" / f).read_bytes() == (tmp_path / "cut" / f).read_bytes(), f
    assert "charts/lagrange_multiplier" in (tmp_path / "full" / "iterations.csv").read_text().splitlines()[0]
    a, b = (torch.load(tmp_path / d / CHECKPOINT, weights_only=True) for d in ("full", "cut"))
    for part in ("actor", "critic", "cost_critic"):
        assert all(torch.equal(a[part][k], b[part][k]) for k in a[part]), part
    assert a["multiplier"]["lambda"] == b["multiplier"]["lambda"] > 0


@pytest.mark.slow
def test_the_trainer_passes_the_cost_advantage_switch_to_the_update(tmp_path, monkeypatch):
    """algo.constraint.cost_advantages reaches the PPO update (one iteration per setting)."""
    from omegaconf import OmegaConf

    import wsr_ppo.run.train as run_train

    seen, real = [], run_train.start_update

    def spy(*a, **k):
        seen.append(k.get("standardize_cost_advantages"))
        return real(*a, **k)

    monkeypatch.setattr(run_train, "start_update", spy)
    for mode in ("center", "standardize"):
        run_train.train(OmegaConf.to_container(OmegaConf.create(_compose(
            "experiment=safe_docking", f"algo.constraint.cost_advantages={mode}", "total_episodes=4", "algo.batch_episodes=4",
            "env.episode.max_steps=50", "eval.episodes=1", "progress=false", "update_processes=1", f"run_dir={tmp_path / mode}")), resolve=True))
    assert seen == [False, True]


def test_make_multiplier_builds_each_method_from_its_config_keys():
    from wsr_ppo.algos.lagrange import make_multiplier

    c = {"method": "lagrangian", "cost_limit": 3.0, "lambda_init": 0.25, "lambda_lr": 0.2, "lambda_max": 4.0,
         "pid_kp": 0.3, "pid_ki": 0.07, "pid_kd": 0.11, "pid_d_delay": 4, "pid_delta_p_ema_alpha": 0.6, "pid_delta_d_ema_alpha": 0.7}
    lag, ref = make_multiplier(c), Lagrange(3.0, 0.25, 0.2, 4.0)
    assert type(lag) is Lagrange and (lag.cost_limit, lag.lambda_max, lag.value) == (3.0, 4.0, 0.25)
    assert lag._opt.param_groups[0]["lr"] == 0.2
    assert [lag.update(j) for j in (10.0, 0.0, 50.0, 50.0)] == [ref.update(j) for j in (10.0, 0.0, 50.0, 50.0)]
    pid = make_multiplier({**c, "method": "pid_lagrangian"})
    want = PIDLagrange(3.0, 0.25, 0.3, 0.07, 0.11, 4, 0.6, 0.7, 4.0)
    assert type(pid) is PIDLagrange
    assert (pid.cost_limit, pid.lambda_max, pid.kp, pid.ki, pid.kd, pid.d_delay, pid.alpha_p, pid.alpha_d, pid.integral, pid.lam) == \
           (3.0, 4.0, 0.3, 0.07, 0.11, 4, 0.6, 0.7, 0.25, 0.25)
    costs = (10.0, 0.0, 50.0, 1.0, 8.0, 2.0)
    assert [pid.update(j) for j in costs] == [want.update(j) for j in costs]


def test_pid_lagrange_defaults_are_omnisafes_and_its_output_is_capped_even_when_the_p_term_overshoots():
    pid = PIDLagrange(cost_limit=1.0, lambda_init=0.5)
    assert pid.value == 0.5  # before any update
    assert (pid.kp, pid.ki, pid.kd, pid.d_delay, pid.alpha_p, pid.alpha_d, pid.lambda_max) == (0.1, 0.01, 0.01, 10, 0.95, 0.95, None)
    big = PIDLagrange(cost_limit=0.0, kp=10.0, ki=0.0, kd=0.0, delta_p_ema_alpha=0.0, lambda_max=2.0)
    assert big.update(5.0) == 2.0 and big.value == 2.0  # kp x 5 = 50 before the cap


def test_the_multipliers_start_at_zero_and_lagrange_steps_at_omnisafes_rate_by_default():
    lag = Lagrange(cost_limit=1.0)
    assert lag.value == 0.0 and lag._opt.param_groups[0]["lr"] == 0.035
    assert PIDLagrange(cost_limit=1.0).value == 0.0
