"""The residual policy (``algo.residual``, wsr_ppo/algos/residual.py): the composition by hand and its
bound, the untrained actor flies its base controller, the rollout and the evaluation compose the same,
and the switch (off by default, refused naming the key, no export of a correction as a policy)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from envs import ConfigError, load_preset
from envs.closed_loop import run
from wsr_ppo import controllers
from wsr_ppo.algos.networks import Actor
from wsr_ppo.algos.residual import Residual
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.rollout.backends import make_backend
from wsr_ppo.rollout.episodes import Collector
from wsr_ppo.rollout.history import ResponseHistory
from wsr_ppo.run.config import settings

from test_pretrain import _compose

P = load_preset("towing").replace(**{"episode.max_steps": 400})  # 40 s: through the bang phase into the braking curve
BASE = {"kind": "envelope_load_cell", "margin": 0.83, "k": 0.6, "window": 40}
SPEC = {"base": BASE, "scale": 0.25, "fade": 0.0}
RESIDUAL = ("experiment=safe_docking", "algo=safe_docking_residual")


class _Fixed:
    """A stand-in base controller: a fixed force [N], recording the pulls it is given."""

    reads_pull = True

    def __init__(self, force):
        self.force, self.pulls = np.asarray(force, dtype=float), []

    def reset(self, n):
        self.pulls.clear()

    def __call__(self, x, v, pull=None):
        self.pulls.append(pull)
        return self.force


def _residual(force, scale=0.25):
    r = Residual(SPEC | {"scale": scale}, P)
    r.base, r.reads_pull = _Fixed(force), True
    return r


def test_the_command_is_the_bases_plus_the_bounded_correction_by_hand():
    fmax = P.drive.force_max  # 1800 N
    r = _residual([900.0, 900.0, 900.0, 1800.0, 0.0])  # a_base = 0, 0, 0, 1, -1
    a = r.command(np.zeros(5), np.zeros(5), None, np.array([0.4, -3.0, 7.0, 0.5, -0.5]))
    # 0 + 0.25 * 0.4; the corrections clipped to +-1 before the scale; the sum clipped to [-1, 1]
    np.testing.assert_allclose(a, [0.1, -0.25, 0.25, 1.0, -1.0], rtol=0, atol=1e-15)
    assert fmax == 1800.0


def test_the_fade_scales_the_bound_by_the_distance_to_the_dock_by_hand():
    r = Residual(SPEC | {"scale": 0.5, "fade": 0.125}, P)  # fade in m
    r.base, r.reads_pull = _Fixed(np.full(6, 900.0)), True  # a_base = 0
    x = np.array([0.0, 0.025, -0.0625, 0.125, -0.3, 2.5])  # m: the dock, 1/5 and 1/2 of the fade, its edge, beyond
    np.testing.assert_allclose(r.bound(x), [0.0, 0.1, 0.25, 0.5, 0.5, 0.5], rtol=0, atol=1e-15)
    a = r.command(x, np.zeros(6), None, np.full(6, 1.0))
    np.testing.assert_allclose(a, [0.0, 0.1, 0.25, 0.5, 0.5, 0.5], rtol=0, atol=1e-15)  # at the dock the base alone
    off = _residual(np.full(6, 900.0), scale=0.5)  # fade 0 (the default): the scale everywhere, the dock included
    assert off.bound(x) == 0.5 and (off.command(x, np.zeros(6), None, np.full(6, 1.0)) == 0.5).all()


def test_the_actors_output_moves_the_force_by_at_most_the_bound():
    r = _residual(np.full(1000, 700.0), scale=0.25)
    u = np.random.default_rng(0).normal(0.0, 10.0, 1000)
    force = (r.command(np.zeros(1000), np.zeros(1000), None, u) + 1.0) * 0.5 * P.drive.force_max
    assert np.abs(force - 700.0).max() == pytest.approx(0.125 * P.drive.force_max)  # +-225 N, reached by the clipped u


def _zero_actor(**kw):
    torch.manual_seed(0)
    actor = Actor(obs_dim=3, history=40, history_pull=True, history_response=False, history_pull_scale=2.5e-4, residual=SPEC, **kw)
    last = [m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear)][-1]
    with torch.no_grad():
        last.weight.zero_(), last.bias.zero_()
    return actor


def test_the_untrained_actor_flies_its_base_controller():
    p = P.replace(**{"scenario.perturb": {"hydro.bias": 0.3, "uuv.mass": 0.1}})
    base = run(p, controllers.make(BASE, p), 6, seed=3)
    ours = run(p, force_policy(_zero_actor(), p), 6, seed=3)
    np.testing.assert_allclose(ours["force_cmd"], base["force_cmd"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(ours["x"], base["x"], rtol=0, atol=1e-9)


def test_a_correction_changes_the_trajectory_within_its_bound():
    actor = _zero_actor()
    with torch.no_grad():
        [m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear)][-1].bias.fill_(0.6)
    base = run(P, controllers.make(BASE, P), 1)
    ours = run(P, force_policy(actor, P), 1)
    shift = (ours["force_cmd"] - base["force_cmd"])[:, 0]
    i = int(np.argmax(np.abs(shift) > 1e-9))  # up to here the states and the base's commands are the same
    assert i > 0 and (base["force_cmd"][:i, 0] == P.drive.force_max).all()  # the bang phase: the +135 N clipped away
    assert shift[i] == pytest.approx(min(0.25 * 0.6 * 0.5 * P.drive.force_max, P.drive.force_max - base["force_cmd"][i, 0]))
    assert not np.allclose(ours["x"], base["x"])


def test_the_rollout_composes_as_the_evaluation_on_the_measured_state_and_pull():
    p = P.replace(**{"episode.max_steps": 120, "scenario.perturb": {"hydro.bias": 0.3}})
    actor = _zero_actor(log_std_init=-30.0)  # the samples are the mean (sigma ~ 1e-13)
    with torch.no_grad():
        last = [m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear)][-1]
        last.weight.normal_(0.0, 0.02), last.bias.fill_(-0.5)  # a correction that varies, below the bang phase's full force
    h = ResponseHistory(40, p.episode.dt, p.reward.v_max, p.uuv.mass, response=False, pull_scale=2.5e-4)
    ro = Collector(make_backend(p, 3, 0), 120, h, Residual(SPEC, p)).collect(actor, 11, torch.Generator().manual_seed(0))
    ev = run(p, force_policy(actor, p), 3, seed=11)
    T = ro.lengths.max()
    x = ro.obs[1 : T + 1, :, 0].numpy().astype(np.float64) * p.reward.x_max
    np.testing.assert_allclose(x, ev["x"][:T], rtol=0, atol=1e-5)  # float32 observations [m]
    base = run(p, controllers.make(BASE, p), 3, seed=11)
    assert (ev["force_cmd"] < base["force_cmd"] - 100.0).mean() > 0.9  # the correction acted


def test_a_stateful_base_and_a_history_actor_restart_with_each_batch_in_the_rollout_and_the_evaluation():
    """KEDT+PID keeps an integrator per environment (its reset(n) sizes it): the rollout and the evaluation reset
    the base with their batch's size, and a history actor's inputs with it, so a second batch flies as the first."""
    kedt = {"kind": "kedt_pid", "v_c": 0.04, "x_b": 1.5, "kp": 1.0e5, "ki": 1.0e4, "kd": 1.0e5, "tf": 0.5}
    p = P.replace(**{"episode.max_steps": 60})
    spec = SPEC | {"base": kedt}
    torch.manual_seed(0)
    actor = Actor(obs_dim=4, history=5, residual=spec)  # 2 response inputs: x, v, mean acceleration, mean command
    policy = force_policy(actor, p)
    first, second, other = run(p, policy, 3, seed=5), run(p, policy, 3, seed=5), run(p, policy, 2, seed=6)
    np.testing.assert_array_equal(first["force_cmd"], second["force_cmd"])  # the history and the integrator restarted
    assert other["force_cmd"].shape[1] == 2
    h = ResponseHistory(5, p.episode.dt, p.reward.v_max)
    ro = Collector(make_backend(p, 3, 0), 60, h, Residual(spec, p)).collect(actor, 5, torch.Generator().manual_seed(0))
    assert ro.actions.shape[1] == 3 and torch.isfinite(ro.rewards).all()
    plain = force_policy(Actor(residual=spec), p)  # no history: a plain function under the residual, nothing of its own to reset
    np.testing.assert_array_equal(run(p, plain, 2, seed=5)["force_cmd"], run(p, plain, 2, seed=5)["force_cmd"])


def test_the_base_reads_no_pull_on_an_episodes_first_step_and_the_last_steps_after():
    p = P.replace(**{"episode.max_steps": 20})
    res = _residual(np.full(2, 900.0))
    torch.manual_seed(0)
    actor = Actor(residual=SPEC, log_std_init=-30.0)  # (x, v) only; its samples ~ its mean
    with torch.no_grad():
        [m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear)][-1].bias.fill_(0.0)
        [m for m in actor.mu.modules() if isinstance(m, torch.nn.Linear)][-1].weight.zero_()
    Collector(make_backend(p, 2, 0), 20, None, res).collect(actor, 0, torch.Generator().manual_seed(0))
    pulls = res.base.pulls
    assert pulls[0] is None and len(pulls) == 20
    out = run(p, controllers.make({"kind": "constant", "force": 900.0}, p), 2, seed=0)
    np.testing.assert_allclose(np.stack(pulls[1:3]), out["arresting_force"][:2], rtol=1e-6)  # the same plant under ~900 N at first


def test_the_switch_is_off_by_default_and_on_in_the_residual_config():
    assert settings(_compose()).algo["residual"] is None
    assert settings(_compose("experiment=safe_docking")).algo["residual"] is None
    a = settings(_compose(*RESIDUAL)).algo
    assert a["residual"]["base"]["kind"] == "envelope_load_cell" and a["residual"]["scale"] == 0.25
    assert a["residual"]["fade"] == 0.0  # off: the bound is the scale everywhere (rounds 13-15)
    assert (a["history"], a["history_pull"], a["history_response"]) == (40, True, False)
    assert a["constraint"]["cost_advantages"] == "standardize" and a["constraint"]["cost_gamma"] == 0.999  # round 9's algorithm


@pytest.mark.parametrize("override, key", [
    ("algo.residual.scale=0", "algo.residual.scale"),
    ("algo.residual.scale=3", "algo.residual.scale"),
    ("algo.residual.base.kind=pid", "algo.residual.base.kind"),
    ("algo.residual.base.margin=2", "algo.residual.base.margin"),
    ("+algo.residual.bound=1", "algo.residual.bound"),
    ("algo.residual.fade=-0.1", "algo.residual.fade"),
    ("algo.residual.fade=null", "algo.residual.fade"),
    ("algo.pretrain={teacher: {kind: constant, force: 900.0}, episodes: 4, epochs: 1, minibatch: 64, lr: 0.001, noise: null}", "algo.residual"),
])
def test_bad_residual_settings_are_refused_naming_the_key(override, key):
    with pytest.raises(ConfigError, match=f"^{key}"):
        settings(_compose(*RESIDUAL, override))


def test_a_residual_run_trains_evaluates_and_exports_no_correction_as_a_policy(tmp_path, capsys):
    from wsr_ppo.run.cli import load_actor
    from wsr_ppo.run.train import train

    cfg = _compose(*RESIDUAL, "total_episodes=8", "algo.batch_episodes=4", "env.episode.max_steps=100", "eval.episodes=2",
                   "update_processes=1", "progress=false", "onnx=true", "validation=null", f"run_dir={tmp_path / 'r'}")
    out = train(OmegaConf.to_container(OmegaConf.create(cfg), resolve=True))
    run_dir = tmp_path / "r"
    assert not (run_dir / "policy.ts").exists() and not (run_dir / "policy.onnx").exists()
    assert "policy.ts / policy.onnx: not written" in capsys.readouterr().out
    summary = json.loads((run_dir / "summary.json").read_text())
    actor, s = load_actor(run_dir)
    assert actor.residual == s.algo["residual"] and out["iterations"] == 2
    p = s.env
    det = run(p, force_policy(actor, p), 2, seed=s.eval["seed"])
    assert np.isfinite(det["x"]).all() and summary["eval_deterministic"]["episodes"] == 2
