"""Sauté RL (``algo.saute``, wsr_ppo/algos/saute.py): the budget bookkeeping by hand, the rollout's
augmented observation and reshaped reward against the env stepped by hand, the evaluation's budget
equal to the rollout's, and that the switch changes only what it says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from envs import ArrestingGearVectorEnv, load_preset
from envs.reward import envelope_cost
from wsr_ppo.algos.saute import Z_MIN, SafetyBudget, reshaped_rewards

ROOT = Path(__file__).resolve().parent.parent


def test_the_budget_is_spent_by_cost_over_budget_and_the_policy_sees_it_clipped_at_minus_one():
    b = SafetyBudget(2.0, -5.0)
    np.testing.assert_array_equal(b.reset(3), [1.0, 1.0, 1.0])
    np.testing.assert_array_equal(b.step(np.array([0.0, 1.0, 3.0])), [1.0, 0.5, -0.5])  # 1 - c / 2
    np.testing.assert_array_equal(b.step(np.array([0.0, 1.0, 0.0])), [1.0, 0.0, -0.5])
    np.testing.assert_array_equal(b.step(np.array([0.5, 0.0, 10.0])), [0.75, 0.0, -5.5])
    np.testing.assert_array_equal(b.observed(), np.array([0.75, 0.0, Z_MIN], dtype=np.float32))
    assert b.observed().dtype == np.float32
    np.testing.assert_array_equal(b.reset(2), [1.0, 1.0])  # a new episode: the whole budget again
    # the reward is kept where z > 0 only: z = 0 (spent exactly) is unsafe
    np.testing.assert_array_equal(reshaped_rewards(np.array([-1.0, 2.0, 3.0]), np.array([0.75, 0.0, -5.5]), -5.0), [-1.0, -5.0, -5.0])


@pytest.mark.parametrize("budget", [0.0, -1.0])
def test_a_budget_that_is_not_positive_is_refused(budget):
    with pytest.raises(ValueError, match="budget must be > 0"):
        SafetyBudget(budget, -1.0)


class _Constant(torch.nn.Module):
    """An actor whose every action is one constant (whatever its input's width): the same trajectory with and
    without the budget input."""

    def __init__(self, a: float, saute: dict | None = None):
        super().__init__()
        self.a, self.saute, self.seen = a, saute, []

    def sample(self, obs, generator=None):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)

    def mu(self, obs):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)


def _rollout(p, saute, a=-0.6):
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.episodes import Collector

    backend = make_backend(p, 3, 0, 5.0, 30.0)
    try:
        actor = _Constant(a)
        ro = Collector(backend, p.episode.max_steps, saute=saute).collect(actor, 3, torch.Generator().manual_seed(0))
    finally:
        backend.close()
    return ro, actor


def test_the_rollout_appends_the_budget_left_and_replaces_the_reward_once_it_is_spent():
    # from 0.055 m/s toward the dock, above the 0.05 m/s envelope: 5 mm/s over at first, so the budget of 30 cost
    # units lasts 6 of the 60 steps (measured; 5-6 cost units a step), the rewards of the other 54 are replaced
    p = load_preset("towing", **{"episode.max_steps": 60, "episode.v0": -0.055, "scenario.x0_range": 0.3})
    ro, _ = _rollout(p, SafetyBudget(30.0, -7.0))
    plain, _ = _rollout(p, None)
    # the same episodes: the observation's (x, v), the actions, the env's costs, lengths and episode statistics
    torch.testing.assert_close(ro.obs[..., :2], plain.obs, rtol=0, atol=0)
    for k in ("actions", "costs", "valid", "terminated", "truncated"):
        torch.testing.assert_close(getattr(ro, k), getattr(plain, k), rtol=0, atol=0)
    np.testing.assert_array_equal(ro.returns, plain.returns)  # the episode's return is the env's
    np.testing.assert_array_equal(ro.cost_returns, plain.cost_returns)
    # the budget by hand: z_0 = 1, z_{t+1} = z_t - c_t / 30, read clipped at -1
    c = ro.costs.numpy().astype(np.float64)
    env = ArrestingGearVectorEnv(3, p, autoreset_mode="disabled")
    env.reset(seed=3)
    env_costs = np.array([env.step(ro.actions[t].numpy().astype(np.float64))[4]["cost"] for t in range(c.shape[0])])
    z, left = np.empty_like(env_costs), np.ones(3)
    for t, cost in enumerate(env_costs):  # step by step, as the bookkeeping spends it
        left = left - cost / 30.0
        z[t] = left
    np.testing.assert_array_equal(ro.obs[0, :, 2].numpy(), np.ones(3, dtype=np.float32))
    np.testing.assert_array_equal(ro.obs[1:, :, 2].numpy(), np.maximum(z, -1.0).astype(np.float32))
    valid = ro.valid.numpy()
    want = np.where(z > 0.0, plain.rewards.numpy(), np.float32(-7.0)) * valid
    np.testing.assert_array_equal(ro.rewards.numpy(), want.astype(np.float32))
    np.testing.assert_array_equal(ro.budget_left, z[ro.lengths - 1, np.arange(3)])  # z at each episode's last step
    assert plain.budget_left is None
    spent = (z <= 0.0) & valid
    assert spent.any() and (~spent & valid).any()  # the case is not trivial: some steps of each kind
    assert not np.array_equal(ro.rewards.numpy(), plain.rewards.numpy())


def test_the_reshaped_rewards_are_zero_past_each_episodes_end():
    """Episodes of a batch that end at different steps (past the safe range's near edge, from a spread of starts):
    the steps after an episode's end carry a reward of 0, as without the budget, never a non-finite one."""
    p = load_preset("towing", **{"episode.max_steps": 200, "episode.x0": 0.3, "scenario.x0_range": 0.25, "episode.v0": -0.05,
                                 "episode.safe_x_min": -0.05})
    ro, _ = _rollout(p, SafetyBudget(30.0, -7.0))
    valid = ro.valid.numpy()
    assert len(set(ro.lengths.tolist())) > 1 and not valid.all()  # the case is not trivial: episodes of different lengths
    assert np.isfinite(ro.rewards.numpy()).all() and (ro.rewards.numpy()[~valid] == 0.0).all()


def test_the_evaluation_keeps_the_budget_the_rollout_kept():
    """force_policy of a Sauté actor appends the same z, step by step, as the training rollout on the same
    episodes: it spends the envelope cost of each state it reads, which is the env's cost where the sensors are exact."""
    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import force_policy

    p = load_preset("towing", **{"episode.max_steps": 60, "episode.v0": -0.055})
    ro, _ = _rollout(p, SafetyBudget(30.0, -7.0))
    actor = _Constant(-0.6, saute={"budget": 30.0, "unsafe_reward": -7.0})
    policy = force_policy(actor, p)
    run(p, policy, 3, steps=ro.actions.shape[0], seed=3)
    seen = torch.stack(actor.seen)  # (T, 3, 3): what the actor read at each step
    torch.testing.assert_close(seen, ro.obs[: seen.shape[0]], rtol=0, atol=0)
    assert seen[-1, :, 2].max() < 1.0  # the budget was spent
    # a second batch starts with the whole budget again
    actor.seen.clear()
    run(p, policy, 3, steps=2, seed=3)
    np.testing.assert_array_equal(actor.seen[0][:, 2].numpy(), np.ones(3, dtype=np.float32))
    # called directly, without a reset first (policy(x, v), as any controller): the first call has the whole budget
    actor.seen.clear()
    fresh = force_policy(actor, p)
    fresh(np.array([2.5, 2.4]), np.array([-0.06, -0.01]))
    np.testing.assert_array_equal(actor.seen[0][:, 2].numpy(), np.ones(2, dtype=np.float32))


def test_the_saute_switch_is_off_everywhere_and_its_configs_are_refused_where_it_does_not_apply():
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from wsr_ppo.run.config import ConfigError, settings

    def cfg(*overrides):
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            return OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=True)

    for exp in ("paper", "docking", "safe_docking", "domain_randomization", "smoke"):
        assert cfg(f"experiment={exp}")["algo"]["saute"] is None, exp
    s = settings(cfg("experiment=safe_docking", "algo=safe_docking_saute"))
    assert s.algo["saute"] == {"budget": 1.0, "unsafe_reward": -12.5} and s.algo["constraint"] is None
    for override, key in (("algo.saute.budget=0", "algo.saute.budget"), ("algo.saute.unsafe_reward=abc", "algo.saute.unsafe_reward"),
                          ("algo.history=40", "algo.saute"), ("+algo.saute.extra=1", "algo.saute")):
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            settings(cfg("experiment=safe_docking", "algo=safe_docking_saute", override))


def test_a_saute_actor_has_the_budget_input_and_a_short_run_resumes_bitwise(tmp_path):
    """The actor reads one more input; a run stopped and resumed logs what the uninterrupted run logs (the budget
    is per episode: nothing of it outlives an iteration)."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from wsr_ppo.run.train import CHECKPOINT, load_actor, train

    def cfg(run_dir):
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            c = compose(config_name="config", overrides=["experiment=safe_docking", "algo=safe_docking_saute", "total_episodes=12", "algo.batch_episodes=4",
                                                         "env.episode.max_steps=100", "env.episode.v0=-0.06", "eval.episodes=1", "checkpoint_every=1",
                                                         "progress=false", "update_processes=1", f"run_dir={run_dir}"])
        return OmegaConf.to_container(c, resolve=True)

    train(cfg(tmp_path / "full"))
    train(cfg(tmp_path / "cut"), stop_after_iterations=1)
    train({"resume": str(tmp_path / "cut")}, overrides=["resume"])
    for f in ("iterations.csv", "episodes.csv"):
        assert (tmp_path / "full" / f).read_bytes() == (tmp_path / "cut" / f).read_bytes(), f
    a, b = (torch.load(tmp_path / d / CHECKPOINT, weights_only=True) for d in ("full", "cut"))
    for part in ("actor", "critic"):
        assert all(torch.equal(a[part][k], b[part][k]) for k in a[part]), part
    assert "cost_critic" not in a  # plain PPO: no cost critic, no multiplier
    import csv

    rows = list(csv.DictReader(open(tmp_path / "full" / "iterations.csv")))
    ep = list(csv.DictReader(open(tmp_path / "full" / "episodes.csv")))
    assert len(rows) == 3 and all(0.0 <= float(r["charts/budget_kept"]) <= 1.0 and float(r["charts/episode_cost"]) >= 0.0 for r in rows)
    assert float(rows[0]["charts/episode_cost"]) > 1.0  # from 0.06 m/s, above the envelope: the untrained actor spends its budget
    for r in rows:  # the charts by hand from each episode's cost: its mean, and the share of episodes that kept the budget of 1
        c = np.array([float(e["cost"]) for e in ep if e["iteration"] == r["iteration"]])
        assert len(c) == 4 and float(r["charts/episode_cost"]) == pytest.approx(c.mean(), rel=1e-9)
        assert float(r["charts/budget_kept"]) == (c < 1.0).mean()
    assert {float(r["charts/budget_kept"]) for r in rows} - {0.0, 1.0}, rows  # a batch with both outcomes: the count is not all or nothing
    actor, s = load_actor(tmp_path / "full")
    assert actor.saute == {"budget": 1.0, "unsafe_reward": -12.5}
    first = next(m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear))
    assert first.in_features == 2 + 1 + 1  # x, v, the budget left, and the stop point feature
    assert not (tmp_path / "full" / "policy.ts").exists()  # the budget is the policy's state: no stateless export


def test_the_collector_refuses_the_budget_beside_the_plant_response_inputs():
    """The budget is the observation's last input; the plant-response inputs (and the drift feature that reads the
    last input) would take its place. wsr_ppo.run.config refuses the combination first, naming algo.saute."""
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.episodes import Collector
    from wsr_ppo.rollout.history import ResponseHistory

    p = load_preset("towing", **{"episode.max_steps": 10})
    backend = make_backend(p, 1, 0, 5.0, 30.0)
    try:
        with pytest.raises(ValueError, match=r"^saute: the safety budget does not combine with the plant-response inputs \(algo\.history\)$"):
            Collector(backend, 10, ResponseHistory(4, p.episode.dt, p.reward.v_max), saute=SafetyBudget(1.0, -1.0))
    finally:
        backend.close()


def test_the_ladders_learning_curve_row_of_a_saute_run_without_a_multiplier():
    """algo.saute alone logs each episode's cost but has no Lagrange multiplier: its learning_curves.csv row gets
    nan there, not a KeyError at the end of a held-out evaluation (round 21's first evaluation stopped on it)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("ladder_script", ROOT / "experiments" / "ladder.py")
    ladder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ladder)
    base = {"episodes": "30", "charts/episodic_return": "-5.5", "charts/success_rate": "0.5", "charts/policy_std": "0.9"}
    saute = ladder.curve_row("v", 1, {**base, "charts/episode_cost": "2.0", "charts/budget_kept": "0.5"})
    assert saute["episode_cost"] == 2.0 and np.isnan(saute["lagrange_multiplier"]) and saute["episodes"] == 30
    lag = ladder.curve_row("v", 1, {**base, "charts/episode_cost": "2.0", "charts/lagrange_multiplier": "1.5"})
    assert lag["lagrange_multiplier"] == 1.5
    assert "episode_cost" not in ladder.curve_row("v", 0, base)
