"""Train WSR-E-PPO (or an ablation): a thin Hydra entry point around wsr_ppo.run.train.train.

    python experiments/train.py [experiment=paper|smoke] [algo=...] [seed=...] [-m seed=0,1,2]
See conf/config.yaml for every option. A bad value or checkpoint stops the run before any work
with a one-line error naming the key or file (exit code 2). In a multirun a failed job does not
stop the others; multirun_report.csv in the sweep directory names it (wsr_ppo.run.sweep).
"""

from __future__ import annotations

import math
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict

from wsr_ppo.run.checkpoint import CheckpointError
from wsr_ppo.run.cli import fail  # also registers the resolvers conf/config.yaml uses
from wsr_ppo.run.config import ConfigError, settings


CONF = Path(__file__).resolve().parent.parent / "conf"


def explicit_keys(task_overrides: list[str]) -> list[str]:
    """The config keys the command line sets: each override's key, and for ``experiment=<name>``
    the keys that conf/experiment/<name>.yaml sets (its group overrides as whole sections)."""
    keys = []
    for o in task_overrides:
        key, _, value = o.lstrip("+~").partition("=")
        if key.startswith("hydra"):
            continue
        path = CONF / "experiment" / f"{value}.yaml"
        if key == "experiment" and path.is_file():
            c = OmegaConf.to_container(OmegaConf.load(path)) or {}
            for d in c.pop("defaults", []) or []:
                if isinstance(d, dict):
                    keys += [k.split("/")[-1] for k in d]  # "override /scenario" -> scenario
            keys += _leaves(c)
        else:
            keys.append(key)
    return keys


def _leaves(c: dict, prefix: str = "") -> list[str]:
    out = []
    for k, v in c.items():
        out += _leaves(v, f"{prefix}{k}.") if isinstance(v, dict) and v else [f"{prefix}{k}"]
    return out


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> dict:
    hc = HydraConfig.get()
    multirun = hc.mode == RunMode.MULTIRUN
    with open_dict(cfg):
        if cfg.run_dir is None:
            cfg.run_dir = cfg.resume or hc.runtime.output_dir
    # the keys set on the command line: on resume only some may change (wsr_ppo.run.resume.RESUME_MAY_CHANGE)
    explicit = explicit_keys(hc.overrides.task)
    try:
        if not cfg.resume:  # a bad value fails here, in a second, before torch is even imported
            s = settings(cfg)
            if s.gym is not None:
                from wsr_ppo.rollout.gym_env import check_env

                check_env(s.gym)
        from wsr_ppo.analysis.evaluation import NO_RECOVERY
        from wsr_ppo.run.train import CHECKPOINT, train

        summary = train(cfg, overrides=explicit)
    except (ConfigError, CheckpointError) as exc:
        if multirun:
            raise  # the sweep records the failure and goes on with the other jobs
        fail(str(exc))
    d = summary["eval_deterministic"]
    if summary.get("skipped"):
        print(f"skipped {summary['run_dir']}: it holds a finished run (if_exists=skip)")
        return summary
    if "env_id" in summary:  # a Gymnasium run
        print(f"trained {summary['env_steps']} steps ({summary['episodes']} episodes) of {summary['env_id']} in {summary['train_time_s']:.0f} s; "
              f"deterministic policy: return {d['return_mean']:.1f} +- {d['return_std']:.1f} over {d['episodes']} episodes")
    else:
        t = d["recovery_time_s"]
        print(f"trained {summary['episodes']} episodes in {summary['train_time_s']:.0f} s; deterministic policy: "
              f"success {d['success_rate']:.0%}, recovery {NO_RECOVERY if math.isnan(t) else f'{t:.1f} s'}, peak |v| {d['peak_speed_mps']:.3f} m/s")
    run = Path(summary["run_dir"])
    files = sorted(p.name for p in run.iterdir() if p.is_file()) + [f"{CHECKPOINT}"]
    print(f"outputs in {run}/: {', '.join(files)}; TensorBoard: tensorboard --logdir {run}/tb")
    return summary


if __name__ == "__main__":
    import sys

    from wsr_ppo.run.resume import check_command_line

    try:  # resume=<run> with an override its saved config does not allow: one line, before Hydra composes
        sys.argv[1:] = check_command_line(sys.argv[1:], {p.name for p in CONF.iterdir() if p.is_dir()})
    except ConfigError as exc:
        fail(str(exc))
    main()
