"""Resume resolution: which config a run continues with, and which overrides it refuses.

``resolve(cfg, overrides)`` turns the asked config into the config to run and the checkpoint to
continue from. ``resume=<run>`` (or ``if_exists=resume|skip`` on a run directory that holds a run)
continues that run with its saved ``config.yaml``; of the keys set on the command line only
RESUME_MAY_CHANGE replace saved values (``total_episodes`` continues a run for more iterations),
and any other that differs from the saved run is refused with a ConfigError naming it.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

from wsr_ppo.run import checkpoint
from wsr_ppo.run.config import ConfigError, get_dotted, to_container, with_later_keys

CHECKPOINT = checkpoint.IN_RUN


#: keys a resumed run may change (none of them changes what it computes, except total_episodes,
#: which continues a run for more iterations); every other override is refused on resume
RESUME_MAY_CHANGE = ("total_episodes", "total_steps", "progress", "onnx", "checkpoint_every", "rollout.num_workers",
                     "rollout.step_timeout_s", "rollout.startup_timeout_s", "resume", "run_dir", "if_exists", "update_processes")


def _set(c: dict, dotted: str, value) -> None:
    *parents, last = dotted.split(".")
    for part in parents:
        c = c.setdefault(part, {})
    c[last] = value


_MISSING = object()


def _changed(asked: dict, saved: dict, key: str) -> str | None:
    """The first dotted key under override ``key`` whose asked value differs from the saved run's
    (an override that repeats the saved value, as a re-entered sweep does, is no change)."""
    path = {"scenario": "env.scenario"}.get(key, key)
    a, b = get_dotted(asked, path, _MISSING), get_dotted(saved, path, _MISSING)
    if a is _MISSING and b is _MISSING:  # a group that sets keys all over (experiment=): compare them all
        a, b, path = asked, saved, ""
    return _first_difference(a, b, path)


def _first_difference(a, b, path: str) -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            sub = f"{path}.{k}" if path else k
            if sub in RESUME_MAY_CHANGE:
                continue
            if (d := _first_difference(a.get(k, _MISSING), b.get(k, _MISSING), sub)) is not None:
                return d
        return None
    return None if a == b else path


def _refusal(key: str, run_dir, saved, asked) -> str:
    may = ", ".join(k for k in RESUME_MAY_CHANGE if k not in ("resume", "run_dir", "if_exists"))
    return (f"{key}: cannot be changed when resuming {run_dir} (its config.yaml defines the run: "
            f"{saved!r}, asked {asked!r}); a resumed run may change only {may}")


def check_command_line(args: list[str], groups: set[str]) -> list[str]:
    """Before Hydra composes anything: with ``resume=<run>`` on the command line, refuse every
    ``key=value`` that differs from the run's saved config.yaml (a key the default config does not
    have, such as a Gymnasium run's ``env.id`` without ``experiment=gym`` repeated, would otherwise
    stop Hydra with a raw "not in struct" error). Group choices (``groups``: experiment, algo, ...)
    are left to ``resolve``, which compares what they set. Returns the arguments with every
    override that repeats a saved value forced (``++key=value``: no change, the saved config
    defines the run, and Hydra accepts it whether or not the default config has the key); raises
    ConfigError naming the first key that would change it."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    plain = [a for a in args if "=" in a and not a.startswith("-")]
    try:
        parsed = OverridesParser.create().parse_overrides(plain)
    except Exception:  # noqa: BLE001 - a malformed override is Hydra's to report
        return args
    resume = next((o.value() for o in parsed if o.key_or_group == "resume"), None)
    if not resume or not (Path(str(resume)) / "config.yaml").is_file():
        return args  # a missing run is named by resolve()
    saved = with_later_keys(OmegaConf.to_container(OmegaConf.load(Path(str(resume)) / "config.yaml")))
    repeats = set()
    for arg, o in zip(plain, parsed):
        key = o.key_or_group
        if key.startswith("hydra") or key in RESUME_MAY_CHANGE or key.split(".")[0] in groups and "." not in key or o.is_delete():
            continue
        path = "env." + key if key.split(".")[0] == "scenario" else key
        was = get_dotted(saved, path, _MISSING)
        asked = o.value()
        if was is _MISSING or was != asked:
            raise ConfigError(_refusal(path, resume, None if was is _MISSING else was, asked))
        repeats.add(arg)
    return ["++" + a.lstrip("+") if a in repeats else a for a in args]


def resolve(cfg, overrides: list[str] | None = None) -> tuple[dict, dict | None]:
    """The config to run and the checkpoint state: None for a new run, {} for a resumed run that
    has no checkpoint yet. ``overrides``: the keys the caller set explicitly (experiments/train.py:
    the command line); on resume those of RESUME_MAY_CHANGE replace the saved values and any
    other is refused."""
    c = to_container(cfg)
    run_dir = c.get("run_dir")
    if not c.get("resume") and c.get("if_exists") in ("resume", "skip") and run_dir and (Path(run_dir) / "config.yaml").is_file():
        c = {**c, "resume": run_dir}
    if not c.get("resume"):
        return c, None
    asked = c
    run_dir = Path(c["resume"])
    saved = run_dir / "config.yaml"
    if not saved.is_file():
        raise ConfigError(f"resume: {saved} does not exist (resume takes the directory of an earlier run)")
    # a run killed before its first checkpoint restarts from the beginning in the same directory
    state = checkpoint.load(run_dir / CHECKPOINT) if (run_dir / CHECKPOINT).exists() else {}
    try:
        c = with_later_keys(OmegaConf.to_container(OmegaConf.load(saved)))  # a key added since is no change
    except Exception as exc:  # noqa: BLE001
        raise ConfigError(f"resume: {saved} is not a readable config ({exc})") from exc
    for key in overrides or ():
        if key in RESUME_MAY_CHANGE:
            if key not in ("resume", "run_dir", "if_exists"):
                _set(c, key, get_dotted(asked, key))
        elif (bad := _changed(asked, c, key)) is not None:
            may = ", ".join(k for k in RESUME_MAY_CHANGE if k not in ("resume", "run_dir", "if_exists"))
            raise ConfigError(_refusal(bad, run_dir, get_dotted(c, bad), get_dotted(asked, bad)))
    key, what = ("total_steps", "env_steps") if c.get("total_steps") is not None else ("total_episodes", "episodes")
    done = state.get(what, 0) if state else 0
    if isinstance(c.get(key), int) and c[key] < done:
        raise ConfigError(f"{key}: {run_dir} has already trained {done} {what.replace('_', ' ')}; resume can continue it, not shorten it (got {c[key]})")
    c["resume"], c["run_dir"] = str(run_dir), str(run_dir)
    return c, state
