"""The told push (``algo.told_push``: privileged, a diagnostic): the worker's push row against the plant's
constants by hand, the rollout's third input, the evaluation told the same numbers by envs.closed_loop.run,
and that the switch changes only what it says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from envs import ArrestingGearVectorEnv, load_preset
from envs.scenarios import dock_push, nominal_dock_push

ROOT = Path(__file__).resolve().parent.parent
COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "uuv.mass": 0.1}}


class _Constant(torch.nn.Module):
    """An actor whose every action is one constant (whatever its input's width), recording what it reads."""

    def __init__(self, a: float, told_push: bool = False):
        super().__init__()
        self.a, self.told_push, self.saute, self.seen = a, told_push, None, []

    def sample(self, obs, generator=None):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)

    def mu(self, obs):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)


def test_the_push_by_hand_and_the_nominal_unit():
    p = load_preset("towing")
    # F_P + b - c (u_w - v_min)^2 on the nominal plant: 1450 + 100 - 23200 x 0.244^2 N
    assert nominal_dock_push(p) == pytest.approx(168.7648, abs=1e-9)
    vals = {"hydro.thrust": np.array([1450.0, 1305.0]), "hydro.drag_coeff": np.array([23200.0, 25520.0]),
            "hydro.rel_water_speed": np.array([0.25, 0.25]), "hydro.bias": np.array([100.0, 100.0])}
    np.testing.assert_allclose(dock_push(p, vals), [168.7648, 1305.0 + 100.0 - 25520.0 * 0.244**2], rtol=1e-12)


@pytest.mark.parametrize("workers", [0, 2])
def test_the_worker_writes_each_plants_push_at_reset_and_the_steps_keep_it(workers):
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.worker import ROW

    p = load_preset("towing", **COMPOUND)
    backend = make_backend(p, 6, workers, 5.0, 60.0)
    try:
        backend.reset(4)
        push = backend.block[ROW["push"]].copy()
        backend.block[ROW["action"]] = 0.3
        for _ in range(5):
            backend.step()
        np.testing.assert_array_equal(backend.block[ROW["push"]], push)
    finally:
        backend.close()
    env = ArrestingGearVectorEnv(6, p, autoreset_mode="disabled")
    env.reset(seed=4)
    np.testing.assert_array_equal(push, dock_push(p, env.values))
    assert np.ptp(push) > 30.0  # the draws differ


def _rollout(p, told, a=-0.4, saute=None):
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.episodes import Collector

    backend = make_backend(p, 4, 0, 5.0, 30.0)
    try:
        actor = _Constant(a)
        ro = Collector(backend, p.episode.max_steps, saute=saute, told_push=nominal_dock_push(p) if told else None).collect(actor, 3, torch.Generator().manual_seed(0))
    finally:
        backend.close()
    return ro


def test_the_rollout_appends_the_told_push_and_changes_nothing_else():
    p = load_preset("towing", **{"episode.max_steps": 50, **COMPOUND})
    ro, plain = _rollout(p, True), _rollout(p, False)
    torch.testing.assert_close(ro.obs[..., :2], plain.obs, rtol=0, atol=0)
    for k in ("actions", "rewards", "costs", "valid", "terminated", "truncated"):
        torch.testing.assert_close(getattr(ro, k), getattr(plain, k), rtol=0, atol=0)
    env = ArrestingGearVectorEnv(4, p, autoreset_mode="disabled")
    env.reset(seed=3)
    want = (dock_push(p, env.values) / nominal_dock_push(p)).astype(np.float32)
    np.testing.assert_array_equal(ro.obs[..., 2].numpy(), np.broadcast_to(want, ro.obs.shape[:2]))  # every step, the episode's plant
    assert plain.obs.shape[-1] == 2 and np.ptp(want) > 0.1


def test_the_evaluation_is_told_what_the_rollout_read():
    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import force_policy

    p = load_preset("towing", **{"episode.max_steps": 50, **COMPOUND})
    ro = _rollout(p, True)
    actor = _Constant(-0.4, told_push=True)
    run(p, force_policy(actor, p), 4, steps=ro.actions.shape[0], seed=3)
    seen = torch.stack(actor.seen)
    torch.testing.assert_close(seen, ro.obs[: seen.shape[0]], rtol=0, atol=0)
    with pytest.raises(ValueError, match="algo.told_push: the policy reads each plant's push"):
        force_policy(actor, p)(np.array([2.5]), np.array([0.0]))  # called without closed_loop.run: nobody told it


def test_with_saute_the_budget_left_follows_the_push_in_the_rollout_and_in_the_evaluation():
    from envs.closed_loop import run
    from wsr_ppo.algos.saute import SafetyBudget
    from wsr_ppo.analysis.evaluation import force_policy

    p = load_preset("towing", **{"episode.max_steps": 50, "episode.v0": -0.055, **COMPOUND})
    both, saute, told = _rollout(p, True, saute=SafetyBudget(30.0, -7.0)), _rollout(p, False, saute=SafetyBudget(30.0, -7.0)), _rollout(p, True)
    torch.testing.assert_close(both.obs[..., :3], told.obs, rtol=0, atol=0)  # x, v, push
    torch.testing.assert_close(both.obs[..., 3], saute.obs[..., 2], rtol=0, atol=0)  # the budget left, as without the push
    torch.testing.assert_close(both.rewards, saute.rewards, rtol=0, atol=0)
    assert both.obs[-1, :, 3].max() < 1.0  # the budget was spent: the case is not trivial
    actor = _Constant(-0.4, told_push=True)
    actor.saute = {"budget": 30.0, "unsafe_reward": -7.0}
    run(p, force_policy(actor, p), 4, steps=both.actions.shape[0], seed=3)
    seen = torch.stack(actor.seen)
    torch.testing.assert_close(seen, both.obs[: seen.shape[0]], rtol=0, atol=0)


def test_the_switch_is_off_everywhere_and_refused_where_it_does_not_apply():
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from wsr_ppo.rollout.episodes import Collector
    from wsr_ppo.run.config import ConfigError, settings

    def cfg(*overrides):
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            return OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=True)

    for exp in ("paper", "docking", "safe_docking", "domain_randomization", "smoke"):
        assert cfg(f"experiment={exp}")["algo"]["told_push"] is False, exp
    assert settings(cfg("experiment=safe_docking", "algo.told_push=true")).algo["told_push"] is True
    told_saute = settings(cfg("experiment=safe_docking", "algo=safe_docking_saute", "algo.told_push=true")).algo
    assert told_saute["told_push"] is True and told_saute["saute"] == {"budget": 1.0, "unsafe_reward": -12.5}
    for override in ("algo.history=40", "algo=safe_docking_residual"):
        with pytest.raises(ConfigError, match=r"algo\.told_push: the told push is the observation's third input"):
            settings(cfg("experiment=safe_docking", "algo.told_push=true", override))
    with pytest.raises(ConfigError, match=r"algo\.told_push"):
        settings(cfg("experiment=safe_docking", "algo.told_push=maybe"))
    with pytest.raises(ValueError, match="told_push: the told push is implemented without algo.history and algo.residual"):
        Collector(None, 10, history=object(), told_push=169.0)


def test_a_told_actor_has_the_third_input_and_no_stateless_export(tmp_path):
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from wsr_ppo.run.train import load_actor, train

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        c = compose(config_name="config", overrides=["experiment=safe_docking", "algo.told_push=true", "total_episodes=8", "algo.batch_episodes=4",
                                                     "env.episode.max_steps=60", "eval.episodes=1", "progress=false", "update_processes=1",
                                                     f"run_dir={tmp_path / 'r'}"])
    train(OmegaConf.to_container(c, resolve=True))
    actor, _ = load_actor(tmp_path / "r")
    assert actor.told_push is True
    first = next(m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear))
    assert first.in_features == 2 + 1 + 1  # x, v, the told push, and the stop point feature
    assert not (tmp_path / "r" / "policy.ts").exists()
