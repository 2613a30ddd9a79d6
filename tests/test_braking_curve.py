"""The measured plant's braking curve as a policy input (``algo.braking_curve``, wsr_ppo/rollout/braking_curve.py):
its value against the load-cell tracker's reference, the rollout's third input, the evaluation reading the same
numbers as the rollout, and that the switch changes only what it says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from envs import load_preset
from envs.scenarios import nominal_dock_push
from wsr_ppo.controllers.envelope_load_cell import EnvelopeLoadCell
from wsr_ppo.rollout.braking_curve import BrakingCurveInput

ROOT = Path(__file__).resolve().parent.parent
COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "hydro.rel_water_speed": 0.1, "uuv.mass": 0.1}}


class _Constant(torch.nn.Module):
    """An actor whose every action is one constant (whatever its input's width), recording what it reads."""

    def __init__(self, a: float, saute=None):
        super().__init__()
        self.a, self.braking_curve, self.saute, self.seen = a, True, saute, []

    def sample(self, obs, generator=None):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)

    def mu(self, obs):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.a)


def _obs(p, x, v):
    return np.stack((np.asarray(x) / p.reward.x_max, np.asarray(v) / p.reward.v_max), axis=1).astype(np.float32)


def test_the_input_is_the_load_cell_trackers_reference_for_the_fitted_push():
    p = load_preset("towing")
    bc = BrakingCurveInput(p)
    x = np.array([-0.05, 0.0, 0.02, 0.1, 0.5, 1.3, 2.4, 2.5, 2.9])
    got = bc.reset(_obs(p, x, np.zeros(x.size)))  # the prior: the nominal plant
    tracker = EnvelopeLoadCell(p, margin=1.0)
    xf = _obs(p, x, np.zeros(x.size))[:, 0].astype(np.float64) * p.reward.x_max
    want = tracker.reference(xf, np.full(x.size, tracker.A_nom))[0] / p.reward.v_max
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
    assert got[0] == 0.0 and 0.5 < got[-1] <= 1.0 and np.all(np.diff(got[1:]) >= 0)  # 0 past the dock, rising with x
    # a plant that pushes 60 N less at the dock speed: the fitted push moves the curve as the tracker's A does
    bc.fit.push = lambda: np.full(x.size, nominal_dock_push(p) - 60.0)
    np.testing.assert_allclose(bc._value(_obs(p, x, np.zeros(x.size))), tracker.reference(xf, np.full(x.size, tracker.A_nom - 60.0))[0] / p.reward.v_max,
                               rtol=1e-12, atol=1e-15)
    assert (bc._value(_obs(p, x, np.zeros(x.size)))[3:-3] < want[3:-3]).all()  # it pushes less: brake earlier, slower


def _rollout(p, curve, a=-0.4, saute=None):
    from wsr_ppo.rollout.backends import make_backend
    from wsr_ppo.rollout.episodes import Collector

    backend = make_backend(p, 4, 0, 5.0, 30.0)
    try:
        ro = Collector(backend, p.episode.max_steps, saute=saute, braking_curve=BrakingCurveInput(p) if curve else None).collect(
            _Constant(a), 3, torch.Generator().manual_seed(0))
    finally:
        backend.close()
    return ro


def test_the_rollout_appends_the_curve_and_changes_nothing_else():
    p = load_preset("towing", **{"episode.max_steps": 300, **COMPOUND})
    ro, plain = _rollout(p, True), _rollout(p, False)
    torch.testing.assert_close(ro.obs[..., :2], plain.obs, rtol=0, atol=0)
    for k in ("actions", "rewards", "costs", "valid", "terminated", "truncated"):
        torch.testing.assert_close(getattr(ro, k), getattr(plain, k), rtol=0, atol=0)
    first, last = ro.obs[0, :, 2].numpy(), ro.obs[-1, :, 2].numpy()
    assert np.ptp(first) == 0.0  # the same start, the prior: one value
    assert np.ptp(last) > 1e-3  # the fit has read each plant
    assert plain.obs.shape[-1] == 2


def test_the_evaluation_reads_what_the_rollout_read():
    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import force_policy

    p = load_preset("towing", **{"episode.max_steps": 120, **COMPOUND})
    ro = _rollout(p, True)
    actor = _Constant(-0.4)
    pol = force_policy(actor, p)
    assert pol.reads_pull
    run(p, pol, 4, steps=ro.actions.shape[0], seed=3)
    seen = torch.stack(actor.seen)
    torch.testing.assert_close(seen, ro.obs[: seen.shape[0]], rtol=0, atol=0)
    actor.seen.clear()  # a second batch starts from the prior again
    run(p, pol, 4, steps=ro.actions.shape[0], seed=3)
    torch.testing.assert_close(torch.stack(actor.seen), seen, rtol=0, atol=0)


def test_with_saute_the_budget_left_comes_last_in_the_rollout_and_in_the_evaluation():
    from envs.closed_loop import run
    from wsr_ppo.algos.saute import SafetyBudget
    from wsr_ppo.analysis.evaluation import force_policy

    p = load_preset("towing", **{"episode.max_steps": 50, "episode.v0": -0.055, **COMPOUND})
    both, saute, curve = _rollout(p, True, saute=SafetyBudget(30.0, -7.0)), _rollout(p, False, saute=SafetyBudget(30.0, -7.0)), _rollout(p, True)
    torch.testing.assert_close(both.obs[..., :3], curve.obs, rtol=0, atol=0)  # x, v, curve
    torch.testing.assert_close(both.obs[..., 3], saute.obs[..., 2], rtol=0, atol=0)  # the budget left, as without the curve
    torch.testing.assert_close(both.rewards, saute.rewards, rtol=0, atol=0)
    assert both.obs[-1, :, 3].max() < 1.0  # the budget was spent: the case is not trivial
    actor = _Constant(-0.4, saute={"budget": 30.0, "unsafe_reward": -7.0})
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
        assert cfg(f"experiment={exp}")["algo"]["braking_curve"] is False, exp
    assert settings(cfg("experiment=safe_docking", "algo.braking_curve=true")).algo["braking_curve"] is True
    with_saute = settings(cfg("experiment=safe_docking", "algo=safe_docking_saute", "algo.braking_curve=true")).algo
    assert with_saute["braking_curve"] is True and with_saute["saute"] == {"budget": 1.0, "unsafe_reward": -12.5}
    for override in ("algo.history=40", "algo=safe_docking_residual", "algo.told_push=true"):
        with pytest.raises(ConfigError, match=r"algo\.braking_curve: the braking curve is the observation's third input"):
            settings(cfg("experiment=safe_docking", "algo.braking_curve=true", override))
    with pytest.raises(ConfigError, match=r"algo\.braking_curve"):
        settings(cfg("experiment=safe_docking", "algo.braking_curve=maybe"))
    with pytest.raises(ValueError, match="braking_curve: the braking curve's input is implemented without"):
        Collector(None, 10, told_push=169.0, braking_curve=object())


def test_an_actor_reading_the_curve_has_the_third_input_and_no_stateless_export(tmp_path):
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from wsr_ppo.run.train import load_actor, train

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        c = compose(config_name="config", overrides=["experiment=safe_docking", "algo.braking_curve=true", "total_episodes=8", "algo.batch_episodes=4",
                                                     "env.episode.max_steps=60", "eval.episodes=1", "progress=false", "update_processes=1",
                                                     f"run_dir={tmp_path / 'r'}"])
    train(OmegaConf.to_container(c, resolve=True))
    actor, _ = load_actor(tmp_path / "r")
    assert actor.braking_curve is True
    first = next(m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear))
    assert first.in_features == 2 + 1 + 1  # x, v, the braking curve, and the stop point feature
    assert not (tmp_path / "r" / "policy.ts").exists()


def test_inside_the_box_the_exit_variant_holds_each_curves_exit_speed_capped_by_the_envelope():
    from envs.reward import velocity_limit

    p = load_preset("towing")
    zero, exit_ = BrakingCurveInput(p), BrakingCurveInput(p, box="exit")
    x = np.array([0.0, 0.001, 0.01, 0.05, 0.09, 0.1, 0.2, 1.0, 2.5])
    o = _obs(p, x, np.zeros(x.size))
    z, e = zero.reset(o) * p.reward.v_max, exit_.reset(o) * p.reward.v_max
    inside = z == 0.0
    assert inside[:5].all() and not inside[5:].any()  # the curve ends at the box's edge (0.1 m)
    exit_speed = z[~inside][0]  # the curve's first speed outside the box, ~10 mm/s on the nominal plant
    xf = o[:, 0].astype(np.float64) * p.reward.x_max
    np.testing.assert_allclose(e[inside], np.minimum(exit_speed, velocity_limit(xf[inside], p.reward)), rtol=2e-2)
    assert e[0] == pytest.approx(p.reward.v_min) and e[2] > 0.9 * exit_speed  # the envelope's dock speed at the dock
    np.testing.assert_array_equal(e[~inside], z[~inside])  # outside the box the two are one curve
    with pytest.raises(ValueError, match="box: one of"):
        BrakingCurveInput(p, box="hold")


def test_the_uncapped_exit_variant_has_no_notch_at_the_dock():
    """box="exit": the cap v_limit(|x|) notches the input down to v_min at the dock and back up past it;
    "exit_uncapped" holds the exit speed through the crossing and equals "exit" wherever the cap does not bind."""
    from envs.reward import velocity_limit

    p = load_preset("towing")
    exit_, free = BrakingCurveInput(p, box="exit"), BrakingCurveInput(p, box="exit_uncapped")
    x = np.array([0.004, 0.002, 0.001, 0.0, -0.001, -0.002, -0.004, 0.01, 0.05, 0.09, 0.2, 1.0])
    o = _obs(p, x, np.zeros(x.size))
    e, f = exit_.reset(o) * p.reward.v_max, free.reset(o) * p.reward.v_max
    exit_speed = f[0]
    assert 0.008 < exit_speed < 0.012  # ~10 mm/s on the nominal plant
    np.testing.assert_allclose(f[:7], exit_speed, rtol=1e-6)  # flat through the crossing, both sides of the dock
    assert e[3] == pytest.approx(p.reward.v_min) and e[3] < 0.7 * exit_speed  # the notch: v_min at the dock
    assert e[0] == pytest.approx(e[6]) and e[1] == pytest.approx(e[5])  # symmetric in |x|
    xf = o[:, 0].astype(np.float64) * p.reward.x_max
    binds = velocity_limit(xf, p.reward) < f
    assert binds[:7].any() and not binds[7:].any()
    np.testing.assert_array_equal(e[~binds], f[~binds])  # the two differ only where the cap binds


def test_the_box_key_is_refused_without_the_curve_and_reaches_the_evaluation():
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.config import ConfigError, settings

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        bad = OmegaConf.to_container(compose(config_name="config", overrides=["experiment=safe_docking", "algo.braking_curve_box=exit"]), resolve=True)
        odd = OmegaConf.to_container(compose(config_name="config", overrides=["experiment=safe_docking", "algo.braking_curve=true",
                                                                               "algo.braking_curve_box=hold"]), resolve=True)
    with pytest.raises(ConfigError, match="algo.braking_curve_box: shapes the input of algo.braking_curve"):
        settings(bad)
    with pytest.raises(ConfigError, match="algo.braking_curve_box"):
        settings(odd)
    p = load_preset("towing", **{"episode.max_steps": 40})
    seen = {}
    for box in ("zero", "exit", "exit_uncapped"):
        actor = _Constant(-0.4)
        actor.braking_curve_box = box
        run(p, force_policy(actor, p), 2, seed=0, state={"x": np.full(2, 0.09), "v": np.zeros(2)})  # starts in the box
        seen[box] = actor.seen[0][:, 2].numpy()
    assert (seen["zero"] == 0).all() and (seen["exit"] > 0.15).all()
    np.testing.assert_array_equal(seen["exit_uncapped"], seen["exit"])  # at 0.09 m the cap does not bind
