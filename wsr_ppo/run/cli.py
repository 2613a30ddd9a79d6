"""What every entry point under experiments/ does with bad input: one line ``error: <key>: ...``
on stderr and exit code 2, before any work starts (no traceback for a user's mistake)."""

from __future__ import annotations

import functools
import os
import sys
import tempfile
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, MissingMandatoryValue

from envs.params import ConfigError
from wsr_ppo.run.checkpoint import CheckpointError

EXIT_USAGE = 2


def _first(*values):
    """The first value that is set (not null): Hydra's run directory is the one the run uses."""
    return next((v for v in values if v not in (None, "", "None", "null")), None)


def _abs(path):
    """An absolute path (a multirun job's own run_dir replaces the sweep's subdirectory)."""
    return os.path.abspath(path) if path not in (None, "", "None", "null") else None


def _usable(path):
    """``path`` if it is or can become a writable directory; otherwise a scratch directory, so that
    Hydra does not fail before the entry point can name the bad key (train.py: ``run_dir: cannot write ...``)."""
    p = os.path.abspath(path)
    probe = p
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if os.path.isdir(probe) and os.access(probe, os.W_OK | os.X_OK) and (probe == p or not os.path.exists(p) or os.path.isdir(p)):
        return path
    return os.path.join(tempfile.gettempdir(), "wsr-ppo-unusable-run-dir")


def _scratch(name):
    """A throwaway directory for Hydra's run dir of an entry point that makes its own output folder."""
    return os.path.join(tempfile.gettempdir(), f"wsr-ppo-hydra-{name}")


def _unless(value, otherwise):
    """``otherwise`` when value is not set, else null (no .hydra/ inside a results folder)."""
    return otherwise if value in (None, "", "None", "null") else None


# conf/*.yaml point Hydra's own output (.hydra/) at the directory a run really writes to
for _name, _fn in (("wsr.first", _first), ("wsr.abs", _abs), ("wsr.unless", _unless), ("wsr.usable", _usable), ("wsr.scratch", _scratch)):
    if not OmegaConf.has_resolver(_name):
        OmegaConf.register_new_resolver(_name, _fn)


def fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(EXIT_USAGE)


#: the folders this run's Hydra output (run directory / output_subdir) needs that do not exist yet, deepest first
_MADE: list[Path] = []
#: what Hydra writes to a run's output_subdir before the entry point runs
_HYDRA_FILES = ("config.yaml", "hydra.yaml", "overrides.yaml")
#: those files as they were before this run, where its output_subdir exists (a resumed run's .hydra/resumed/)
_BEFORE: dict[Path, bytes] = {}


class RunDirectory(Callback):
    """Notes which folders of Hydra's run directory and its output_subdir this run is about to make,
    and the output_subdir's files where it exists (``on_run_start`` comes before Hydra writes them),
    so that a refused run takes them back (``forget_run_dir``)."""

    def on_run_start(self, config: DictConfig, **kwargs) -> None:
        hc = config.hydra
        p = Path(os.path.abspath(hc.run.dir))
        if hc.output_subdir is not None:
            p = p / hc.output_subdir
        _MADE.clear()
        _BEFORE.clear()
        if hc.output_subdir is not None and p.is_dir():
            _BEFORE.update({p / n: (p / n).read_bytes() for n in _HYDRA_FILES if (p / n).is_file()})
        while not p.exists():
            _MADE.append(p)
            p = p.parent


def forget_run_dir() -> None:
    """Undo what Hydra wrote for a refused run: the folders it made for this run (a new run's folder
    and its .hydra/, or a first resume's .hydra/resumed/) with Hydra's three files in them, if they
    hold nothing else; where the output_subdir existed, its files as they were (the last resume's
    record). A folder that existed before, or anything another writer added, is left as it is."""
    made, _MADE[:] = list(_MADE), []
    before = dict(_BEFORE)
    _BEFORE.clear()
    for path, content in before.items():
        path.write_bytes(content)
    if not made:
        return
    from hydra.core.hydra_config import HydraConfig

    hc = HydraConfig.get()
    sub = Path(os.path.abspath(hc.runtime.output_dir))
    if hc.output_subdir is not None:
        sub = sub / hc.output_subdir
    if made[0] != sub:
        return
    ours = set(_HYDRA_FILES) if hc.output_subdir is not None else set()
    for folder in made:  # deepest first, up to the first that holds anything else
        if not folder.is_dir() or {p.name for p in folder.iterdir()} - ours:
            break
        for name in ours:
            (folder / name).unlink(missing_ok=True)
        if not _rmdir(folder):
            break
        ours = set()  # a parent holds only the folder just removed


def _rmdir(folder: Path) -> bool:
    try:
        folder.rmdir()
        return True
    except OSError:  # not empty, or gone
        return False


def clean_errors(fn):
    """Wrap an entry point's main (inside ``@hydra.main``) so that config and checkpoint errors
    end it with one line naming the key or file and exit code 2. A job of a multirun raises
    instead, so that the sweep records it as failed and goes on with the other jobs."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (ConfigError, CheckpointError, MissingMandatoryValue, ConfigKeyError, ConfigAttributeError) as exc:
            if _in_multirun():
                raise
            forget_run_dir()
            if isinstance(exc, MissingMandatoryValue):
                fail(f"{exc.full_key}: missing (pass {exc.full_key}=...)")
            if isinstance(exc, (ConfigKeyError, ConfigAttributeError)):
                fail(f"{exc.full_key}: unknown key")
            fail(str(exc))

    return wrapper


def _in_multirun() -> bool:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def require_int(c: dict, key: str, minimum: int = 0) -> int:
    v = c.get(key)
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        raise ConfigError(f"{key}: must be an integer >= {minimum}, got {v!r}")
    return v


def require_bool(c: dict, key: str) -> bool:
    v = c.get(key)
    if not isinstance(v, bool):
        raise ConfigError(f"{key}: must be true or false, got {v!r}")
    return v


def one_torch_thread() -> None:
    """Evaluation entry points (compare, robustness, the ladder's validation and evaluation) run the
    policies with one intra-op thread: with two each, two such jobs side by side on the 2 cores ran
    ~10x slower (measured 2026-12-16); the committed results were computed with one."""
    import torch  # here, not at the top: entry points reject bad input before importing torch

    torch.set_num_threads(1)


def load_actor(run_or_policy):
    """wsr_ppo.run.train.load_actor, imported at the first call: the entry points import this one, so
    they refuse bad input before torch is imported (~2.5 s of a 4 s start), a missing checkpoint too."""
    from wsr_ppo.run.checkpoint import checkpoint_of

    checkpoint_of(run_or_policy)
    from wsr_ppo.run.train import load_actor as load

    return load(run_or_policy)
