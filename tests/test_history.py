"""algo.history: the plant-response inputs (wsr_ppo/rollout/history.py) against hand computation,
the same numbers in the rollout and in every evaluation, and a switch that changes only the inputs."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from envs import load_preset
from envs.closed_loop import run
from test_trainer import ROOT
from wsr_ppo.algos.networks import Actor
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.rollout.backends import make_backend
from wsr_ppo.rollout.episodes import Collector
from wsr_ppo.rollout.history import ACCEL_SCALE, ResponseHistory
from wsr_ppo.rollout.worker import ROW
from wsr_ppo.run.config import ConfigError, settings

P = load_preset("towing")


def _obs(x, v):
    return np.array([[x / 2.5, v / 0.05]], dtype=np.float32)


def test_inputs_are_the_mean_acceleration_and_the_mean_clipped_command_by_hand():
    h = ResponseHistory(2, 0.1, 0.05)  # W = 2 steps of 0.1 s
    first = h.reset(_obs(2.5, 0.0))
    np.testing.assert_array_equal(first, [[1.0, 0.0, 0.0, -1.0]])  # padded: the first velocity, a = -1 (no force)
    # step 1: command 0.5, v -> -0.002 m/s; the window still holds v0 twice: (-0.002 - 0) / 0.2 s = -0.01 m/s^2
    out = h.step(np.array([0.5]), _obs(2.4, -0.002))
    np.testing.assert_allclose(out[0], [2.4 / 2.5, -0.04, -0.01 / ACCEL_SCALE, (0.5 - 1.0) / 2], rtol=1e-5)
    # step 2: command 3 (clipped to 1), v -> -0.006: the window is (v0, v1, v2), (-0.006 - 0) / 0.2 = -0.03 m/s^2
    out = h.step(np.array([3.0]), _obs(2.3, -0.006))
    np.testing.assert_allclose(out[0, 2:], [-0.03 / ACCEL_SCALE, (0.5 + 1.0) / 2], rtol=1e-5)
    # step 3: command -2 (clipped to -1), v -> -0.007: the oldest is now v1: (-0.007 + 0.002) / 0.2 = -0.025
    out = h.step(np.array([-2.0]), _obs(2.2, -0.007))
    np.testing.assert_allclose(out[0, 2:], [-0.025 / ACCEL_SCALE, (1.0 - 1.0) / 2], rtol=1e-5)
    with pytest.raises(ValueError, match="window"):
        ResponseHistory(0, 0.1, 0.05)


def test_a_window_of_one_step_reads_the_last_step_alone():
    h = ResponseHistory(1, 0.1, 0.05)
    np.testing.assert_array_equal(h.reset(_obs(2.5, 0.0)), [[1.0, 0.0, 0.0, -1.0]])
    np.testing.assert_allclose(h.step(np.array([0.4]), _obs(2.5, -0.001))[0, 2:], [-0.01 / ACCEL_SCALE, 0.4], rtol=1e-5)  # -0.001 / 0.1 s
    np.testing.assert_allclose(h.step(np.array([-0.2]), _obs(2.5, -0.003))[0, 2:], [-0.02 / ACCEL_SCALE, -0.2], rtol=1e-5)  # -0.002 / 0.1 s


def test_reading_the_cable_adds_the_drift_estimate_by_hand():
    """algo.history_pull: accel + mean pull / m over the same window, in ACCEL_SCALE units."""
    h = ResponseHistory(2, 0.1, 0.05, mass=450e3)
    np.testing.assert_array_equal(h.reset(_obs(2.5, 0.0)), [[1.0, 0.0, 0.0, -1.0, 0.0]])  # the pull is padded with 0
    # step 1: pull 900 N over the window (900, 0): 450 N / 450 t = 0.001 m/s^2; accel -0.01 -> drift -0.009
    out = h.step(np.array([0.5]), _obs(2.4, -0.002), np.array([900.0]))
    np.testing.assert_allclose(out[0], [2.4 / 2.5, -0.04, -0.01 / ACCEL_SCALE, -0.25, -0.009 / ACCEL_SCALE], rtol=1e-5)
    # step 2: (900, 1800): 0.003 m/s^2; accel -0.03 -> -0.027
    out = h.step(np.array([3.0]), _obs(2.3, -0.006), np.array([1800.0]))
    np.testing.assert_allclose(out[0, 2:], [-0.03 / ACCEL_SCALE, 0.75, -0.027 / ACCEL_SCALE], rtol=1e-5)
    # step 3: the oldest pull leaves with the oldest velocity: (1800, 0): 0.002; accel -0.025 -> -0.023
    out = h.step(np.array([-2.0]), _obs(2.2, -0.007), np.array([0.0]))
    np.testing.assert_allclose(out[0, 2:], [-0.025 / ACCEL_SCALE, 0.0, -0.023 / ACCEL_SCALE], rtol=1e-5)
    assert (ResponseHistory(3, 0.1, 0.05).inputs, h.inputs) == (2, 3)
    with pytest.raises(ValueError, match="^pull"):
        h.step(np.array([0.0]), _obs(2.2, -0.007))
    with pytest.raises(ValueError, match="^pull"):
        ResponseHistory(2, 0.1, 0.05).step(np.array([0.0]), _obs(2.2, -0.007), np.array([0.0]))
    with pytest.raises(ValueError, match="^mass"):
        ResponseHistory(2, 0.1, 0.05, mass=0.0)
    assert ResponseHistory(2, 0.1, 0.05, mass=0.5).mass == 0.5  # any mass > 0 kg
    # each environment of a batch reads its own pull: 900 N and 0 N over a 1-step window, the same response
    two = ResponseHistory(1, 0.1, 0.05, mass=450e3)
    two.reset(np.repeat(_obs(2.5, 0.0), 2, axis=0))
    out = two.step(np.array([0.0, 0.0]), np.repeat(_obs(2.5, -0.001), 2, axis=0), np.array([900.0, 0.0]))
    np.testing.assert_allclose(out[:, 4], [(-0.01 + 0.002) / ACCEL_SCALE, -0.01 / ACCEL_SCALE], rtol=1e-5)


def test_without_the_response_inputs_the_drift_estimate_is_the_only_one():
    both, alone = ResponseHistory(2, 0.1, 0.05, mass=450e3), ResponseHistory(2, 0.1, 0.05, mass=450e3, response=False)
    assert alone.inputs == 1
    np.testing.assert_array_equal(alone.reset(_obs(2.5, 0.0)), both.reset(_obs(2.5, 0.0))[:, [0, 1, 4]])
    for a, x, v, f in ((0.5, 2.4, -0.002, 900.0), (3.0, 2.3, -0.006, 1800.0), (-2.0, 2.2, -0.007, 0.0)):
        np.testing.assert_array_equal(alone.step(np.array([a]), _obs(x, v), np.array([f])),
                                      both.step(np.array([a]), _obs(x, v), np.array([f]))[:, [0, 1, 4]])
    with pytest.raises(ValueError, match="^response"):
        ResponseHistory(2, 0.1, 0.05, response=False)


def test_the_pull_scale_divides_the_drift_estimate_only():
    """algo.history_pull_scale: the drift estimate in units of pull_scale [m/s^2], every other input as before."""
    base = ResponseHistory(2, 0.1, 0.05, mass=450e3)
    scaled = ResponseHistory(2, 0.1, 0.05, mass=450e3, pull_scale=2.5e-4)
    np.testing.assert_array_equal(scaled.reset(_obs(2.5, 0.0)), base.reset(_obs(2.5, 0.0)))
    for a, x, v, f in ((0.5, 2.4, -0.002, 900.0), (3.0, 2.3, -0.006, 1800.0)):
        b, s = base.step(np.array([a]), _obs(x, v), np.array([f])), scaled.step(np.array([a]), _obs(x, v), np.array([f]))
        np.testing.assert_array_equal(s[:, :4], b[:, :4])
        np.testing.assert_allclose(s[:, 4], 4.0 * b[:, 4], rtol=1e-6)
    # by hand, the first step above: accel -0.01 m/s^2 + 450 N / 450 t = -0.009 m/s^2, in units of 0.25 mm/s^2
    fresh = ResponseHistory(2, 0.1, 0.05, mass=450e3, pull_scale=2.5e-4, response=False)
    fresh.reset(_obs(2.5, 0.0))
    np.testing.assert_allclose(fresh.step(np.array([0.5]), _obs(2.4, -0.002), np.array([900.0]))[0], [0.96, -0.04, -0.009 / 2.5e-4], rtol=1e-5)
    default = ResponseHistory(2, 0.1, 0.05, mass=450e3, pull_scale=ACCEL_SCALE)
    default.reset(_obs(2.5, 0.0))
    base.reset(_obs(2.5, 0.0))
    np.testing.assert_array_equal(default.step(np.array([0.5]), _obs(2.4, -0.002), np.array([900.0])),
                                  base.step(np.array([0.5]), _obs(2.4, -0.002), np.array([900.0])))  # bitwise
    for bad in (0.0, -1e-3):
        with pytest.raises(ValueError, match="^pull_scale must be > 0"):
            ResponseHistory(2, 0.1, 0.05, mass=450e3, pull_scale=bad)


def test_the_window_mean_velocity_is_each_environments_own_by_hand():
    """mean_velocity: the mean of each environment's W + 1 velocities [m/s] (the load-cell tracker's v_bar)."""
    h = ResponseHistory(2, 0.1, 0.05, mass=450e3)
    h.reset(np.vstack((_obs(2.5, -0.01), _obs(2.5, -0.03))))
    np.testing.assert_allclose(h.mean_velocity(), [-0.01, -0.03], rtol=1e-6)
    h.step(np.zeros(2), np.vstack((_obs(2.4, -0.02), _obs(2.4, -0.04))), np.zeros(2))
    np.testing.assert_allclose(h.mean_velocity(), [(-0.01 * 2 - 0.02) / 3, (-0.03 * 2 - 0.04) / 3], rtol=1e-6)


def test_the_drift_estimate_is_the_plants_own_drift_on_the_true_plant():
    """Physics: dv/dt = (H(v) - F_arrest) / m, so on the nominal plant (the observer's mass is the
    true one) the estimate is the window's mean H(v) / m, whatever the cable does."""
    from wsr_ppo.controllers.model import PlantModel

    p = P.replace(**{"episode.max_steps": 400, "episode.terminate_on_success": False})
    forces = np.tile([1800.0, 1800.0, 900.0, 300.0], 100)  # a pull that changes under the window
    k = iter(forces)
    h = ResponseHistory(20, p.episode.dt, p.reward.v_max, mass=p.uuv.mass)
    out = run(p, lambda x, v: np.full(np.shape(x), next(k)), 1, steps=400)
    obs = lambda t: np.stack((out["x"][t] / 2.5, out["v"][t] / 0.05), 1)  # noqa: E731
    h.reset(np.array([[1.0, 0.0]]))
    est = [h.step(np.array([0.0]), obs(t), out["arresting_force"][t])[0, 4] for t in range(400)]
    H = PlantModel.nominal(p).hydro(out["v"][:, 0]) / p.uuv.mass / ACCEL_SCALE
    late = slice(100, 400)  # the window is full and the UUV moves (no stiction)
    assert (np.abs(out["v"][late, 0]) > 0.005).all() and np.ptp(H[late]) > 0.05  # H(v) changes with the speed
    want = np.convolve(H, np.ones(20) / 20)[: len(H)]  # the window's mean of H(v_t) / m (one step's lag: at most dt)
    np.testing.assert_allclose(np.array(est)[late], want[late], atol=0.02 * np.abs(H[late]).max())


def test_the_rollout_stores_the_inputs_of_its_own_observations_and_clipped_actions():
    p = P.replace(**{"episode.max_steps": 30, "scenario.perturb": {"uuv.mass": 0.1}})
    torch.manual_seed(0)
    actor = Actor(obs_dim=4, history=3)
    ro = Collector(make_backend(p, 3, 0), 30, ResponseHistory(3, p.episode.dt, p.reward.v_max)).collect(actor, 5, torch.Generator().manual_seed(0))
    obs, act = ro.obs.numpy(), ro.actions.numpy()[:, :, 0]
    assert obs.shape == (31, 3, 4)
    h = ResponseHistory(3, p.episode.dt, p.reward.v_max)
    want = [h.reset(obs[0, :, :2])] + [h.step(act[t], obs[t + 1, :, :2]) for t in range(30)]
    np.testing.assert_array_equal(obs, np.stack(want))
    assert (np.abs(act) > 1).any()  # some samples were clipped: the history held the env's command


def test_the_rollout_reads_the_pull_of_each_step_it_took():
    p = P.replace(**{"episode.max_steps": 30, "scenario.perturb": {"uuv.mass": 0.1}})
    torch.manual_seed(0)
    actor = Actor(obs_dim=5, history=3, history_pull=True)
    ro = Collector(make_backend(p, 3, 0), 30, ResponseHistory(3, p.episode.dt, p.reward.v_max, p.uuv.mass)).collect(actor, 5, torch.Generator().manual_seed(0))
    obs, act = ro.obs.numpy(), ro.actions.numpy()[:, :, 0]
    env = make_backend(p, 3, 0)  # the same draws, stepped with the same actions: the pulls the rollout read
    env.reset(5)
    pulls = []
    for t in range(30):
        env.block[ROW["action"]] = act[t]
        env.step()
        pulls.append(env.block[ROW["arresting_force"]].copy())
    assert (np.ptp(np.array(pulls), axis=0) > 0).all()
    h = ResponseHistory(3, p.episode.dt, p.reward.v_max, p.uuv.mass)
    want = [h.reset(obs[0, :, :2])] + [h.step(act[t], obs[t + 1, :, :2], pulls[t]) for t in range(30)]
    np.testing.assert_array_equal(obs, np.stack(want))


class _Recorder(torch.nn.Module):
    """An actor that records its inputs and commands a fixed sequence of actions."""

    def __init__(self, actions, history):
        super().__init__()
        self.actions, self.history, self.seen = list(actions), history, []

    def mu(self, obs):
        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), float(self.actions[len(self.seen) - 1]))


def test_force_policy_feeds_the_actor_the_inputs_of_the_trajectory_and_restarts_on_reset():
    p = P.replace(**{"episode.max_steps": 12, "episode.terminate_on_success": False})
    acts = [0.2, 1.5, -0.3, 0.0, 0.9, -1.2] * 2
    actor = _Recorder(acts, 4)
    pol = force_policy(actor, p)
    x0, v0 = np.array([2.5, 2.0, 1.5]), np.array([0.0, -0.01, -0.02])
    out = run(p, pol, 3, state={"x": x0, "v": v0})
    x, v = out["x"], out["v"]
    h = ResponseHistory(4, p.episode.dt, p.reward.v_max)
    o = lambda t: np.stack(((x[t - 1] if t else x0) / 2.5, (v[t - 1] if t else v0) / 0.05), 1).astype(np.float32)  # noqa: E731
    want = [h.reset(o(0))] + [h.step(np.full(3, np.float32(acts[t]), dtype=np.float64), o(t + 1)) for t in range(11)]  # the actor acts in float32
    np.testing.assert_array_equal(np.stack([s.numpy() for s in actor.seen]), np.stack(want))
    np.testing.assert_allclose(out["force_cmd"][:, 0], (np.clip(acts, -1, 1) + 1) * 900.0)
    actor.seen, actor.actions = [], acts + acts
    run(p, pol, 3, steps=1, state={"x": x0, "v": v0})  # reset: a new episode's padding
    np.testing.assert_array_equal(actor.seen[0].numpy(), want[0])
    actor.seen = []
    fresh = force_policy(actor, p)  # called without a reset: its first call starts the episodes too
    fresh(x0, v0)
    fresh(x0, v0)
    np.testing.assert_array_equal(actor.seen[0].numpy(), want[0])
    assert actor.seen[1][:, 3].tolist() == pytest.approx([(np.float32(0.2) - 3.0) / 4] * 3)  # the first command joins the 4-step window
    actor.seen = []
    fresh(x0[:2], v0[:2])  # another batch size: a new batch, padded again
    np.testing.assert_array_equal(actor.seen[0].numpy(), want[0][:2])


def test_force_policy_passes_the_pull_of_the_step_just_taken():
    p = P.replace(**{"episode.max_steps": 12, "episode.terminate_on_success": False})
    acts = [0.2, 1.5, -0.3, 0.0, 0.9, -1.2] * 2
    actor = _Recorder(acts, 4)
    actor.history_pull = True
    pol = force_policy(actor, p)
    assert pol.reads_pull and not force_policy(_Recorder(acts, 4), p).reads_pull
    x0, v0 = np.array([2.5, 2.0, 1.5]), np.array([0.0, -0.01, -0.02])
    out = run(p, pol, 3, state={"x": x0, "v": v0})
    x, v, f = out["x"], out["v"], out["arresting_force"]
    assert (f[:4] > 0).all()
    h = ResponseHistory(4, p.episode.dt, p.reward.v_max, p.uuv.mass)
    o = lambda t: np.stack(((x[t - 1] if t else x0) / 2.5, (v[t - 1] if t else v0) / 0.05), 1).astype(np.float32)  # noqa: E731
    want = [h.reset(o(0))] + [h.step(np.full(3, np.float32(acts[t]), dtype=np.float64), o(t + 1), f[t]) for t in range(11)]
    np.testing.assert_array_equal(np.stack([s.numpy() for s in actor.seen]), np.stack(want))


def _compose(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=False)


def test_the_switch_is_off_by_default_and_adds_two_inputs_to_every_network_only():
    from wsr_ppo.run.train import PPOAgent, build, response_history

    base = settings(_compose("experiment=safe_docking"))
    hist = settings(_compose("experiment=safe_docking", "algo.history=10"))
    assert base.algo["history"] is None and response_history(base) is None
    a0, c0, *_ = build(base)
    a1, c1, *_ = build(hist)
    assert (a0.history, a1.history) == (0, 10)
    assert (a0.mu[1].in_features, a1.mu[1].in_features, c1.v[1].in_features) == (3, 5, 5)  # + the stop point
    assert sum(q.numel() for q in a1.parameters()) - sum(q.numel() for q in a0.parameters()) == 2 * 128
    assert PPOAgent(hist).cost_critic.v[1].in_features == 5
    assert response_history(hist).window == 10
    assert not hasattr(force_policy(a0, base.env), "reset") and hasattr(force_policy(a1, hist.env), "reset")
    # the stop-point feature reads x and v of the longer observation: 5 inputs into the MLP, and it runs
    out = run(hist.env, force_policy(a1, hist.env), 2, steps=3)
    assert out["force_cmd"].shape == (3, 2) and np.isfinite(out["force_cmd"]).all()
    d = {k: v for k, v in hist.cfg["algo"].items() if base.cfg["algo"].get(k) != v}
    assert d == {"history": 10}
    for bad in ("algo.history=-1", "algo.history=1.5"):
        with pytest.raises(ConfigError, match=r"algo\.history"):
            settings(_compose("experiment=safe_docking", bad))
    with pytest.raises(ConfigError, match=r"algo\.history"):
        settings(_compose("experiment=gym", "algo.history=4"))


def test_the_pull_switch_is_off_by_default_adds_one_input_and_needs_a_window():
    from wsr_ppo.run.train import PPOAgent, build, response_history

    hist = settings(_compose("experiment=safe_docking", "algo.history=10"))
    pull = settings(_compose("experiment=safe_docking", "algo.history=10", "algo.history_pull=true"))
    assert hist.algo["history_pull"] is False and response_history(hist).mass is None
    assert response_history(pull).mass == pull.env.uuv.mass == 450e3 and response_history(pull).inputs == 3
    a0, *_ = build(hist)
    a1, c1, *_ = build(pull)
    assert (a0.history_pull, a1.history_pull) == (False, True)
    assert (a1.mu[1].in_features, c1.v[1].in_features, PPOAgent(pull).cost_critic.v[1].in_features) == (6, 6, 6)
    assert sum(q.numel() for q in a1.parameters()) - sum(q.numel() for q in a0.parameters()) == 128
    assert force_policy(a1, pull.env).reads_pull
    out = run(pull.env, force_policy(a1, pull.env), 2, steps=3)
    assert np.isfinite(out["force_cmd"]).all()
    assert {k: v for k, v in pull.cfg["algo"].items() if hist.cfg["algo"].get(k) != v} == {"history_pull": True}
    with pytest.raises(ConfigError, match=r"algo\.history_pull: .*algo\.history >= 1"):
        settings(_compose("experiment=safe_docking", "algo.history_pull=true"))
    with pytest.raises(ConfigError, match=r"algo\.history_pull"):
        settings(_compose("experiment=safe_docking", "algo.history=10", "algo.history_pull=1"))
    alone = settings(_compose("experiment=safe_docking", "algo.history=10", "algo.history_pull=true", "algo.history_response=false"))
    assert hist.algo["history_response"] is True and response_history(alone).inputs == 1
    a2, c2, *_ = build(alone)
    assert (a2.history_response, a2.mu[1].in_features, c2.v[1].in_features) == (False, 4, 4)
    assert {k: v for k, v in alone.cfg["algo"].items() if pull.cfg["algo"].get(k) != v} == {"history_response": False}
    assert run(alone.env, force_policy(a2, alone.env), 2, steps=3)["force_cmd"].shape == (3, 2)
    with pytest.raises(ConfigError, match=r"algo\.history_response: false leaves algo\.history no input"):
        settings(_compose("experiment=safe_docking", "algo.history=10", "algo.history_response=false"))
    on = PPOAgent(settings(_compose("experiment=safe_docking", "algo.history=10", "algo.history_pull=true", "algo.history_zero_init=true")))
    first = next(k for k in on.actor.state_dict() if k.endswith("weight"))
    assert (on.actor.state_dict()[first][:, 2:5] == 0).all() and (on.actor.state_dict()[first][:, 5:] != 0).all()


def test_the_pull_scale_switch_reaches_the_rollout_the_evaluation_and_nothing_else():
    from wsr_ppo.run.train import PPOAgent, response_history

    alone = settings(_compose("experiment=safe_docking", "algo.history=40", "algo.history_pull=true", "algo.history_response=false"))
    scaled = settings(_compose("experiment=safe_docking", "algo.history=40", "algo.history_pull=true", "algo.history_response=false",
                               "algo.history_pull_scale=2.5e-4"))
    assert alone.algo["history_pull_scale"] == 1.0e-3 and response_history(alone)._pull_gain == 1.0
    assert {k: v for k, v in scaled.cfg["algo"].items() if alone.cfg["algo"].get(k) != v} == {"history_pull_scale": 2.5e-4}
    assert response_history(scaled)._pull_gain == pytest.approx(4.0)
    agent = PPOAgent(scaled)
    assert agent.actor.history_pull_scale == 2.5e-4 and agent.actor.mu[1].in_features == 4
    # the evaluation builds the actor's own scale: the inputs it feeds are the rollout's
    p = scaled.env.replace(**{"episode.max_steps": 12, "episode.terminate_on_success": False})
    rec = _Recorder([0.3] * 20, 40)
    rec.history_pull, rec.history_response, rec.history_pull_scale = True, False, 2.5e-4
    run(p, force_policy(rec, p), 1, steps=12)
    unscaled = _Recorder([0.3] * 20, 40)
    unscaled.history_pull, unscaled.history_response = True, False
    run(p, force_policy(unscaled, p), 1, steps=12)
    got, base = torch.cat(rec.seen), torch.cat(unscaled.seen)
    torch.testing.assert_close(got[:, :2], base[:, :2])
    torch.testing.assert_close(got[:, 2], 4.0 * base[:, 2])
    assert base[1:, 2].abs().min() > 0
    for bad, what in (("algo.history_pull_scale=0", r"algo\.history_pull_scale: must be > 0"),
                      ("algo.history_pull_scale=-1e-3", r"algo\.history_pull_scale: must be > 0")):
        with pytest.raises(ConfigError, match=what):
            settings(_compose("experiment=safe_docking", "algo.history=40", "algo.history_pull=true", bad))
    with pytest.raises(ConfigError, match=r"^algo\.history_pull_scale: scales the drift estimate of algo\.history_pull"):
        settings(_compose("experiment=safe_docking", "algo.history=40", "algo.history_pull_scale=2.5e-4"))
    with pytest.raises(ConfigError, match=r"^algo\.history_pull_scale: scales"):
        settings(_compose("experiment=safe_docking", "algo.history_pull=false", "algo.history_pull_scale=2.5e-4"))


def _history_actor():
    torch.manual_seed(0)
    actor = Actor(obs_dim=4, history=10)
    with torch.no_grad():
        actor.mu[-1].weight.mul_(100.0)  # away from 0: the scaling shows
    return actor


#: [x m, v m/s, mean acceleration m/s^2, mean command N] and what the actor reads of them
STATE = torch.tensor([[2.0, -0.03, -0.0004, 450.0], [0.5, -0.01, 0.0002, 0.0]])
NORM = torch.stack((STATE[:, 0] / 2.5, STATE[:, 1] / 0.05, STATE[:, 2] / ACCEL_SCALE, STATE[:, 3] / 900.0 - 1.0), 1)


@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
def test_the_exported_policy_takes_the_physical_inputs(tmp_path):
    from wsr_ppo.run.export import export_torchscript

    actor = _history_actor()
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    want = ((actor.mu(NORM).clamp(-1, 1)[:, 0] + 1) * 900.0).detach()
    torch.testing.assert_close(ts(STATE), want)
    torch.testing.assert_close(ts(STATE[0]), want[0])


@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
def test_an_actor_without_the_response_inputs_exports_as_before(tmp_path):
    """An actor without a ``history`` attribute (SAC's) takes the two-number state."""
    from wsr_ppo.algos.sac import SquashedGaussianActor
    from wsr_ppo.run.export import export_torchscript

    torch.manual_seed(0)
    actor = SquashedGaussianActor()
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    want = ((actor.mu(STATE[:, :2] / torch.tensor([2.5, 0.05])).clamp(-1, 1)[:, 0] + 1) * 900.0).detach()
    torch.testing.assert_close(ts(STATE[:, :2]), want)


@pytest.mark.slow
def test_the_onnx_export_takes_the_same_four_inputs(tmp_path):
    ort = pytest.importorskip("onnxruntime")
    pytest.importorskip("onnxscript")
    from wsr_ppo.run.export import export_onnx

    actor = _history_actor()
    (force,) = ort.InferenceSession(str(export_onnx(actor, P, tmp_path / "policy.onnx"))).run(None, {"state": STATE.numpy()})
    np.testing.assert_allclose(force, ((actor.mu(NORM).clamp(-1, 1)[:, 0] + 1) * 900.0).detach().numpy(), atol=1e-3)


#: + the drift estimate [m/s^2]
STATE5 = torch.cat((STATE, torch.tensor([[0.0003], [-0.0001]])), 1)
NORM5 = torch.cat((NORM, STATE5[:, 4:5] / ACCEL_SCALE), 1)


@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
@pytest.mark.parametrize("response", [True, False])
def test_the_exported_policy_reading_the_pull_takes_its_physical_inputs(tmp_path, response):
    """Five inputs [x, v, accel, command, drift]; without the response inputs three [x, v, drift]."""
    from wsr_ppo.run.export import export_torchscript

    cols = [0, 1, 2, 3, 4] if response else [0, 1, 4]
    torch.manual_seed(0)
    actor = Actor(obs_dim=len(cols), history=10, history_pull=True, history_response=response)
    with torch.no_grad():
        actor.mu[-1].weight.mul_(100.0)
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    want = ((actor.mu(NORM5[:, cols]).clamp(-1, 1)[:, 0] + 1) * 900.0).detach()
    torch.testing.assert_close(ts(STATE5[:, cols]), want)
    torch.testing.assert_close(ts(STATE5[1, cols]), want[1])


@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
def test_the_exported_policy_divides_the_drift_estimate_by_the_runs_pull_scale(tmp_path):
    from wsr_ppo.run.export import export_torchscript

    torch.manual_seed(0)
    actor = Actor(obs_dim=3, history=40, history_pull=True, history_response=False, history_pull_scale=2.5e-4)
    with torch.no_grad():
        actor.mu[-1].weight.mul_(100.0)
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    norm = torch.cat((NORM5[:, :2], STATE5[:, 4:5] / 2.5e-4), 1)
    torch.testing.assert_close(ts(STATE5[:, [0, 1, 4]]), ((actor.mu(norm).clamp(-1, 1)[:, 0] + 1) * 900.0).detach())


@pytest.mark.filterwarnings("ignore:.*torch.jit:DeprecationWarning")
def test_a_history_actor_without_the_load_cell_attributes_exports_four_inputs(tmp_path):
    """An actor saved before history_pull / history_response existed reads the response, not the pull."""
    from wsr_ppo.run.export import export_torchscript

    actor = _history_actor()
    del actor.history_pull, actor.history_response
    ts = torch.jit.load(str(export_torchscript(actor, P, tmp_path / "policy.ts")))
    torch.testing.assert_close(ts(STATE), ((actor.mu(NORM).clamp(-1, 1)[:, 0] + 1) * 900.0).detach())


@pytest.mark.slow
@pytest.mark.parametrize("response", [True, False])
def test_the_onnx_export_reading_the_pull_takes_the_same_inputs(tmp_path, response):
    ort = pytest.importorskip("onnxruntime")
    pytest.importorskip("onnxscript")
    from wsr_ppo.run.export import export_onnx

    cols = [0, 1, 2, 3, 4] if response else [0, 1, 4]
    torch.manual_seed(0)
    actor = Actor(obs_dim=len(cols), history=10, history_pull=True, history_response=response)
    with torch.no_grad():
        actor.mu[-1].weight.mul_(100.0)
    (force,) = ort.InferenceSession(str(export_onnx(actor, P, tmp_path / "policy.onnx"))).run(None, {"state": STATE5[:, cols].numpy()})
    np.testing.assert_allclose(force, ((actor.mu(NORM5[:, cols]).clamp(-1, 1)[:, 0] + 1) * 900.0).detach().numpy(), atol=1e-3)


def test_a_run_saved_before_the_key_existed_resumes_under_the_same_group_overrides(tmp_path):
    """Its config.yaml lacks algo.history (and other later keys); composed again, the experiment
    sets them at the values such runs had: no change, so if_exists=skip resumes it. A real change is refused."""
    from wsr_ppo.run.resume import resolve

    cfg = _compose("experiment=safe_docking", f"run_dir={tmp_path}", "if_exists=skip")
    old = {**cfg, "algo": {k: v for k, v in cfg["algo"].items() if k not in ("history", "features", "ortho_init")}}
    old["algo"]["features"] = "stop_point"  # the experiment's own value, saved
    del old["update_processes"]
    (tmp_path / "config.yaml").write_text(OmegaConf.to_yaml(old))
    c, state = resolve(cfg, overrides=["experiment", "run_dir", "if_exists"])
    assert state == {} and c["resume"] == str(tmp_path) and c["algo"]["history"] is None and c["algo"]["ortho_init"] is True
    with pytest.raises(ConfigError, match=r"algo\.history: cannot be changed"):
        resolve(_compose("experiment=safe_docking", f"run_dir={tmp_path}", "if_exists=skip", "algo.history=10"),
                overrides=["experiment", "algo.history", "run_dir", "if_exists"])


def test_zero_init_starts_every_network_blind_to_the_response_and_changes_nothing_else():
    from wsr_ppo.run.train import PPOAgent

    on = PPOAgent(settings(_compose("experiment=safe_docking", "algo.history=40", "algo.history_zero_init=true")))
    off = PPOAgent(settings(_compose("experiment=safe_docking", "algo.history=40")))
    for name in ("actor", "critic", "cost_critic"):
        a, b = getattr(on, name).state_dict(), getattr(off, name).state_dict()
        first = next(k for k in a if k.endswith("weight"))  # the first Linear (the stop-point feature has no weights)
        assert (a[first][:, 2:4] == 0).all() and (b[first][:, 2:4] != 0).all()
        assert torch.equal(a[first][:, :2], b[first][:, :2]) and torch.equal(a[first][:, 4:], b[first][:, 4:])
        assert all(torch.equal(a[k], b[k]) for k in a if k != first)
    assert settings(_compose("experiment=safe_docking")).algo["history_zero_init"] is False
