"""Atomic checkpoints: a file is either the old complete one or the new complete one.

``save`` writes to a temporary file in the same directory, fsyncs it, renames it over the
target (atomic on POSIX) and fsyncs the directory, so a run killed at any instant, even during
the write, leaves the previous checkpoint intact.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

FORMAT = 1  # bump when the checkpoint layout changes
IN_RUN = Path("checkpoints") / "last.pt"  # a training run's checkpoint, relative to its run directory


#: the committed policies (policies/index.md): an actor and its config each, loadable by name
POLICIES = Path(__file__).resolve().parents[2] / "policies"


class CheckpointError(ValueError):
    """A checkpoint is missing, unreadable, foreign, or does not fit the networks of its run."""


def resolve_policy(run_or_checkpoint: str | Path) -> Path:
    """A run directory, a checkpoint file, or the name of a committed policy (policies/<name>.pt)."""
    path = Path(run_or_checkpoint)
    if not path.exists() and (POLICIES / f"{run_or_checkpoint}.pt").is_file():
        return POLICIES / f"{run_or_checkpoint}.pt"
    return path


def checkpoint_of(run_or_checkpoint: str | Path) -> Path:
    """The checkpoint file of a run directory, a checkpoint file or a committed policy's name;
    CheckpointError if there is none (without importing torch: entry points refuse it in ~1 s)."""
    path = resolve_policy(run_or_checkpoint)
    ckpt = path if path.is_file() else path / IN_RUN
    if not ckpt.is_file():
        raise CheckpointError(f"checkpoint {ckpt} does not exist")
    return ckpt


def save(path: str | Path, state: dict) -> Path:
    import torch  # here, not at the top: CheckpointError is raised by torch-free validation too

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save({"format": FORMAT, **state}, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def load(path: str | Path) -> dict:
    """Load a checkpoint written by ``save``; a clear error for a missing or foreign file."""
    import torch

    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001
        raise CheckpointError(f"checkpoint {path} could not be read: {exc}") from exc
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} is not a wsr-ppo checkpoint of format {FORMAT}")
    return state
