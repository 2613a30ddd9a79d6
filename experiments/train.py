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
from omegaconf import DictConfig, open_dict

from wsr_ppo.run.checkpoint import CheckpointError
from wsr_ppo.run.cli import fail, forget_run_dir  # also registers the resolvers conf/config.yaml uses
from wsr_ppo.run.config import ConfigError
from wsr_ppo.run.jobs import CONF, check, explicit_keys


def objective(summary: dict, key: str) -> float:
    """The summary value a search optimises (``optimized_metric``, dotted); NaN (a failed trial
    for the sweeper) where the run has none, e.g. no draw docked for recovery_over_bound."""
    from wsr_ppo.run.config import get_dotted

    v = get_dotted(summary, key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> dict | float:
    hc = HydraConfig.get()
    multirun = hc.mode == RunMode.MULTIRUN
    with open_dict(cfg):
        if cfg.run_dir is None:
            cfg.run_dir = cfg.resume or hc.runtime.output_dir
    # the keys set on the command line: on resume only some may change (wsr_ppo.run.resume.RESUME_MAY_CHANGE)
    explicit = explicit_keys(hc.overrides.task)
    try:
        check(cfg)  # a bad value fails here, in a second, before torch is even imported
        from wsr_ppo.analysis.evaluation import NO_RECOVERY
        from wsr_ppo.run.train import CHECKPOINT, train

        summary = train(cfg, overrides=explicit)
    except (ConfigError, CheckpointError) as exc:
        if multirun:
            raise  # the sweep records the failure and goes on with the other jobs
        forget_run_dir()  # the folder Hydra made for this run, if nothing else is in it
        fail(str(exc))
    d = summary["eval_deterministic"]
    if summary.get("skipped"):
        print(f"skipped {summary['run_dir']}: it holds a finished run (if_exists=skip)")
        return objective(summary, cfg.optimized_metric) if cfg.optimized_metric else summary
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
    if cfg.optimized_metric:  # a search (conf/hparams_search/): the sweeper gets the objective
        value = objective(summary, cfg.optimized_metric)
        print(f"{cfg.optimized_metric} = {value:.6g}")
        return value
    return summary


if __name__ == "__main__":
    import sys

    from wsr_ppo.run.resume import check_command_line

    try:  # resume=<run> with an override its saved config does not allow: one line, before Hydra composes
        sys.argv[1:] = check_command_line(sys.argv[1:], {p.name for p in CONF.iterdir() if p.is_dir()})
    except ConfigError as exc:
        fail(str(exc))
    main()
