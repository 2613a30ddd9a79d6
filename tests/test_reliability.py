"""Reliability, each guarantee shown by injecting its fault: kills and resume, worker faults,
bad input, non-finite numbers, sweeps with a failing job, and simulator finiteness."""

from __future__ import annotations

import csv
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import torch
from hypothesis import HealthCheck, given, settings as hsettings, strategies as st
from omegaconf import OmegaConf

from envs import ArrestingGearVectorEnv, load_preset
from envs.params import PERTURBABLE
from wsr_ppo.run import checkpoint
from wsr_ppo.run.train import CHECKPOINT, train

from test_trainer import _alive, _is_worker_of, _run_files, _weights, smoke
import forked  # tests/forked.py: an entry point in its own forked process

pytestmark = pytest.mark.slow  # subprocesses and trainings: the whole file is left out of `make test-fast`

ROOT = Path(__file__).resolve().parent.parent
TRAIN = [sys.executable, str(ROOT / "experiments" / "train.py")]
FAULTY_TRAIN = [sys.executable, str(ROOT / "tests" / "fault_injection.py")]
# 15 iterations of 4 episodes of up to 300 steps: long enough to be killed at chosen points. Two epochs of two
# minibatches: what is checked is the bytes after kills and resumes, not learning, and Table 4's 10 x 32 small
# minibatch steps were 87% of each run's training (18.6 of 21.4 s; the kill test 62 s in the suite, 2026-12-24)
KILLABLE = ("experiment=smoke", "progress=false", "total_episodes=60", "checkpoint_every=3", "env.episode.max_steps=300",
            "eval.episodes=2", "algo.update_epochs=2", "algo.num_minibatches=2")


def _rows(path: Path) -> int:
    try:
        return max(0, len(path.read_text().splitlines()) - 1)
    except FileNotFoundError:
        return 0


def _wait_for(cond, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        if time.monotonic() > deadline:
            raise TimeoutError
        time.sleep(0.005)


def _checkpoint_is_whole(run: Path) -> int | None:
    """The iteration of the run's checkpoint (None if there is none); loading proves it whole."""
    return checkpoint.load(run / CHECKPOINT)["iteration"] if (run / CHECKPOINT).exists() else None


# ----------------------------------------------------------------------------- kill and resume
def test_a_run_killed_at_random_points_and_during_a_checkpoint_write_resumes_to_the_uninterrupted_result(tmp_path):
    full, run = tmp_path / "full", tmp_path / "run"
    assert forked.run("train", *KILLABLE, f"run_dir={full}", cwd=tmp_path).returncode == 0
    rng = random.Random(6)
    kill_rows = sorted(rng.sample(range(1, 14), 3))  # three points, by iterations logged, and one mid-write
    kills = [("rows", r) for r in kill_rows[:1]] + [("write", 2)] + [("rows", r) for r in kill_rows[1:]]
    last_iteration = -1
    for n, (kind, at) in enumerate(kills):
        args = [f"run_dir={run}"] if n == 0 else [f"resume={run}"]
        env = dict(os.environ, WSR_FAULT_WRITE=str(at) if kind == "write" else "0", WSR_FAULT_MARKER=str(tmp_path / "marker"))
        proc = subprocess.Popen([*FAULTY_TRAIN, *KILLABLE, *args], cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            if kind == "write":
                _wait_for(lambda: (tmp_path / "marker").exists())
                tmp_file = Path((tmp_path / "marker").read_text())
                assert tmp_file.exists()  # killed between the temporary file and the rename
            else:
                _wait_for(lambda: _rows(run / "iterations.csv") >= at or proc.poll() is not None)
        finally:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
        assert proc.returncode == -signal.SIGKILL, f"kill {n} came too late: the run had finished"
        it = _checkpoint_is_whole(run)  # never half-written
        assert it is None or it >= last_iteration
        last_iteration = it if it is not None else last_iteration
        if kind == "write":
            (tmp_path / "marker").unlink()
    assert forked.run("train", f"resume={run}", cwd=tmp_path).returncode == 0
    assert not list((run / "checkpoints").glob("*.tmp"))  # the cut write's leftover is cleaned
    assert _run_files(run) == _run_files(full)
    wf, wr = _weights(full), _weights(run)
    assert all(torch.equal(wf[k], wr[k]) for k in wf)
    summaries = [json.loads((d / "summary.json").read_text()) for d in (run, full)]
    for sm in summaries:
        del sm["run_dir"], sm["train_time_s"], sm["train_time_split_s"]  # the only entries allowed to differ: where and how long
    assert json.dumps(summaries[0]) == json.dumps(summaries[1])


# ----------------------------------------------------------------------------- worker faults
@pytest.mark.parametrize("fault,sig,cause", [
    ("killed", signal.SIGKILL, r"it died.* \[killed by signal SIGKILL\]"),
    ("hanging", signal.SIGSTOP, r"no answer to '(step|reset)' within 5 s \(hung\?\)"),
    ("raising", None, r"it raised(.|\n)*RuntimeError: injected fault"),  # worker 1 raises on its first step once the trigger file exists
])
def test_a_faulty_worker_stops_training_within_10_s_naming_it_keeping_the_checkpoint(tmp_path, fault, sig, cause):
    run = tmp_path / "run"
    trigger = tmp_path / "fault"  # the fault's moment is the test's: the clock starts when it is injected, however slow the machine
    env = dict(os.environ, WSR_PPO_WORKER_FAULT=f"2:{trigger}" if sig is None else "")  # worker 1 owns envs 2-3
    proc = subprocess.Popen([*TRAIN, "experiment=smoke", "progress=false", "rollout.num_workers=2", "total_episodes=4000",
                             "checkpoint_every=1", f"run_dir={run}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path, env=env)
    try:
        _wait_for(lambda: _rows(run / "iterations.csv") >= 2)
        workers = sorted(int(d) for d in os.listdir("/proc") if d.isdigit() and _is_worker_of(int(d), proc.pid))
        assert len(workers) == 2
        t0 = time.monotonic()
        if sig is not None:
            os.kill(workers[1], sig)
        else:
            trigger.touch()
        _, err = proc.communicate(timeout=10)
        assert time.monotonic() - t0 < 10.0
    finally:
        proc.kill()
    assert proc.returncode != 0
    assert re.search(r"rollout worker 1 \(pid \d+\) failed: " + cause, err), err[-3000:]
    assert not any(_alive(pid) for pid in workers)
    assert _checkpoint_is_whole(run) >= 1


# ----------------------------------------------------------------------------- bad input
def _bad_inputs(tmp_path: Path) -> list[tuple[list[str], str]]:
    good = tmp_path / "good"
    train(smoke(tmp_path, "good"))
    corrupt, foreign = tmp_path / "corrupt", tmp_path / "foreign"
    for d in (corrupt, foreign):
        shutil.copytree(good, d)
    (corrupt / CHECKPOINT).write_bytes(b"not a checkpoint")
    cfg = OmegaConf.load(foreign / "config.yaml")
    cfg.algo.actor_hidden = [64, 64]
    OmegaConf.save(cfg, foreign / "config.yaml")
    (tmp_path / "a_file").write_text("")
    return [
        (["algo.clip_coef=2"], r"algo\.clip_coef"),
        (["algo.gamma=abc"], r"algo\.gamma"),
        (["algo.update_epochs=1.5"], r"algo\.update_epochs"),
        (["algo.actor_lr=0"], r"algo\.actor_lr"),
        (["algo.batch_episodes=0"], r"algo\.batch_episodes"),
        (["algo.num_minibatches=-4"], r"algo\.num_minibatches"),
        (["rollout.num_workers=-1"], r"rollout\.num_workers"),
        (["rollout.num_workers=5"], r"rollout\.num_workers"),  # smoke has 4 episode slots
        (["seed=-1"], r"seed"),
        (["total_episodes=9"], r"total_episodes"),
        (["checkpoint_every=0"], r"checkpoint_every"),
        (["progress=maybe"], r"progress"),
        (["eval.episodes=0"], r"eval\.episodes"),
        (["env.uuv.mass=0"], r"env\.uuv\.mass"),
        (["env.uuv.mass=-450000"], r"env\.uuv\.mass"),
        (["env.friction.mu_s=0.2"], r"env\.friction\.mu_s"),
        (["env.episode.dt=0"], r"env\.episode\.dt"),
        (["env.episode.dt=-0.1"], r"env\.episode\.dt"),
        (["env.drive.eta_m=1.5"], r"env\.drive\.eta_m"),
        (["env.drive.beta_e=0"], r"env\.drive\.beta_e"),
        (["env.episode.max_steps=0"], r"env\.episode\.max_steps"),
        (["env.reward.gamma=0.9"], r"env\.reward\.gamma"),
        (["env.hydro.mode=flying"], r"env\.hydro\.mode"),
        (["+env.scenario.perturb={friction.mu_z: 0.1}"], r"env\.scenario\.perturb\.friction\.mu_z"),
        (["env=nonexistent"], r"env"),
        (["algo=ppo2"], r"algo"),
        (["algo.clip_coeff=0.2"], r"clip_coeff"),
        (["algo.saute={budget:0,unsafe_reward:-1}"], r"algo\.saute\.budget"),
        (["+unknown_key=1"], r"unknown_key"),
        ([f"resume={tmp_path / 'missing'}"], re.escape(str(tmp_path / "missing" / "config.yaml"))),
        ([f"resume={corrupt}"], re.escape(str(corrupt / CHECKPOINT))),
        ([f"resume={foreign}"], re.escape(str(foreign / CHECKPOINT)) + ".*does not match"),
        ([f"run_dir={tmp_path / 'a_file' / 'run'}"], r"run_dir"),
        ([f"run_dir={good}"], r"run_dir: .*already holds a run"),
    ]


#: the cases whose refusal comes from Hydra (a group option, a key not in the config), from the resume or run-directory
#: checks, and one value check: through the command line. The other value checks are what ``check`` refuses, which
#: experiments/train.py calls first (and each entry point's command line is tested in test_cli.py): in-process, 0.1 s
#: each instead of a 0.8 s start-up.
def _through_the_cli(overrides: list[str]) -> bool:
    return any(o.startswith(("resume=", "run_dir=", "env=", "algo=", "+unknown_key", "algo.clip_coef")) for o in overrides)


def test_bad_configs_and_overrides_fail_before_any_work_naming_the_key_or_file(tmp_path):
    from test_trainer import compose_cfg
    from wsr_ppo.run.config import ConfigError
    from wsr_ppo.run.jobs import check

    cases = _bad_inputs(tmp_path)
    covered = {o.lstrip("+").split("=")[0].split(".")[0] for overrides, _ in cases for o in overrides}
    assert covered >= {"algo", "rollout", "env", "eval", "seed", "total_episodes", "checkpoint_every", "progress", "resume", "run_dir"}
    cli = [c for c in cases if _through_the_cli(c[0])]
    assert 10 <= len(cli) < len(cases)
    in_process = []
    for overrides, pattern in cases:
        if _through_the_cli(overrides):
            continue
        cfg = compose_cfg("experiment=smoke", "progress=false", *overrides, f"run_dir={tmp_path / 'never'}")
        try:
            check(cfg)
            in_process.append((overrides, ["accepted"]))
        except ConfigError as exc:
            if not re.search(pattern, str(exc), re.S) or "\n" in str(exc):
                in_process.append((overrides, [f"not one line with /{pattern}/: {exc}"]))
    assert not (tmp_path / "never").exists()

    def run(case):
        overrides, pattern = case
        out = tmp_path / f"out{cases.index(case)}"
        extra = [] if any(o.startswith(("run_dir=", "resume=")) for o in overrides) else [f"run_dir={out}"]
        p = forked.run("train", "experiment=smoke", "progress=false", *overrides, *extra, cwd=tmp_path, env={"HYDRA_FULL_ERROR": "0"})
        problems = []
        if p.returncode == 0:
            problems.append("exit code 0")
        if not re.search(pattern, p.stderr, re.S):
            problems.append(f"no /{pattern}/ in: {p.stderr.strip()[-400:]}")
        if (out / "tb").exists() or (out / CHECKPOINT).exists():
            problems.append("work was started")
        elif out.exists():  # Hydra makes the run directory (and .hydra/) before train.py can refuse
            problems.append(f"left {sorted(str(f.relative_to(out)) for f in out.rglob('*'))} in the refused run's folder")
        return overrides, problems

    with ThreadPoolExecutor(2) as pool:
        failures = in_process + [(o, pr) for o, pr in pool.map(run, cli) if pr]
    assert not failures, "\n".join(f"{o}: {pr}" for o, pr in failures)
    assert _checkpoint_is_whole(tmp_path / "good") == 2  # the refused overwrite left the run alone


# ----------------------------------------------------------------------------- numerics
def test_a_non_finite_loss_stops_training_naming_iteration_and_quantity_and_keeps_the_checkpoint(tmp_path, monkeypatch):
    import wsr_ppo.algos.ppo as ppo

    calls, real = [0], ppo.value_loss

    def poisoned(*args, **kwargs):
        calls[0] += 1
        loss = real(*args, **kwargs)
        return loss * float("nan") if calls[0] == 2 * 2 * 4 + 3 else loss  # iteration 2 (2 epochs x 4 minibatches each)

    monkeypatch.setattr(ppo, "value_loss", poisoned)
    c = smoke(tmp_path, "run", "total_episodes=16", "algo.update_epochs=2", "algo.num_minibatches=4")
    with pytest.raises(FloatingPointError, match=r"non-finite value loss = nan at iteration 2, epoch 0, minibatch 2"):
        train(c)
    assert _checkpoint_is_whole(tmp_path / "run") == 2
    assert all(torch.isfinite(v).all() for v in _weights(tmp_path / "run").values())


def test_non_finite_simulator_state_stops_with_the_environment_and_its_parameters():
    env = ArrestingGearVectorEnv(3, "towing")
    env.reset(seed=0)
    env.x[2] = np.nan  # a corrupted state in environment 2
    with pytest.raises(FloatingPointError, match=r"(?s)non-finite simulator state in environments \[2\] at step 1.*friction\.mu_s"):
        env.step(np.zeros((3, 1)))


@hsettings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    widths=st.lists(st.floats(0.0, 0.3), min_size=len(PERTURBABLE), max_size=len(PERTURBABLE)),
    x0_range=st.floats(0.0, 0.5), v0_range=st.floats(0.0, 0.05), seed=st.integers(0, 2**31 - 1),
    policy=st.sampled_from(["random", "bang-bang", "zero", "full"]), thrust=st.sampled_from(["independent", "tied"]),
)
def test_simulator_state_stays_finite_over_full_episodes_for_parameter_draws(widths, x0_range, v0_range, seed, policy, thrust):
    """Every perturbable parameter drawn within +-30% (3x the paper's compound +-10%), initial
    position +-0.5 m and speed +-0.05 m/s, with extreme and random force sequences."""
    p = load_preset("towing", **{"scenario.x0_range": x0_range, "scenario.v0_range": v0_range, "scenario.thrust": thrust,
                                  "scenario.perturb": dict(zip(PERTURBABLE, widths))})
    env = ArrestingGearVectorEnv(6, p)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for t in range(p.episode.max_steps):
        a = {"random": lambda: rng.uniform(-1, 1, (6, 1)), "bang-bang": lambda: np.full((6, 1), 1.0 if (t // 50) % 2 else -1.0),
             "zero": lambda: np.full((6, 1), -1.0), "full": lambda: np.ones((6, 1))}[policy]()
        obs, rew, *_ , info = env.step(a)
        assert np.isfinite(obs).all() and np.isfinite(rew).all()
    assert np.isfinite(env.P).all() and np.isfinite(env.x_v).all()


# ----------------------------------------------------------------------------- sweeps
def test_a_multirun_with_a_failing_job_completes_the_others_and_reports_it(tmp_path):
    sweep = tmp_path / "sweep"
    p = forked.run("train", "-m", "experiment=smoke", "progress=false", "algo.clip_coef=0.2,5.0,0.1", f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    assert p.returncode != 0  # the sweep as a whole did not succeed
    with open(sweep / "multirun_report.csv", newline="") as f:
        rows = {int(r["job"]): r for r in csv.DictReader(f)}
    assert [rows[j]["status"] for j in (0, 1, 2)] == ["COMPLETED", "FAILED", "COMPLETED"]
    assert "algo.clip_coef" in rows[1]["error"] and "algo.clip_coef=5.0" in rows[1]["overrides"]
    assert re.search(r"job 1 .*FAILED: ConfigError: algo\.clip_coef", p.stderr)
    done = sorted(d.name for d in sweep.iterdir() if (d / "policy.ts").exists())
    assert done == ["0_wsr_e_ppo_seed0", "2_wsr_e_ppo_seed0"]
