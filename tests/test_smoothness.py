"""algo.smooth_temporal, CAPS's temporal term on the deterministic command (wsr_ppo.algos.smoothness):
the pairs of consecutive states, the loss by hand, that the switch changes only the actor, that it
smooths the command, and that bad values are refused naming the key."""

from __future__ import annotations

import copy

import pytest
import torch
from torch import nn

from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.ppo import Batch, PPOSettings, make_batch, update
from wsr_ppo.algos.smoothness import frozen_neighbours, neighbour_loss, pairs, temporal_loss
from wsr_ppo.rollout.episodes import Rollout
from tests.test_constraint import _compose


class _Linear(nn.Module):
    """mu(s) = 2 s_0 - s_1: a mean by hand."""

    def __init__(self):
        super().__init__()
        self.w = nn.Parameter(torch.tensor([2.0, -1.0]))

    def forward(self, obs):
        return (obs * self.w).sum(-1, keepdim=True)


def _actor_by_hand():
    a = Actor()
    a.mu = _Linear()
    return a


def test_the_loss_is_the_mean_clipped_command_step_over_pairs_of_one_episode_by_hand():
    a = _actor_by_hand()
    obs = torch.tensor([[0.1, 0.0], [0.3, 0.1], [0.9, 0.0], [2.0, 0.0]])
    reached = torch.tensor([[0.2, 0.0], [0.3, 0.4], [0.2, 0.0], [3.0, 1.0]])
    same = torch.tensor([True, True, False, True])
    # mu: 0.2 -> 0.4 (step 0.2); 0.5 -> 0.2 (0.3); 1.8 -> 0.4 (another episode: left out); 4.0 -> 5.0, both
    # clipped to 1 (step 0: the command does not move where the mean saturates)
    want = (0.2 + 0.3 + 0.0) / 3
    assert temporal_loss(a.mu(obs), a.mu(reached), same).item() == pytest.approx(want, rel=1e-6)
    assert temporal_loss(a.mu(obs), a.mu(reached), torch.zeros(4, dtype=torch.bool)).item() == 0.0  # no pair: 0, not nan
    # power 2: the squared steps, (0.04 + 0.09 + 0) / 3
    assert temporal_loss(a.mu(obs), a.mu(reached), same, 2).item() == pytest.approx((0.2 ** 2 + 0.3 ** 2) / 3, rel=1e-6)


def test_on_a_monotone_ramp_only_the_squared_step_prefers_the_gentler_ramp():
    """A drop of 0.6 in 2 steps or in 6: |step| sums to the drop either way; step^2 is 3x less for the gentler."""
    same = torch.ones(6, dtype=torch.bool)
    steep = torch.tensor([0.6, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0]).unsqueeze(-1)
    gentle = torch.tensor([0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0]).unsqueeze(-1)
    l1 = [temporal_loss(m[:-1], m[1:], same).item() for m in (steep, gentle)]
    l2 = [temporal_loss(m[:-1], m[1:], same, 2).item() for m in (steep, gentle)]
    assert l1 == pytest.approx([0.1, 0.1], rel=1e-6)
    assert l2 == pytest.approx([2 * 0.09 / 6, 6 * 0.01 / 6], rel=1e-6)


def test_the_pairs_are_each_valid_transition_and_the_state_it_reached_within_its_episode():
    T, B = 3, 2
    obs = torch.arange((T + 1) * B * 2, dtype=torch.float32).reshape(T + 1, B, 2)
    term = torch.tensor([[False, False], [False, True], [False, False]])
    trunc = torch.tensor([[False, False], [False, False], [True, False]])
    valid = torch.tensor([[True, True], [True, True], [True, False]])  # env 1 ended at step 1
    reached, same = pairs(obs, None, term, trunc, valid)
    assert torch.equal(reached, obs[1:][valid])
    assert same.tolist() == [True, True, True, False, False]  # (t, b) in valid's order: (0,0) (0,1) (1,0) (1,1) (2,0)
    nxt = obs[1:] + 100.0  # fixed-length rollouts carry the state each step reached
    reached, _ = pairs(obs, nxt, term, trunc, valid)
    assert torch.equal(reached, nxt[valid])


def _rollout(T=6, B=3, seed=0):
    g = torch.Generator().manual_seed(seed)
    term = torch.zeros(T, B, dtype=torch.bool)
    term[T - 1, 0] = term[3, 1] = True
    valid = torch.ones(T, B, dtype=torch.bool)
    valid[4:, 1] = False
    return Rollout(obs=torch.randn(T + 1, B, 2, generator=g), actions=torch.randn(T, B, 1, generator=g),
                   rewards=torch.randn(T, B, generator=g), terminated=term, truncated=torch.zeros(T, B, dtype=torch.bool), valid=valid)


def test_make_batch_carries_the_pairs_only_with_the_switch_and_changes_nothing_else():
    torch.manual_seed(0)
    actor, critic, ro = Actor(), Critic(), _rollout()
    off = make_batch(ro, actor, critic, PPOSettings())
    on = make_batch(ro, actor, critic, PPOSettings(smooth_temporal=0.5))
    assert off.reached is None and off.same_episode is None
    for k in ("obs", "actions", "logp", "advantages", "returns", "values"):
        assert torch.equal(getattr(off, k), getattr(on, k))
    assert torch.equal(on.reached, ro.obs[1:][ro.valid])
    assert int((~on.same_episode).sum()) == 2  # the two terminations


def _batch(n=32, seed=0, adv=None):
    torch.manual_seed(seed)
    actor, critic = Actor(), Critic()
    obs = torch.randn(n, 2)
    reached = obs + 0.3 * torch.randn(n, 2)
    act = torch.randn(n, 1)
    with torch.no_grad():
        b = Batch(obs=obs, actions=act, logp=actor.log_prob(obs, act), advantages=torch.randn(n) if adv is None else adv,
                  returns=torch.randn(n) * 5, values=critic(obs), reached=reached, same_episode=torch.rand(n) > 0.2)
    return actor, critic, b


def _opts(*nets):
    return [torch.optim.Adam(n.parameters(), lr=1e-3) for n in nets]


def test_the_switch_moves_the_actor_only_and_off_is_bitwise_the_update_without_it():
    actor, critic, b = _batch()
    a0, c0, a1, c1 = (copy.deepcopy(n) for n in (actor, critic, actor, critic))
    s = PPOSettings(update_epochs=2, num_minibatches=2)
    ref = update(actor, critic, *_opts(actor, critic), b, s, torch.Generator().manual_seed(1))
    off = update(a0, c0, *_opts(a0, c0), b, PPOSettings(update_epochs=2, num_minibatches=2, smooth_temporal=0.0), torch.Generator().manual_seed(1))
    on = update(a1, c1, *_opts(a1, c1), b, PPOSettings(update_epochs=2, num_minibatches=2, smooth_temporal=1.0), torch.Generator().manual_seed(1))
    for x, y in zip(list(actor.parameters()) + list(critic.parameters()), list(a0.parameters()) + list(c0.parameters())):
        assert torch.equal(x, y)
    assert off == ref and "losses/smoothness" not in ref
    for x, y in zip(critic.parameters(), c1.parameters()):  # the critic's update does not read the actor's loss
        assert torch.equal(x, y)
    assert on["losses/value_loss"] == ref["losses/value_loss"]
    assert any(not torch.equal(x, y) for x, y in zip(actor.mu.parameters(), a1.mu.parameters()))
    assert on["losses/smoothness"] > 0
    # the term reads the mean only: on one unclipped step sigma's gradient is the surrogate's alone
    a2, c2, a3, c3 = (copy.deepcopy(n) for n in (a0, c0, a0, c0))
    one = dict(update_epochs=1, num_minibatches=1, max_grad_norm=None)
    update(a2, c2, *_opts(a2, c2), b, PPOSettings(**one), torch.Generator().manual_seed(1))
    update(a3, c3, *_opts(a3, c3), b, PPOSettings(**one, smooth_temporal=1.0), torch.Generator().manual_seed(1))
    assert torch.equal(a2.log_std, a3.log_std) and not torch.equal(a2.mu[0].weight, a3.mu[0].weight)


def test_with_no_advantage_to_follow_the_term_shrinks_the_command_step_along_the_pairs():
    """Zero advantages: the surrogate's gradient is 0, only the term acts; 200 Adam steps must shrink
    the mean command step along the pairs (a sign flip of the term, or a term that reads nothing, grows
    or keeps it)."""
    n = 64
    actor, critic, b = _batch(n=n, adv=torch.zeros(n))
    # a steep initial mean, so that the command moves much between the states of a pair
    with torch.no_grad():
        actor.mu[-1].weight.mul_(200.0)
    before = temporal_loss(actor.mu(b.obs), actor.mu(b.reached), b.same_episode).item()
    s = PPOSettings(update_epochs=200, num_minibatches=1, smooth_temporal=1.0, normalize_advantages=False)
    out = update(actor, critic, *_opts(actor, critic), b, s, torch.Generator().manual_seed(0))
    after = temporal_loss(actor.mu(b.obs), actor.mu(b.reached), b.same_episode).item()
    assert before > 0.05 and after < 0.2 * before
    assert out["losses/smoothness"] < before


def test_the_switch_is_off_by_default_and_reaches_the_update_settings():
    from wsr_ppo.run.config import settings

    for exp in ("paper", "docking", "safe_docking"):
        assert settings(_compose(f"experiment={exp}")).ppo.smooth_temporal == 0.0
    assert settings(_compose("experiment=safe_docking", "algo.smooth_temporal=0.3")).ppo.smooth_temporal == 0.3
    assert settings(_compose("experiment=safe_docking")).ppo.smooth_temporal_power == 1
    assert settings(_compose("experiment=safe_docking", "algo.smooth_temporal=0.3", "algo.smooth_temporal_power=2")).ppo.smooth_temporal_power == 2


def test_the_power_reaches_the_update():
    """The same batch and seed: power 2 moves the actor otherwise than power 1, and its logged term is the squared one."""
    actor, critic, b = _batch()
    a1, c1, a2, c2 = (copy.deepcopy(n) for n in (actor, critic, actor, critic))
    one = dict(update_epochs=1, num_minibatches=1, smooth_temporal=1.0)
    with torch.no_grad():
        want = [temporal_loss(actor.mu(b.obs), actor.mu(b.reached), b.same_episode, p).item() for p in (1, 2)]
    out1 = update(a1, c1, *_opts(a1, c1), b, PPOSettings(**one), torch.Generator().manual_seed(1))
    out2 = update(a2, c2, *_opts(a2, c2), b, PPOSettings(**one, smooth_temporal_power=2), torch.Generator().manual_seed(1))
    assert [out1["losses/smoothness"], out2["losses/smoothness"]] == pytest.approx(want, rel=1e-5)  # one minibatch: the loss before the step
    assert not torch.equal(a1.mu[0].weight, a2.mu[0].weight)


@pytest.mark.parametrize("override", ["algo.smooth_temporal=-0.1", "algo.smooth_temporal=abc", "algo.smooth_temporal_power=3",
                                      "algo.smooth_temporal_power=1.5", "algo.smooth_temporal_neighbours=both",
                                      "algo.smooth_temporal_neighbours=1"])
def test_bad_values_are_refused_naming_the_key(override):
    from envs import ConfigError
    from wsr_ppo.run.config import settings

    with pytest.raises(ConfigError, match=rf"^{override.split('=')[0].replace('.', '[.]')}\b"):
        settings(_compose("experiment=safe_docking", override))


def test_with_a_residual_actor_the_switch_is_refused():
    from envs import ConfigError
    from wsr_ppo.run.config import settings

    with pytest.raises(ConfigError, match=r"^algo\.smooth_temporal"):
        settings(_compose("experiment=safe_docking", "algo=safe_docking_residual", "algo.smooth_temporal=0.1"))


# --- algo.smooth_temporal_neighbours: frozen (round 28)

def test_the_frozen_neighbours_are_each_transitions_next_and_previous_state_within_its_episode():
    T, B = 3, 2
    mu = torch.arange((T + 1) * B, dtype=torch.float32).reshape(T + 1, B, 1)  # mu at (t, b) = 2 t + b
    term = torch.tensor([[False, False], [False, True], [False, False]])
    trunc = torch.tensor([[False, False], [False, False], [True, False]])
    valid = torch.tensor([[True, True], [True, True], [True, False]])  # env 1 ended at step 1
    nxt, nxt_same, prev, prev_same = frozen_neighbours(mu, mu[1:], term, trunc, valid)
    # valid's order: (0,0) (0,1) (1,0) (1,1) (2,0)
    assert nxt.squeeze(-1).tolist() == [2, 3, 4, 5, 6] and nxt_same.tolist() == [True, True, True, False, False]
    assert prev_same.tolist() == [False, False, True, True, True]  # no state before t = 0
    assert prev.squeeze(-1)[prev_same].tolist() == [0, 1, 2]
    # an episode that ended at t - 1 is not the previous state's: fixed-length rollouts restart there
    _, _, _, prev_same = frozen_neighbours(mu, mu[1:], term, trunc, torch.ones(T, B, dtype=torch.bool))
    assert prev_same.tolist() == [False, False, True, True, True, False]


def test_the_frozen_term_by_hand_and_its_gradient_is_the_live_terms_where_every_neighbour_is_a_row():
    """One episode s_0..s_4, all in one minibatch: the live term's gradient (both states of each pair) is
    the frozen term's at the same parameters, for either power; its reported step is the live term."""
    obs = torch.tensor([[0.1, 0.0], [0.3, 0.1], [0.2, 0.3], [0.4, -0.1], [0.9, 0.4]])
    for power in (1, 2):
        live, frozen = _actor_by_hand(), _actor_by_hand()
        mu_l = live.mu(obs)
        loss_l = temporal_loss(mu_l[:-1], mu_l[1:], torch.ones(4, dtype=torch.bool), power)
        loss_l.backward()
        with torch.no_grad():
            m = frozen.mu(obs)
        rows = obs[:-1]  # the four transitions; the last state is the one the last transition reached
        prev = torch.cat((torch.zeros(1, 1), m[:3]))
        loss_f, step = neighbour_loss(frozen.mu(rows), m[1:], torch.ones(4, dtype=torch.bool), prev,
                                      torch.tensor([False, True, True, True]), power)
        loss_f.backward()
        # mu: 0.2, 0.5, 0.1, 0.9, 1.4 (clipped to 1); the steps 0.3, 0.4, 0.8, 0.1
        steps = torch.tensor([0.3, 0.4, 0.8, 0.1]) ** power
        assert step.item() == pytest.approx(steps.mean().item(), rel=1e-5) == pytest.approx(loss_l.item(), rel=1e-5)
        assert loss_f.item() == pytest.approx((steps.sum() + steps[:3].sum()).item() / 4, rel=1e-5)
        # s_4's mean is not a row of the frozen form: its gradient is the part of the live one it loses,
        # and in the clipped range (mu 1.4) there is none
        assert torch.allclose(live.mu.w.grad, frozen.mu.w.grad, atol=1e-6)


def test_the_frozen_form_charges_a_shift_of_the_mean_the_live_form_is_blind_to():
    """Round 28's measured flaw, by hand: on a flat command (a cruise), every mean moved by c = 0.05 from the
    frozen ones leaves the live term at 0 and costs the frozen one c^2 per neighbour, its gradient 2 c per
    neighbour: an anchor to the rollout policy's mean."""
    m = torch.full((4, 1), 0.3)
    same = torch.ones(3, dtype=torch.bool)
    prev, prev_same = m[:3], torch.tensor([False, True, True])
    shifted = (m[:-1] + 0.05).requires_grad_()
    assert temporal_loss(m[:-1], m[1:], same, 2).item() == 0.0 == temporal_loss(m[:-1] + 0.05, m[1:] + 0.05, same, 2).item()
    assert neighbour_loss(m[:-1], m[1:], same, prev, prev_same, 2)[0].item() == 0.0
    moved, step = neighbour_loss(shifted, m[1:], same, prev, prev_same, 2)
    moved.backward()
    assert moved.item() == pytest.approx(5 * 0.05 ** 2 / 3, rel=1e-4)  # 3 pairs to the next state, 2 to the one before
    assert step.item() == pytest.approx(0.05 ** 2, rel=1e-4)
    assert shifted.grad.squeeze(-1).tolist() == pytest.approx([2 * 0.05 / 3, 4 * 0.05 / 3, 4 * 0.05 / 3], rel=1e-4)


def test_make_batch_carries_the_frozen_neighbours_only_with_the_switch():
    torch.manual_seed(0)
    actor, critic, ro = Actor(), Critic(), _rollout()
    live = make_batch(ro, actor, critic, PPOSettings(smooth_temporal=0.5))
    frozen = make_batch(ro, actor, critic, PPOSettings(smooth_temporal=0.5, smooth_temporal_neighbours="frozen"))
    assert live.mu_next is None and frozen.reached is None and not frozen.mu_next.requires_grad
    for k in ("obs", "actions", "logp", "advantages", "returns", "values", "same_episode"):
        assert torch.equal(getattr(live, k), getattr(frozen, k))
    with torch.no_grad():  # to float tolerance: the pass over all the states blocks its products otherwise
        assert torch.allclose(frozen.mu_next, actor.mu(ro.obs[1:][ro.valid]), rtol=1e-5, atol=1e-7)
    assert torch.equal(make_batch(ro, actor, critic, PPOSettings(smooth_temporal_neighbours="frozen")).obs, live.obs)
    assert make_batch(ro, actor, critic, PPOSettings(smooth_temporal_neighbours="frozen")).mu_next is None  # the term off: nothing


def test_the_frozen_form_moves_the_actor_only_and_reports_the_live_forms_step():
    """The same batch and seed: the frozen form reports the live form's mean step before its first step (one
    minibatch), moves the mean network and not the log-std (the surrogate's alone), and leaves the critics as
    the live form does."""
    actor, critic, ro = Actor(), Critic(), _rollout(T=8, B=2)
    ro.terminated[:] = False
    ro.valid[:] = True
    torch.manual_seed(3)
    s = dict(update_epochs=1, num_minibatches=1, smooth_temporal=5.0, smooth_temporal_power=2, max_grad_norm=None)
    a_l, c_l, a_f, c_f, a_0, c_0 = (copy.deepcopy(n) for n in (actor, critic) * 3)
    b_l = make_batch(ro, a_l, c_l, PPOSettings(**s))
    b_f = make_batch(ro, a_f, c_f, PPOSettings(**s, smooth_temporal_neighbours="frozen"))
    out_l = update(a_l, c_l, *_opts(a_l, c_l), b_l, PPOSettings(**s), torch.Generator().manual_seed(1))
    out_f = update(a_f, c_f, *_opts(a_f, c_f), b_f, PPOSettings(**s, smooth_temporal_neighbours="frozen"), torch.Generator().manual_seed(1))
    update(a_0, c_0, *_opts(a_0, c_0), make_batch(ro, a_0, c_0, PPOSettings()), PPOSettings(**{**s, "smooth_temporal": 0.0}),
           torch.Generator().manual_seed(1))
    assert out_f["losses/smoothness"] == pytest.approx(out_l["losses/smoothness"], rel=1e-5)
    for x, y in zip(c_l.parameters(), c_f.parameters()):
        assert torch.equal(x, y)
    assert torch.equal(a_l.log_std, a_f.log_std) and torch.equal(a_f.log_std, a_0.log_std)
    assert not torch.equal(a_f.mu[0].weight, a_0.mu[0].weight)


def test_the_neighbours_switch_is_live_by_default_and_reaches_the_update_settings():
    from wsr_ppo.run.config import settings

    for exp in ("paper", "docking", "safe_docking", "safe_docking_curve"):
        assert settings(_compose(f"experiment={exp}")).ppo.smooth_temporal_neighbours == "live"
    assert settings(_compose("experiment=safe_docking_curve", "algo.smooth_temporal_neighbours=frozen")).ppo.smooth_temporal_neighbours == "frozen"


@pytest.mark.slow
def test_the_trainer_passes_the_switch_to_the_update(tmp_path, monkeypatch):
    """algo.smooth_temporal reaches the PPO update from experiments/train.py's trainer, with the braking
    curve and Sauté of round 23's rung (one iteration per setting)."""
    from omegaconf import OmegaConf

    import wsr_ppo.run.train as run_train

    seen, real = [], run_train.start_update

    def spy(actor, critic, oa, oc, batch, s, *a, **k):
        seen.append((s.smooth_temporal, batch.reached is not None))
        return real(actor, critic, oa, oc, batch, s, *a, **k)

    monkeypatch.setattr(run_train, "start_update", spy)
    for lam in (0.0, 0.5):
        run_train.train(OmegaConf.to_container(OmegaConf.create(_compose(
            "experiment=safe_docking", "algo.saute={budget:1.0,unsafe_reward:-12.5}", "algo.braking_curve=true",
            "algo.braking_curve_box=exit", f"algo.smooth_temporal={lam}", "total_episodes=4", "algo.batch_episodes=4",
            "env.episode.max_steps=50", "eval.episodes=1", "progress=false", "update_processes=1", f"run_dir={tmp_path / str(lam)}")), resolve=True))
    assert seen == [(0.0, False), (0.5, True)]
