"""Every multi-run job goes through Hydra's sweepers and launchers: seed sweeps launched for real
through submitit's local executor (SLURM's code path without a cluster) and Ray, the docking
ladder's and the validation's trainings as Hydra multiruns, a search by Hydra's Optuna sweeper
stored in SQLite and resumed, and the multirun report rewritten as jobs start and end."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import pytest
from hydra.core.utils import JobReturn, JobStatus
from hydra.types import RunMode
from omegaconf import OmegaConf

from wsr_ppo.run.sweep import MultirunReport, planned_jobs, progress, read_report
import forked  # tests/forked.py: an entry point in its own forked process

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ["experiment=smoke", "progress=false"]


# timeout: a hang guard for every script here, not a speed check. Ray's two-job sweep takes ~85 s beside the
# suite on 2 cores, and once ran past 300 s on a clean clone beside another job
def _script(name: str, *args: str, cwd: Path, timeout: int = 900):
    return forked.run(name, *args, cwd=cwd, timeout=timeout)


# ----------------------------------------------------------------------------- the report (fast)
def _job_cfg(sweep: Path, num: int, overrides: list[str]):
    return OmegaConf.create({"run_dir": None, "hydra": {
        "mode": RunMode.MULTIRUN, "sweep": {"dir": str(sweep)}, "job": {"num": num}, "runtime": {"output_dir": str(sweep / str(num))},
        "overrides": {"task": overrides}, "sweeper": {"_target_": "hydra._internal.core_plugins.basic_sweeper.BasicSweeper", "params": None}}})


def test_the_report_lists_every_planned_job_and_is_rewritten_as_each_starts_and_ends(tmp_path):
    sweep = tmp_path / "sweep"
    args = ["experiment=smoke", "seed=0,1,2"]
    cfg = _job_cfg(sweep, 0, args)
    assert planned_jobs(cfg) == ["experiment=smoke seed=0", "experiment=smoke seed=1", "experiment=smoke seed=2"]
    cb = MultirunReport()
    cb.on_multirun_start(cfg)
    assert [r["status"] for r in read_report(sweep)] == ["PENDING"] * 3
    jobs = [_job_cfg(sweep, k, ["experiment=smoke", f"seed={k}"]) for k in range(3)]
    cb.on_job_start(jobs[0], task_function=None)
    cb.on_job_start(jobs[1], task_function=None)
    assert [r["status"] for r in read_report(sweep)] == ["RUNNING", "RUNNING", "PENDING"]
    assert progress(read_report(sweep)) == "multirun: 0 of 3 done, 2 running, 1 pending"
    done = JobReturn(status=JobStatus.COMPLETED, _return_value={"run_dir": "/r1", "eval_deterministic": {"success_rate": 0.5, "return": -7.0}})
    cb.on_job_end(jobs[1], done)
    failed = JobReturn(status=JobStatus.FAILED, _return_value=ValueError("bad\nsecond line"))
    cb.on_job_end(jobs[0], failed)
    rows = read_report(sweep)
    assert [r["status"] for r in rows] == ["FAILED", "COMPLETED", "PENDING"]
    assert rows[0]["error"] == "ValueError: bad" and rows[1]["run_dir"] == "/r1" and rows[1]["eval_return"] == "-7.0"
    assert progress(rows) == "multirun: 2 of 3 done (1 failed), 0 running, 1 pending"
    trial = JobReturn(status=JobStatus.COMPLETED, _return_value=0.25)  # a search's trial returns its objective
    cb.on_job_end(jobs[2], trial)
    assert read_report(sweep)[2]["objective"] == "0.25" and read_report(sweep)[2]["run_dir"] == str(sweep / "2")
    assert not list(sweep.glob(".*tmp"))  # written atomically through a temporary file


def test_a_search_plans_nothing_and_lists_its_trials_as_they_start(tmp_path):
    cfg = _job_cfg(tmp_path / "s", 0, ["experiment=smoke"])
    cfg.hydra.sweeper._target_ = "hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper"
    assert planned_jobs(cfg) == []
    MultirunReport().on_multirun_start(cfg)
    assert read_report(tmp_path / "s") == [] and (tmp_path / "s").is_dir()  # the folder exists: a SQLite study may live beside it


# ----------------------------------------------------------------------------- launched for real
@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The smoke runs of seeds 0 and 1 trained in this process: what every launcher must reproduce."""
    from wsr_ppo.run.jobs import train_with

    d = tmp_path_factory.mktemp("ref")
    return {s: (Path(train_with([*SMOKE, f"seed={s}", f"run_dir={d / str(s)}"])["run_dir"]) / "episodes.csv").read_bytes() for s in (0, 1)}


@pytest.mark.slow
@pytest.mark.parametrize("launcher", ["submitit_local", "ray_cpu"])
def test_a_two_job_sweep_runs_through_the_launcher_end_to_end(launcher, tmp_path, reference):
    sweep = tmp_path / "sweep"
    # update_processes=2: the critic process starts inside the launcher's job (a subprocess, not a
    # multiprocessing child, which a Ray, submitit or loky worker's start method would break)
    p = _script("train", "-m", f"hydra/launcher={launcher}", *SMOKE, "update_processes=2", "seed=0,1", f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    rows = read_report(sweep)
    assert [r["status"] for r in rows] == ["COMPLETED", "COMPLETED"], rows
    for r, seed in zip(rows, (0, 1)):
        run = Path(r["run_dir"])
        summary = json.loads((run / "summary.json").read_text())
        assert (run / "policy.ts").is_file() and summary["seed"] == seed
        assert float(r["eval_return"]) == summary["eval_deterministic"]["return"]
        assert (run / "episodes.csv").read_bytes() == reference[seed]  # the same run as in-process, on this machine


@pytest.mark.slow
def test_the_ladder_trains_through_a_multirun_re_entrantly_and_refuses_a_bad_rung_before_any_work(tmp_path, reference):
    runs = tmp_path / "runs"
    # rung b with the critic process, inside a joblib (loky) worker
    rungs = "rungs=[{name:a,change:x,overrides:['experiment=smoke','progress=false']},{name:b,change:y,overrides:['algo.ent_coef=0.0','update_processes=2']}]"
    args = ["stage=train", f"runs_dir={runs}", rungs, "probes=[]", "seeds=[0]"]
    p = _script("ladder", *args, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "launching 2 jobs through hydra/launcher=local_parallel" in p.stdout and "multirun: 2 of 2 done" in p.stdout
    (sweep,) = (runs / "multirun").iterdir()
    rows = read_report(sweep)
    assert [r["status"] for r in rows] == ["COMPLETED"] * 2
    assert [r["overrides"].split()[0] for r in rows] == ["job=b_seed0", "job=a_seed0"]  # the top rung first
    assert (runs / "a_seed0" / "episodes.csv").read_bytes() == reference[0]  # rung a is experiment=smoke
    assert "ent_coef: 0.0" in (runs / "b_seed0" / "config.yaml").read_text()  # rung b: a's overrides and its own
    again = _script("ladder", *args, cwd=tmp_path)
    assert again.returncode == 0 and "2 of 2 runs already trained; training 0" in again.stdout and "launching" not in again.stdout
    bad = _script("ladder", "stage=train", f"runs_dir={tmp_path / 'bad'}", "rungs=[{name:a,change:x,overrides:['experiment=smoke','algo.clip_coef=5.0']}]",
                  "probes=[]", "seeds=[0]", cwd=tmp_path)
    assert bad.returncode == 2 and bad.stderr.startswith("error: a_seed0 (experiment=smoke algo.clip_coef=5.0") and "algo.clip_coef" in bad.stderr
    assert "Traceback" not in bad.stderr and not (tmp_path / "bad").exists()


@pytest.mark.slow
def test_the_validation_trains_both_sides_through_a_multirun_and_commits_each_run_as_it_ends(tmp_path):
    pytest.importorskip("stable_baselines3")
    runs, out = tmp_path / "runs", tmp_path / "out"
    args = ["tasks=[pendulum]", "seeds=[0]", "task_settings.pendulum.total_steps=4096", "eval_episodes=1", f"runs_dir={runs}", f"out_dir={out}"]
    p = _script("validate", *args, "hydra/launcher=submitit_local", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    (sweep,) = (runs / "multirun").iterdir()
    assert [r["overrides"].split()[0] for r in read_report(sweep)] == ["job=pendulum/ours_seed0", "job=pendulum/sb3_seed0"]  # a seed pair
    with open(out / "runs.csv", newline="") as f:
        rows = {r["algo"]: r for r in csv.DictReader(f)}
    for algo in ("ours", "sb3"):
        s = json.loads((runs / "pendulum" / f"{algo}_seed0" / "summary.json").read_text())
        kept = json.loads((out / "runs" / "pendulum" / f"{algo}_seed0" / "summary.json").read_text())  # committed as it ended
        assert kept["eval_deterministic"] == s["eval_deterministic"] and s["env_steps"] == 4096 and "run_dir" not in kept
        assert float(rows[algo]["final_return"]) == s["eval_deterministic"]["return_mean"]
        assert (out / "runs" / "pendulum" / f"{algo}_seed0" / "curve.csv").is_file()
    assert (runs / "pendulum" / "sb3_seed0" / "tb").is_dir()  # SB3's diagnostics in TensorBoard, beside ours
    cfg = (runs / "pendulum" / "ours_seed0" / "config.yaml").read_text()
    assert "reset_seed: 0" in cfg  # paired: environment i's first reset is seed + i on both sides
    shutil.rmtree(runs)  # a later session without the run directories
    again = _script("validate", *args, cwd=tmp_path)  # the committed runs are not trained again
    assert again.returncode == 0 and "2 of 2 runs already committed" in again.stdout and "launching" not in again.stdout


@pytest.mark.slow
def test_an_optuna_search_stores_its_study_returns_the_validation_objective_and_resumes(tmp_path):
    optuna = pytest.importorskip("optuna")
    db = tmp_path / "study.db"
    common = ["-m", "hparams_search=safe_docking_constraint", "experiment=smoke", "validation.episodes=6", "validation.horizon_s=30.0", f"hydra.sweeper.storage=sqlite:///{db}",
              "hydra/launcher=basic"]  # the trials one after another in this process: no worker pool to start
    first = _script("train", *common, "hydra.sweeper.n_trials=2", f"hydra.sweep.dir={tmp_path / 'a'}", cwd=tmp_path)  # one batch of n_jobs=2
    assert first.returncode == 0, first.stderr[-3000:]
    rows = read_report(tmp_path / "a")
    assert [r["status"] for r in rows] == ["COMPLETED"] * 2
    for r in rows:  # each trial's objective is its summary's validation score, on the validation seed
        v = json.loads((Path(r["run_dir"]) / "summary.json").read_text())["validation"]
        assert float(r["objective"]) == v["docked_in_envelope"] and v["seed"] == 4242 and v["episodes"] == 6
        assert "algo.constraint.cost_limit=" in r["overrides"] and "algo.constraint.lambda_lr=" in r["overrides"]
    again = _script("train", *common, "hydra.sweeper.n_trials=1", f"hydra.sweep.dir={tmp_path / 'b'}", cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-3000:]
    study = optuna.load_study(study_name="safe_docking_constraint", storage=f"sqlite:///{db}")
    assert len(study.trials) == 3 and all(t.state.name == "COMPLETE" for t in study.trials)  # resumed: the 3rd trial joined the 2
    assert {t.value for t in study.trials[:2]} == {float(r["objective"]) for r in rows}
    assert (tmp_path / "b" / "optimization_results.yaml").is_file()
