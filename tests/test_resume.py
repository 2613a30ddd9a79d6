"""Resume says what it does: raising total_episodes continues a run exactly, every other change is
refused naming the key, and the start line says whether a run starts or resumes."""

from __future__ import annotations


import pytest
import torch

from envs import ConfigError
from test_trainer import _run_files, _weights, smoke
from wsr_ppo.run.train import train
import forked  # tests/forked.py: an entry point in its own forked process

pytestmark = pytest.mark.slow  # subprocesses and trainings: the whole file is left out of `make test-fast`

def test_resume_to_more_episodes_equals_a_run_started_with_that_total(tmp_path):
    full = train(smoke(tmp_path, "full", "total_episodes=16"))
    train(smoke(tmp_path, "short", "total_episodes=8"))  # a finished 8-episode run
    more = train({"resume": str(tmp_path / "short"), "total_episodes": 16}, overrides=["resume", "total_episodes"])
    assert more["episodes"] == full["episodes"] == 16
    assert _run_files(tmp_path / "short") == _run_files(tmp_path / "full")
    wf, ws = _weights(tmp_path / "full"), _weights(tmp_path / "short")
    assert all(torch.equal(wf[k], ws[k]) for k in wf)


@pytest.mark.parametrize("override,key", [("seed=5", "seed"), ("algo.clip_coef=0.3", "algo.clip_coef"),
                                          ("env.reward.k1=6", "env.reward.k1"), ("algo=no_pbrs", "algo.")])
def test_resume_refuses_any_other_override_naming_it(tmp_path, override, key):
    train(smoke(tmp_path, "run"))
    p = forked.run("train", f"resume={tmp_path / 'run'}", override, cwd=tmp_path)
    assert p.returncode == 2
    assert p.stderr.startswith(f"error: {key}") and "cannot be changed when resuming" in p.stderr and len(p.stderr.splitlines()) == 1


def test_resume_may_not_shorten_a_run(tmp_path):
    train(smoke(tmp_path, "run", "total_episodes=16"))
    with pytest.raises(ConfigError, match=r"total_episodes: .*already trained 16 episodes"):
        train({"resume": str(tmp_path / "run"), "total_episodes": 8}, overrides=["total_episodes"])


def test_the_first_line_says_starting_or_resuming(tmp_path):
    run = tmp_path / "run"
    p = forked.run("train", "experiment=smoke", "progress=false", f"run_dir={run}", cwd=tmp_path)
    assert p.stdout.splitlines()[0] == f"starting {run}: 2 iterations of 4 episodes"
    p = forked.run("train", f"resume={run}", "total_episodes=12", "progress=false", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[0] == f"resuming {run} from iteration 2 / episode 8 of 12"


@pytest.mark.parametrize("kind", ["arresting_gear", "gym"])
def test_resume_refuses_an_override_whose_group_is_not_repeated_in_one_line(tmp_path, kind):
    """A key the default config does not have (env.id: the Gymnasium env section's) is checked against
    the saved run before Hydra composes, whether or not experiment=gym is repeated."""
    run = tmp_path / "run"
    args = (["experiment=gym", "env.id=Pendulum-v1", "total_steps=256", "rollout.num_steps=128", "eval.episodes=1"] if kind == "gym"
            else ["experiment=smoke"])
    p = forked.run("train", *args, "progress=false", f"run_dir={run}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for extra in ([], ["experiment=gym"] if kind == "gym" else ["experiment=smoke"]):
        p = forked.run("train", f"resume={run}", *extra, "env.id=MountainCarContinuous-v0", cwd=tmp_path)
        assert p.returncode == 2, p.stderr
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: env.id: cannot be changed when resuming"), p.stderr
    # repeating the saved value is no change (a re-entered sweep)
    same = "env.id=Pendulum-v1" if kind == "gym" else "env.reward.k1=5.0"
    p = forked.run("train", f"resume={run}", same, "progress=false", cwd=tmp_path)
    assert p.returncode == 0, p.stderr


def test_a_resumed_log_of_a_version_with_fewer_columns_gets_the_new_header_and_keeps_its_rows(tmp_path):
    """A run written before a column existed (the Sauté runs' per-episode cost, say) and resumed by this
    version: the CSV gets this run's header, the earlier rows are kept with that column empty, and the
    appended row lands under its own names. A file with a column this run does not log is refused."""
    import csv

    from wsr_ppo.run.checkpoint import CheckpointError
    from wsr_ppo.run.logger import EPISODE_FIELDS, RunLogger

    old = {k: str(i) for i, k in enumerate(EPISODE_FIELDS)}
    with (tmp_path / "episodes.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=EPISODE_FIELDS)
        w.writeheader()
        w.writerows([{**old, "episode": "0"}, {**old, "episode": "1"}, {**old, "episode": "5"}])  # episode 5: past the checkpoint
    (tmp_path / "iterations.csv").write_text("iteration,charts/a\n0,1.5\n")
    log = RunLogger(tmp_path, {}, resume_episodes=2, resume_iteration=1, episode_fields=(*EPISODE_FIELDS, "cost"))
    log.episodes([{**old, "episode": 2, "cost": 0.25}])
    log.iteration(3, {"iteration": 1, "charts/a": 2.5, "charts/b": 7.0})
    log.close()
    rows = list(csv.DictReader(open(tmp_path / "episodes.csv", newline="")))
    assert list(rows[0]) == [*EPISODE_FIELDS, "cost"]
    assert [(r["episode"], r["cost"]) for r in rows] == [("0", ""), ("1", ""), ("2", "0.25")]
    assert all(r[k] == old[k] for r in rows for k in EPISODE_FIELDS if k != "episode")
    assert (tmp_path / "iterations.csv").read_text().splitlines() == ["iteration,charts/a,charts/b", "0,1.5,", "1,2.5,7.0"]
    with pytest.raises(CheckpointError, match=r"episodes\.csv: its columns \['cost'\] are not logged by this run's config"):
        RunLogger(tmp_path, {}, resume_episodes=3, resume_iteration=2)


def test_a_refused_resume_leaves_hydras_record_of_the_run_as_it_was(tmp_path):
    """Hydra writes .hydra/resumed/ before train.py can refuse: a refused first resume leaves none, a
    refused later one leaves the last resume's record, not its own (wsr_ppo.run.cli.RunDirectory)."""
    run = tmp_path / "run"
    assert forked.run("train", "experiment=smoke", "progress=false", f"run_dir={run}", cwd=tmp_path).returncode == 0
    shorter = forked.run("train", f"resume={run}", "total_episodes=4", cwd=tmp_path)
    assert shorter.returncode == 2 and "not shorten it" in shorter.stderr, shorter.stderr
    assert sorted(p.name for p in (run / ".hydra").iterdir()) == ["config.yaml", "hydra.yaml", "overrides.yaml"]
    assert forked.run("train", f"resume={run}", "total_episodes=12", "progress=false", cwd=tmp_path).returncode == 0
    record = {p.name: p.read_bytes() for p in (run / ".hydra" / "resumed").iterdir()}
    assert b"total_episodes=12" in record["overrides.yaml"]
    assert forked.run("train", f"resume={run}", "total_episodes=4", cwd=tmp_path).returncode == 2
    assert {p.name: p.read_bytes() for p in (run / ".hydra" / "resumed").iterdir()} == record
