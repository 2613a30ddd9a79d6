"""Checkpoints are atomic: while a new one is being written, and after a write that fails half-way,
the path holds the previous complete checkpoint (wsr_ppo.run.checkpoint)."""

from __future__ import annotations

import pytest
import torch

from wsr_ppo.run import checkpoint


def test_a_checkpoint_round_trips_with_its_format(tmp_path):
    path = checkpoint.save(tmp_path / "ckpt" / "last.pt", {"iteration": 3, "w": torch.arange(4.0)})
    st = checkpoint.load(path)
    assert st["format"] == checkpoint.FORMAT and st["iteration"] == 3 and torch.equal(st["w"], torch.arange(4.0))


def test_the_old_checkpoint_stays_whole_during_and_after_a_write_that_fails(tmp_path, monkeypatch):
    path = checkpoint.save(tmp_path / "last.pt", {"iteration": 1, "w": torch.ones(1000)})
    real_save = torch.save
    seen = {}

    def save_then_die(obj, f, *args, **kwargs):
        real_save(obj, f, *args, **kwargs)
        f.flush()
        seen["during"] = checkpoint.load(path)["iteration"]  # what a reader (or a resume) finds mid-write
        f.truncate(100)  # half-written
        raise KeyboardInterrupt("killed during the checkpoint write")

    monkeypatch.setattr(torch, "save", save_then_die)
    with pytest.raises(KeyboardInterrupt):
        checkpoint.save(path, {"iteration": 2, "w": torch.zeros(1000)})
    monkeypatch.undo()
    assert seen["during"] == 1  # never written in place
    st = checkpoint.load(path)
    assert st["iteration"] == 1 and torch.equal(st["w"], torch.ones(1000))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["last.pt"]  # the temporary file is removed


def test_a_new_checkpoint_replaces_the_old_one_whole(tmp_path):
    path = checkpoint.save(tmp_path / "last.pt", {"iteration": 1})
    checkpoint.save(path, {"iteration": 2})
    assert checkpoint.load(path)["iteration"] == 2 and sorted(p.name for p in tmp_path.iterdir()) == ["last.pt"]


@pytest.mark.parametrize("content,match", [(None, "does not exist"), (b"not a checkpoint", "could not be read")])
def test_a_missing_or_unreadable_checkpoint_is_named(tmp_path, content, match):
    path = tmp_path / "last.pt"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(checkpoint.CheckpointError, match=match):
        checkpoint.load(path)


def test_a_foreign_file_is_refused(tmp_path):
    torch.save({"iteration": 1}, tmp_path / "other.pt")  # no format key: not ours
    with pytest.raises(checkpoint.CheckpointError, match="not a wsr-ppo checkpoint"):
        checkpoint.load(tmp_path / "other.pt")


def test_checkpoint_of_finds_a_run_a_file_or_a_committed_policy_and_names_a_missing_one(tmp_path):
    run = tmp_path / "run"
    checkpoint.save(run / checkpoint.IN_RUN, {"x": 1})
    assert checkpoint.checkpoint_of(run) == run / checkpoint.IN_RUN
    assert checkpoint.checkpoint_of(run / checkpoint.IN_RUN) == run / checkpoint.IN_RUN
    assert checkpoint.checkpoint_of("safe_docking_seed0") == checkpoint.POLICIES / "safe_docking_seed0.pt"
    for missing in (tmp_path / "nowhere", tmp_path / "nowhere.pt", "no_such_policy"):
        ckpt = checkpoint.resolve_policy(missing)
        with pytest.raises(checkpoint.CheckpointError, match=f"^checkpoint {ckpt / checkpoint.IN_RUN} does not exist$"):
            checkpoint.checkpoint_of(missing)
