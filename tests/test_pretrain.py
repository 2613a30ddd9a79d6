"""Behaviour cloning before PPO (``algo.pretrain``, wsr_ppo/algos/pretrain.py): the returns to go by
hand, the teacher's rollouts (its noiseless labels, the DART noise, the actor's own inputs), the
regression, the switch (off by default, refused naming the key) and a cheap test that the clone
flies its teacher's trajectory."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from envs import ConfigError, load_preset
from envs.closed_loop import in_episode, run
from wsr_ppo import controllers
from wsr_ppo.algos.pretrain import _Recorder, pretrain_seed, regress, returns_to_go, teacher_data
from wsr_ppo.rollout.history import ResponseHistory
from wsr_ppo.run.config import settings

from test_trainer import ROOT

P = load_preset("towing").replace(**{"episode.max_steps": 400})  # 40 s: enough steps to read, one braking-curve solve for the file
TEACHER = {"kind": "envelope_load_cell", "margin": 0.83, "k": 0.6, "window": 40}
#: experiment=safe_docking reading the load cell as round 6's drift probes, from the cloned teacher
CLONED = ("experiment=safe_docking", "algo=safe_docking_cloned", "algo.history=40", "algo.history_pull=true", "algo.history_response=false",
          "algo.history_pull_scale=2.5e-4")


def _compose(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=False)


def _history():
    return ResponseHistory(40, P.episode.dt, P.reward.v_max, P.uuv.mass, response=False, pull_scale=2.5e-4)


def test_returns_to_go_by_hand_and_cut_at_each_episodes_end():
    r = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    valid = np.array([[True, True], [True, True], [True, False]])
    g = returns_to_go(r, valid, 0.5)
    np.testing.assert_array_equal(g[:, 0], [1 + 0.5 * 2 + 0.25 * 3, 2 + 0.5 * 3, 3])
    np.testing.assert_array_equal(g[:, 1], [1 + 0.5 * 2, 2, 0])  # the second episode ended after two steps


def test_without_noise_the_recorder_flies_the_teacher_and_labels_its_command():
    direct = run(P, controllers.make(TEACHER, P), 1)
    rec = _Recorder(controllers.make(TEACHER, P), P, _history(), 0.0, np.random.default_rng(0))
    out = run(P, rec, 1)
    np.testing.assert_array_equal(out["x"], direct["x"])
    labels = np.stack(rec.labels)[:, 0]
    np.testing.assert_allclose(labels, 2.0 * direct["force_cmd"][:, 0] / P.drive.force_max - 1.0, rtol=0, atol=1e-6)
    # the observations are the actor's: (x, v) / scale and the drift estimate of the same history
    h, obs = _history(), np.stack(rec.obs)[:, 0]
    scale = np.array([P.reward.x_max, P.reward.v_max])
    first = (np.array([[P.episode.x0, P.episode.v0]]) / scale).astype(np.float32)
    np.testing.assert_array_equal(obs[0], h.reset(first)[0])
    for t in (1, 57, 300):
        state = (np.array([[direct["x"][t - 1, 0], direct["v"][t - 1, 0]]]) / scale).astype(np.float32)
        # replay the ring to step t: commands and pulls of steps 0..t-1
        h.reset(first)
        for k in range(t):
            st = (np.array([[direct["x"][k, 0], direct["v"][k, 0]]]) / scale).astype(np.float32)
            got = h.step(np.array([labels[k]]), st, np.array([direct["arresting_force"][k, 0]]))
        np.testing.assert_array_equal(obs[t], got[0])
        np.testing.assert_array_equal(obs[t][:2], state[0])


def test_dart_noise_is_executed_but_the_labels_are_the_teachers_own():
    data_rec = _Recorder(controllers.make(TEACHER, P), P, _history(), 0.2, np.random.default_rng(1))
    out = run(P, data_rec, 4)
    valid = in_episode(out)
    labels = np.stack(data_rec.labels)
    executed = 2.0 * out["force_cmd"] / P.drive.force_max - 1.0
    free = valid & (np.abs(labels) < 0.4) & (np.abs(executed) < 0.999)  # neither side clipped
    noise = (executed - labels)[free]
    assert free.sum() > 200
    assert abs(noise.std() - 0.2) < 0.02 and abs(noise.mean()) < 0.02
    assert not np.allclose(out["x"], run(P, controllers.make(TEACHER, P), 4)["x"])  # the noise moved the UUV


def test_teacher_data_keeps_each_episodes_own_steps_and_its_returns():
    fast = {"kind": "constant", "force": 0.0}  # no braking, from 0.06 m/s: above the envelope, the episodes cost something
    p = P.replace(**{"episode.v0": -0.06})
    d = teacher_data(controllers.make(fast, p), p, _history(), 3, 0.1, 0.98, 7)
    out = run(p, _Recorder(controllers.make(fast, p), p, _history(), 0.1, np.random.default_rng(7)), 3, seed=7)
    valid = in_episode(out)
    assert d["labels"].shape == (valid.sum(),) and d["obs"].shape == (valid.sum(), 3) and (out["cost"][valid] > 0).sum() > 10
    np.testing.assert_allclose(d["returns"].numpy(), returns_to_go(out["reward"], valid, 0.98)[valid].astype(np.float32))
    np.testing.assert_allclose(d["cost_returns"].numpy(), returns_to_go(out["cost"], valid, 0.98)[valid].astype(np.float32))
    d999 = teacher_data(controllers.make(fast, p), p, _history(), 3, 0.1, 0.98, 7, cost_gamma=0.999)  # the cost's own discount
    np.testing.assert_array_equal(d999["returns"].numpy(), d["returns"].numpy())
    np.testing.assert_allclose(d999["cost_returns"].numpy(), returns_to_go(out["cost"], valid, 0.999)[valid].astype(np.float32))
    assert not np.allclose(d999["cost_returns"].numpy(), d["cost_returns"].numpy())
    assert pretrain_seed(0) != pretrain_seed(1) and pretrain_seed(0) == pretrain_seed(0)


def test_regress_starts_at_the_targets_mean_and_fits_a_line():
    torch.manual_seed(0)
    x = torch.linspace(-1, 1, 512)[:, None]
    y = 3.0 * x[:, 0] - 240.0
    net = torch.nn.Linear(1, 1)
    losses = regress(net, x, y, 40, 64, 0.05, torch.Generator().manual_seed(0))
    assert losses[-1] < 1e-3 < losses[0]
    assert abs(net.weight.item() - 3.0) < 0.02 and abs(net.bias.item() + 240.0) < 0.02


def test_the_switch_is_off_by_default_and_refused_naming_the_key():
    assert settings(_compose("experiment=safe_docking")).algo["pretrain"] is None
    on = settings(_compose(*CLONED))
    assert on.algo["pretrain"]["teacher"]["kind"] == "envelope_load_cell" and on.algo["pretrain"]["noise"] is None
    for bad, key in (("algo.pretrain.episodes=0", "algo.pretrain.episodes: must be >= 1"),
                     ("algo.pretrain.teacher.kind=pid", "algo.pretrain.teacher.kind: must be one of"),
                     ("algo.pretrain.teacher.margin=-1", "algo.pretrain.teacher.margin: must be"),
                     ("+algo.pretrain.extra=1", "algo.pretrain.extra: unknown key"),
                     ("algo.pretrain.noise=-0.1", "algo.pretrain.noise: must be >= 0")):
        with pytest.raises(ConfigError, match=f"^{key}"):
            settings(_compose(*CLONED, bad))
    with pytest.raises(ConfigError, match="^algo.pretrain: "):
        settings(_compose("experiment=gym", "algo.pretrain={teacher: {kind: constant}, episodes: 1, epochs: 1, minibatch: 1, lr: 1.0, noise: null}"))


def test_pretraining_moves_the_networks_only_and_is_seeded():
    from wsr_ppo.run.train import PPOAgent

    s = settings(_compose(*CLONED, "algo.pretrain.episodes=2", "algo.pretrain.epochs=1", "env.episode.max_steps=200"))
    agents = [PPOAgent(s) for _ in range(3)]
    before = {k: v.clone() for k, v in agents[0].actor.state_dict().items()}
    logs = [a.pretrain(torch.Generator().manual_seed(0)) for a in agents[:2]]
    a, b, fresh = agents
    assert logs[0] == logs[1] and logs[0]["pretrain/samples"] == 400 and logs[0]["pretrain/noise"] == pytest.approx(1.0)
    for net in ("actor", "critic", "cost_critic"):
        sa, sb, sf = (getattr(x, net).state_dict() for x in agents)
        assert all(torch.equal(sa[k], sb[k]) for k in sa), net
        assert any(not torch.equal(sa[k], sf[k]) for k in sa if k != "log_std"), net
    assert torch.equal(a.actor.log_std, before["log_std"])
    assert not a.opt_actor.state and not a.opt_critic.state and not a.opt_cost.state  # PPO's Adam starts fresh
    assert a.multiplier.value == 0.0


@pytest.mark.slow
def test_the_clone_flies_its_teachers_trajectory_on_the_nominal_plant():
    """30 teacher episodes of the nominal plant, 20 passes (8 leave it at rest 0.11 m out, outside the box): the cloned actor docks inside the envelope
    within 5% of the teacher's recovery time (a regression on wrong labels or wrong inputs cannot)."""
    from wsr_ppo.analysis.evaluation import episode_metrics, force_policy
    from wsr_ppo.run.train import PPOAgent

    s = settings(_compose(*CLONED, "algo.log_std_init=-1.5", "algo.pretrain.episodes=30", "scenario=nominal", "algo.pretrain.epochs=20", "env.scenario.x0_range=0",
                          "env.scenario.v0_range=0"))
    agent = PPOAgent(s)
    logs = agent.pretrain(torch.Generator().manual_seed(0))
    assert logs["pretrain/actor_mse"] < 0.02, logs
    p = load_preset("towing").replace(**{"episode.max_steps": 2000, "episode.terminate_on_success": False})
    clone, teacher = (episode_metrics(run(p, pol, 1), p, 0.001) for pol in (force_policy(agent.actor, p, True), controllers.make(s.algo["pretrain"]["teacher"], p)))
    assert clone["docked"][0] and clone["envelope_time_share"][0] <= 0.005 and clone["envelope_excess_mps"][0] <= 0.0005, clone
    assert abs(clone["recovery_time_s"][0] / teacher["recovery_time_s"][0] - 1) < 0.05, (clone["recovery_time_s"], teacher["recovery_time_s"])


@pytest.mark.slow
def test_a_cloned_run_stopped_and_resumed_equals_the_uninterrupted_run(tmp_path):
    """The cloning runs once, at the start of a fresh run: a resumed run does not clone again."""
    from wsr_ppo.run.train import CHECKPOINT, train

    def cfg(name):
        return OmegaConf.to_container(OmegaConf.create(_compose(*CLONED, "total_episodes=8", "algo.batch_episodes=4", "env.episode.max_steps=100",
                                                                "algo.pretrain.episodes=2", "algo.pretrain.epochs=1", "eval.episodes=1",
                                                                "checkpoint_every=1", "progress=false", "update_processes=1",  # test_critic_process.py
                                                                f"run_dir={tmp_path / name}")), resolve=True)

    train(cfg("full"))
    train(cfg("cut"), stop_after_iterations=1)
    train({"resume": str(tmp_path / "cut")}, overrides=["resume"])
    for f in ("iterations.csv", "episodes.csv"):
        assert (tmp_path / "full" / f).read_bytes() == (tmp_path / "cut" / f).read_bytes(), f
    a, b = (torch.load(tmp_path / d / CHECKPOINT, weights_only=True) for d in ("full", "cut"))
    for part in ("actor", "critic", "cost_critic"):
        assert all(torch.equal(a[part][k], b[part][k]) for k in a[part]), part
