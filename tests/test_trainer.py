"""The trainer: PPO update on fixed batches, ablation switches, workers, determinism, resume,
export, configs and the TensorBoard/CSV outputs."""

from __future__ import annotations

import csv
import json
import os
import re
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from envs import ArrestingGearVectorEnv, ConfigError, load_preset
from wsr_ppo.run import checkpoint
from wsr_ppo.run.config import settings
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.ppo import PPOSettings, make_batch, update
from wsr_ppo.rollout.backends import RolloutWorkerError, WorkerPool, make_backend
from wsr_ppo.rollout.episodes import Collector
from wsr_ppo.run.train import CHECKPOINT, load_actor, train
import forked  # tests/forked.py: an entry point in its own forked process

ROOT = Path(__file__).resolve().parent.parent
EXPERIMENTS = sorted(p.stem for p in (ROOT / "conf" / "experiment").glob("*.yaml"))
ALGOS = sorted(p.stem for p in (ROOT / "conf" / "algo").glob("*.yaml"))
SMOKE_KIND = {"smoke": "ppo", "smoke_sac": "sac"}  # the trainer whose update keys each smoke budget sets


def compose_cfg(*overrides: str):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


def smoke(tmp_path: Path, name: str, *overrides: str):
    cfg = compose_cfg("experiment=smoke", "progress=false", f"run_dir={tmp_path / name}", *overrides)
    return OmegaConf.to_container(cfg, resolve=True)


def read(path: Path) -> str:
    return path.read_text()


# ----------------------------------------------------------------------------- configs
@pytest.mark.parametrize("experiment", EXPERIMENTS)
@pytest.mark.parametrize("algo", ALGOS)
def test_every_experiment_and_algo_composes_and_validates(experiment, algo):
    cfg = compose_cfg(f"experiment={experiment}", f"algo={algo}")
    if (experiment == "gym") != (algo == "cleanrl"):  # fixed-length rollouts vs complete episodes: refused, naming the key
        with pytest.raises(ConfigError, match=r"^(algo|env|rollout)\.[a-z_.]+: |^total_(episodes|steps): "):
            settings(cfg)
        return
    if experiment in SMOKE_KIND and SMOKE_KIND[experiment] != cfg.algo.kind:  # a smoke budget names one trainer's keys
        key = {"ppo": "(update_epochs|num_minibatches)", "sac": "(learning_starts|batch_size)"}[SMOKE_KIND[experiment]]
        with pytest.raises(ConfigError, match=rf"^algo\.{key}: unknown key"):
            settings(cfg)
        return
    s = settings(cfg)
    assert s.algo["name"] == OmegaConf.to_container(compose_cfg(f"algo={algo}"))["algo"]["name"]  # an experiment never overrides the algo chosen beside it


def test_ablations_switch_exactly_their_terms():
    base = settings(compose_cfg())
    variants = {a: settings(compose_cfg(f"algo={a}")) for a in ("no_pbrs", "no_entropy", "vanilla_ppo")}
    assert base.env.reward.use_pbrs and base.ppo.ent_coef == 0.01
    expect = {"no_pbrs": (False, 0.01), "no_entropy": (True, 0.0), "vanilla_ppo": (False, 0.0)}
    for name, s in variants.items():
        assert (s.env.reward.use_pbrs, s.ppo.ent_coef) == expect[name], name
        # nothing else changes
        assert s.ppo == PPOSettings(**{**base.ppo.__dict__, "ent_coef": s.ppo.ent_coef})
        assert s.env == base.env.replace(**{"reward.use_pbrs": s.env.reward.use_pbrs})


def test_paper_experiment_is_table_4():
    s = settings(compose_cfg("experiment=paper"))
    assert s.num_iterations == 140 and s.algo["batch_episodes"] == 30
    assert (s.ppo.gamma, s.ppo.gae_lambda, s.ppo.update_epochs, s.ppo.clip_coef, s.ppo.ent_coef) == (0.98, 0.90, 10, 0.2, 0.01)
    assert (s.algo["actor_lr"], s.algo["critic_lr"]) == (3e-4, 1e-3)
    assert s.algo["actor_hidden"] == [128, 128] and s.algo["critic_hidden"] == [128, 64]
    assert s.env.episode.max_steps == 1000


@pytest.mark.parametrize("override,key", [
    ("algo.clip_coef=1.5", "algo.clip_coef"),
    ("algo.gamma=0", "algo.gamma"),
    ("algo.update_epochs=0", "algo.update_epochs"),
    ("algo.actor_lr=-1", "algo.actor_lr"),
    ("algo.batch_episodes=11", "total_episodes"),
    ("rollout.num_workers=-1", "rollout.num_workers"),
    ("rollout.num_workers=31", "rollout.num_workers"),
    ("algo.gamma=0.99", "env.reward.gamma"),
    ("seed=-2", "seed"),
    ("env.episode.dt=0", "env.episode.dt"),
    ("algo.normalize_advantages=3", "algo.normalize_advantages"),
])
def test_bad_values_name_the_key(override, key):
    with pytest.raises(ConfigError, match="^" + re.escape(key)):
        settings(compose_cfg(override))


def test_unknown_keys_are_refused_with_and_without_hydra(tmp_path):
    c = smoke(tmp_path, "r")
    c["algo"]["clip_coeff"] = 0.2
    with pytest.raises(ConfigError, match=r"algo\.clip_coeff: unknown key"):
        settings(c)
    with pytest.raises(Exception, match="clip_coeff"):
        compose_cfg("algo.clip_coeff=0.2")


@pytest.mark.slow
def test_bad_override_fails_on_the_command_line_before_any_work(tmp_path):
    run = tmp_path / "run"
    proc = forked.run("train", "experiment=smoke", "algo.clip_coef=2",
                      f"run_dir={run}", cwd=tmp_path)
    assert proc.returncode != 0 and "algo.clip_coef" in proc.stderr
    assert not (run / "config.yaml").exists()


# ----------------------------------------------------------------------------- PPO update
# the update on fixed batches: tests/test_ppo_update.py


def test_pbrs_off_removes_exactly_the_shaping_term():
    p_on = load_preset("towing")
    p_off = p_on.replace(**{"reward.use_pbrs": False})
    acts = np.random.default_rng(1).uniform(-1, 1, size=(300, 3, 1))
    envs = {k: ArrestingGearVectorEnv(3, p, autoreset_mode="disabled") for k, p in (("on", p_on), ("off", p_off))}
    for e in envs.values():
        e.reset(seed=0)
    for a in acts:
        (_, r_on, *_, i_on), (_, r_off, *_, i_off) = (envs[k].step(a) for k in ("on", "off"))
        assert np.all(i_off["r_pbrs"] == 0.0)
        np.testing.assert_allclose(r_on - i_on["r_pbrs"], r_off, rtol=0, atol=1e-12)


def test_ratio_is_one_on_the_first_minibatch_after_a_real_rollout():
    p = load_preset("towing", **{"episode.max_steps": 50})
    torch.manual_seed(0)
    actor, critic = Actor(), Critic()
    ro = Collector(make_backend(p, 4, 0), 50).collect(actor, 0, torch.Generator().manual_seed(0))
    s = PPOSettings(num_minibatches=4)
    b = make_batch(ro, actor, critic, s)
    m = update(actor, critic, torch.optim.Adam(actor.parameters(), lr=3e-4), torch.optim.Adam(critic.parameters(), lr=1e-3), b, s, torch.Generator().manual_seed(0))
    assert m["losses/first_ratio_dev"] < 1e-6
    assert len(b) == int(ro.lengths.sum()) == 200


@pytest.mark.parametrize("x0,ends", [(2.5, "truncated"), (0.05, "terminated")])
def test_make_batch_bootstraps_on_truncation_only(x0, ends):
    # x0 = 2.5 m: no episode ends before the 20-step limit (truncation); x0 = 0.05 m at rest:
    # the first step lands in the success box (termination)
    p = load_preset("towing", **{"episode.max_steps": 20, "episode.x0": x0})
    torch.manual_seed(0)
    actor, critic = Actor(), Critic()
    ro = Collector(make_backend(p, 2, 0), 20).collect(actor, 0, torch.Generator().manual_seed(0))
    T = ro.rewards.shape[0]
    assert getattr(ro, ends)[T - 1].all() and not getattr(ro, "terminated" if ends == "truncated" else "truncated").any()
    b = make_batch(ro, actor, critic, PPOSettings())
    with torch.no_grad():
        v = critic(ro.obs[:, 0])
    bootstrap = 0.98 * v[T] if ends == "truncated" else 0.0
    expect = ro.rewards[T - 1, 0] + bootstrap - v[T - 1]  # the last step's advantage is its delta
    assert b.advantages[(T - 1) * 2].item() == pytest.approx(float(expect), rel=1e-5, abs=1e-5)


# ----------------------------------------------------------------------------- workers
def test_workers_never_import_torch_and_match_in_process():
    p = load_preset("towing", **{"episode.max_steps": 30})
    outs = {}
    for w in (0, 3):
        be = make_backend(p, 5, w)
        try:
            if w:
                assert [i["torch_loaded"] for i in be.info] == [False] * 3
            torch.manual_seed(0)
            outs[w] = Collector(be, 30).collect(Actor(), 7, torch.Generator().manual_seed(0))
        finally:
            be.close()
    assert torch.equal(outs[0].obs, outs[3].obs) and torch.equal(outs[0].rewards, outs[3].rewards)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is not alive
        return f.read().split(")")[-1].split()[0] != "Z"


@pytest.mark.slow
@pytest.mark.parametrize("fault", ["kill", "hang"])
def test_a_dead_or_hung_worker_stops_the_pool_naming_it_and_leaves_no_orphans(fault):
    p = load_preset("towing")
    pool = WorkerPool(p, 6, 3, step_timeout_s=2.0)
    pids = [i["pid"] for i in pool.info]
    pool.reset(0)
    pool.step()
    os.kill(pids[1], signal.SIGKILL if fault == "kill" else signal.SIGSTOP)
    t0 = time.monotonic()
    with pytest.raises(RolloutWorkerError, match=r"rollout worker 1 \(pid \d+\)") as exc:
        for _ in range(10):
            pool.step()
    assert time.monotonic() - t0 < 10.0
    assert ("SIGKILL" in str(exc.value)) if fault == "kill" else ("hung" in str(exc.value))
    assert not any(_alive(pid) for pid in pids)


def test_a_worker_that_raises_reports_its_traceback():
    p = load_preset("towing")
    pool = WorkerPool(p, 4, 2)
    try:
        pool.reset(0)
        pool.block[0, 3] = np.nan  # non-finite action for env 3 (worker 1's slice)
        with pytest.raises(RolloutWorkerError, match=r"(?s)rollout worker 1 .*non-finite action"):
            pool.step()
    finally:
        pool.close()


# ----------------------------------------------------------------------------- runs
def _run_files(run: Path) -> dict[str, str]:
    return {name: read(run / name) for name in ("episodes.csv", "iterations.csv")}


def _weights(run: Path) -> dict[str, torch.Tensor]:
    """Every tensor of the run's checkpoint: weights, optimiser moments and steps, RNG state."""
    st = checkpoint.load(run / CHECKPOINT)
    out = {f"{n}.{k}": v for n in ("actor", "critic") for k, v in st[n].items()}
    for n in ("opt_actor", "opt_critic"):
        for pid, pstate in st[n]["state"].items():
            out.update({f"{n}.{pid}.{k}": v for k, v in pstate.items() if torch.is_tensor(v)})
    out["generator"] = st["generator"]
    return out


@pytest.mark.slow
def test_same_seed_gives_identical_runs_for_any_number_of_workers(tmp_path):
    # a randomised scenario (start states and plants differ per env): seeds keyed by a worker's
    # slice-local index would repeat environments; tests/test_seeding.py checks each start state
    random = ("scenario=compound", "env.scenario.x0_range=0.2", "env.scenario.v0_range=0.02")
    runs = {w: tmp_path / f"w{w}" for w in (0, 2, 4)}
    for w, run in runs.items():
        train(smoke(tmp_path, run.name, f"rollout.num_workers={w}", *random))
    ref_files, ref_w = _run_files(runs[0]), _weights(runs[0])
    for w in (2, 4):
        assert _run_files(runs[w]) == ref_files
        assert all(torch.equal(ref_w[k], v) for k, v in _weights(runs[w]).items())
    train(smoke(tmp_path, "seed1", "seed=1", *random))
    assert _run_files(tmp_path / "seed1") != ref_files


def _tb_scalars(run: Path, tag: str) -> list[tuple[int, float]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run / "tb"), purge_orphaned_data=True)
    acc.Reload()
    return [(e.step, e.value) for e in acc.Scalars(tag)]


@pytest.mark.slow
def test_resume_continues_exactly_like_an_uninterrupted_run(tmp_path):
    extra = ("total_episodes=16", "checkpoint_every=2")  # 4 iterations, checkpoints after 2 and 4
    full = train(smoke(tmp_path, "full", *extra))
    # stopped after 3 iterations: the checkpoint holds 2, the logs already hold 3
    part = train(smoke(tmp_path, "part", *extra), stop_after_iterations=3)
    assert part["stopped"] and checkpoint.load(tmp_path / "part" / CHECKPOINT)["iteration"] == 2
    assert len(read(tmp_path / "part" / "iterations.csv").splitlines()) == 1 + 3
    with pytest.raises(ConfigError, match="already holds a run"):
        train(smoke(tmp_path, "part", *extra))
    resumed = train({"resume": str(tmp_path / "part")})
    assert resumed["episodes"] == full["episodes"] == 16
    assert _run_files(tmp_path / "part") == _run_files(tmp_path / "full")
    wf, wp = _weights(tmp_path / "full"), _weights(tmp_path / "part")
    assert all(torch.equal(wf[k], wp[k]) for k in wf)
    assert json.dumps(resumed["eval_deterministic"]) == json.dumps(full["eval_deterministic"])  # nan-safe
    for tag in ("charts/episodic_return", "losses/value_loss"):  # unbroken curves: no duplicate steps
        assert _tb_scalars(tmp_path / "part", tag) == _tb_scalars(tmp_path / "full", tag)


def test_resume_of_a_missing_run_names_the_file(tmp_path):
    with pytest.raises(ConfigError, match="config.yaml does not exist"):
        train({"resume": str(tmp_path / "nothing")})


@pytest.mark.slow
def test_a_run_stopped_before_its_first_checkpoint_resumes_from_scratch(tmp_path):
    extra = ("total_episodes=16", "checkpoint_every=3")
    full = train(smoke(tmp_path, "full", *extra))
    train(smoke(tmp_path, "part", *extra), stop_after_iterations=2)  # logs for 2 iterations, no checkpoint
    assert not (tmp_path / "part" / CHECKPOINT).exists()
    resumed = train({"resume": str(tmp_path / "part")})
    assert resumed["episodes"] == full["episodes"]
    assert _run_files(tmp_path / "part") == _run_files(tmp_path / "full")


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:.*torch.jit.load.*:DeprecationWarning")
def test_run_outputs_tensorboard_tags_csv_and_exported_policy(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    summary = train(smoke(tmp_path, "run"))
    run = Path(summary["run_dir"])
    for name in ("config.yaml", "policy.ts", "learning_curve.png", "evaluation.png", "evaluation.csv", "summary.json", "episodes.csv"):
        assert (run / name).is_file(), name
    acc = EventAccumulator(str(run / "tb"))
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    for tag in ("charts/episodic_return", "charts/episodic_return_min", "charts/episodic_return_max", "charts/success_rate",
                "charts/recovery_time", "charts/SPS", "losses/policy_loss", "losses/value_loss", "losses/entropy",
                "losses/approx_kl", "losses/clipfrac", "losses/explained_variance", "charts/policy_std", "eval/success_rate"):
        assert tag in tags, tag
    assert "_hparams_/experiment" in acc.summary_metadata and "_hparams_/session_start_info" in acc.summary_metadata
    with open(run / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8 and set(rows[0]) >= {"return", "length", "success", "recovery_time"}

    # the TorchScript policy reproduces the checkpoint's deterministic actions (as forces)
    actor, s = load_actor(run)
    ts = torch.jit.load(str(run / "policy.ts"))
    state = torch.tensor(np.random.default_rng(0).uniform([-2.5, -0.3], [8.0, 0.3], size=(256, 2)), dtype=torch.float32)
    obs = state / torch.tensor([s.env.reward.x_max, s.env.reward.v_max])
    a, _ = actor.act(obs, deterministic=True)
    expect = (a[:, 0] + 1.0) * 0.5 * s.env.drive.force_max
    torch.testing.assert_close(ts(state), expect, rtol=0, atol=1e-3)


@pytest.mark.slow
def test_load_actor_refuses_a_checkpoint_of_another_architecture(tmp_path):
    train(smoke(tmp_path, "a"))
    st = checkpoint.load(tmp_path / "a" / CHECKPOINT)
    st["config"]["algo"]["actor_hidden"] = [64, 64]
    del st["format"]
    checkpoint.save(tmp_path / "b.pt", st)
    with pytest.raises(ValueError, match="does not match the actor"):
        load_actor(tmp_path / "b.pt")


@pytest.mark.slow
def test_a_short_training_run_improves_the_return(tmp_path):
    # Measured (seed 0, this config, 20 iterations of 10 full-length episodes; 2026-12-23): the batch
    # return rises from -7966 to -7615 (mean of the last 5 iterations, +351; seed 1: +429). The
    # same run with learning rates of 1e-12 (no learning) stays within -8019 ... -7948 and ends at -15:
    # +200 is far outside that noise and well below the learner's rise. (40 iterations rose +428, in
    # twice the time; the paper settings, 30 episodes per iteration, need ~1500 episodes.)
    c = smoke(tmp_path, "learn", "total_episodes=200", "algo.batch_episodes=10", "algo.update_epochs=10",
              "algo.num_minibatches=8", "env.episode.max_steps=1000", "eval.episodes=1", "checkpoint_every=100")
    train(c)
    with open(tmp_path / "learn" / "iterations.csv", newline="") as f:
        ret = [float(r["charts/episodic_return"]) for r in csv.DictReader(f)]
    assert len(ret) == 20
    assert np.mean(ret[-5:]) > ret[0] + 200.0, (ret[0], ret[-5:])


@pytest.mark.slow
def test_evaluate_entry_point_writes_the_trajectory(tmp_path):
    train(smoke(tmp_path, "run"))
    out = tmp_path / "eval"
    proc = forked.run("evaluate", f"checkpoint={tmp_path / 'run'}",
                      "env_overrides={episode.x0: 2.3}", f"out_dir={out}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    with open(out / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for col in ("x", "v", "force_cmd", "exit_tension", "valve_current", "load_pressure", "friction_force"):
        assert col in rows[0]
    assert abs(float(rows[0]["x"]) - 2.3) < 0.01 and (out / "trajectory.png").is_file()


@pytest.mark.parametrize("x0", [2.5, 0.05])  # truncated / terminated
def test_td_value_target_is_the_one_step_target_of_algorithm_1(x0):
    p = load_preset("towing", **{"episode.max_steps": 20, "episode.x0": x0})
    torch.manual_seed(0)
    actor, critic = Actor(), Critic()
    ro = Collector(make_backend(p, 2, 0), 20).collect(actor, 0, torch.Generator().manual_seed(0))
    b = make_batch(ro, actor, critic, PPOSettings(value_target="td"))
    with torch.no_grad():
        v = critic(ro.obs.reshape(-1, 2)).reshape(ro.obs.shape[:2])
    expect = ro.rewards + 0.98 * v[1:] * (~ro.terminated)
    torch.testing.assert_close(b.returns, expect[ro.valid])


@pytest.mark.slow
def test_seed_sweep_multirun_keeps_a_resolved_config_per_run(tmp_path):
    proc = forked.run("train", "-m", "experiment=smoke", "progress=false",
                      "seed=0,1", f"hydra.sweep.dir={tmp_path / 'sweep'}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    runs = sorted((tmp_path / "sweep").glob("*_wsr_e_ppo_seed*"))
    assert [r.name for r in runs] == ["0_wsr_e_ppo_seed0", "1_wsr_e_ppo_seed1"]
    for seed, run in enumerate(runs):
        assert OmegaConf.load(run / "config.yaml").seed == seed and (run / "policy.ts").is_file()


def test_launcher_configs_compose_when_their_plugins_are_installed():
    for plugin, launcher in (("hydra_plugins.hydra_joblib_launcher", "local_parallel"), ("hydra_plugins.hydra_submitit_launcher", "slurm")):
        pytest.importorskip(plugin)
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            cfg = compose(config_name="config", overrides=[f"hydra/launcher={launcher}"], return_hydra_config=True)
        assert "_target_" in cfg.hydra.launcher


@pytest.mark.slow
def test_onnx_export_gives_the_checkpoint_actions(tmp_path):
    pytest.importorskip("onnxscript")
    ort = pytest.importorskip("onnxruntime")
    train(smoke(tmp_path, "run", "onnx=true"))
    actor, s = load_actor(tmp_path / "run")
    path = tmp_path / "run" / "policy.onnx"
    state = np.random.default_rng(1).uniform([-2.5, -0.3], [8.0, 0.3], size=(64, 2)).astype(np.float32)
    (force,) = ort.InferenceSession(str(path)).run(None, {"state": state})
    a, _ = actor.act(torch.from_numpy(state) / torch.tensor([s.env.reward.x_max, s.env.reward.v_max]), deterministic=True)
    np.testing.assert_allclose(force, ((a[:, 0] + 1.0) * 0.5 * s.env.drive.force_max).numpy(), rtol=0, atol=1e-3)


def _is_worker_of(pid: int, parent: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            cmd = f.read()
    except (OSError, ValueError):
        return False
    return ppid == parent and b"wsr_ppo.rollout.worker" in cmd


@pytest.mark.slow
def test_if_exists_makes_a_sweep_re_entrant(tmp_path):
    extra = ("total_episodes=16", "checkpoint_every=2")
    train(smoke(tmp_path, "full", *extra))
    train(smoke(tmp_path, "part", *extra), stop_after_iterations=3)  # a job of a killed sweep
    again = train(smoke(tmp_path, "part", *extra, "if_exists=skip"))  # unfinished: resumed
    assert "skipped" not in again and _run_files(tmp_path / "part") == _run_files(tmp_path / "full")
    before = (tmp_path / "part" / "summary.json").read_text()
    skipped = train(smoke(tmp_path, "part", *extra, "if_exists=skip"))  # finished: left alone
    assert skipped["skipped"] and (tmp_path / "part" / "summary.json").read_text() == before
    with pytest.raises(ConfigError, match=r"if_exists: must be 'error', 'resume' or 'skip'"):
        train(smoke(tmp_path, "other", "if_exists=overwrite"))
