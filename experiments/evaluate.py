"""Evaluate a trained policy: trajectory (x, v, command force, tension, current, pressure,
friction, reward) as CSV and a plot, summary statistics, and one row per episode (episodes.csv:
its metrics, where it left the velocity envelope most, and the constants its plant was drawn with).
See conf/evaluate.yaml.

    python experiments/evaluate.py checkpoint=outputs/train/wsr_e_ppo/<run> [out_dir=<folder>]
    python experiments/evaluate.py checkpoint=safe_docking_seed0 scenario_draws=compound episodes=200 seed=4242 horizon_s=200

With several episodes it prints which drawn constants go with leaving the envelope (the correlation
of "left it" with each constant over the episodes).
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path

import hydra
from omegaconf import DictConfig, OmegaConf

from envs.closed_loop import run
from wsr_ppo.analysis import compare, plots
from wsr_ppo.analysis.evaluation import fmt_time, force_policy, summarize
from wsr_ppo.run.cli import clean_errors, load_actor, require_bool, require_int
from wsr_ppo.run.checkpoint import resolve_policy
from envs import ConfigError


def evaluate_checkpoint(checkpoint: str | Path, outdir: str | Path, env_overrides: dict | None = None, episodes: int = 1,
                        seed: int = 0, deterministic: bool = True, scenario: str | None = None, horizon_s: float | None = None) -> dict:
    import torch

    actor, s = load_actor(checkpoint)
    params = compare.with_scenario(s.env, scenario) if scenario else s.env
    params = params.replace(**env_overrides) if env_overrides else params
    params = compare.horizon_params(params, horizon_s) if horizon_s else params
    gen = torch.Generator().manual_seed(seed)
    out = run(params, force_policy(actor, params, deterministic, gen), episodes, seed=seed)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    summary = {"checkpoint": str(checkpoint), "scenario_draws": scenario, "env_overrides": env_overrides or {}, "horizon_s": horizon_s,
               "deterministic": deterministic, **summarize(out, params)}
    rows = compare.episode_rows(out, params, seed)
    with open(outdir / "episodes.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    summary["left_envelope_vs_constants"] = compare.breach_correlations(rows)
    plots.save_trajectory_csv(out, params, outdir / "trajectory.csv")
    plots.trajectory(out, params, outdir / "trajectory.png", title=f"{s.algo['name']} ({'deterministic' if deterministic else 'stochastic'}), {checkpoint}")
    (outdir / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


@hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)
    episodes, seed, deterministic = require_int(c, "episodes", 1), require_int(c, "seed"), require_bool(c, "deterministic")
    overrides = c["env_overrides"]
    if overrides is not None and not isinstance(overrides, dict):
        raise ConfigError(f"env_overrides: must be a mapping of dotted env parameters, e.g. {{episode.x0: 2.3}}, got {overrides!r}")
    scenario, horizon = c["scenario_draws"], c["horizon_s"]
    if scenario is not None and not (compare.SCENARIOS / f"{scenario}.yaml").is_file():
        raise ConfigError(f"scenario_draws: no conf/scenario/{scenario}.yaml")
    if horizon is not None and (isinstance(horizon, bool) or not isinstance(horizon, (int, float)) or not horizon > 0):
        raise ConfigError(f"horizon_s: must be a number > 0 or null, got {horizon!r}")
    if not resolve_policy(c["checkpoint"]).exists():
        raise ConfigError(f"checkpoint: {c['checkpoint']} is neither a run directory, a checkpoint file nor a committed policy (policies/index.md)")
    outdir = Path(c["out_dir"] or Path("outputs") / "evaluate" / time.strftime("%Y-%m-%d_%H-%M-%S"))
    s = evaluate_checkpoint(c["checkpoint"], outdir, overrides or None, episodes, seed, deterministic, scenario, horizon)
    print(f"success {s['success_rate']:.0%}, recovery {fmt_time(s['recovery_time_s'])}, peak |v| {s['peak_speed_mps']:.3f} m/s, final |x| {s['final_abs_x_m']:.3f} m")
    if corr := s["left_envelope_vs_constants"]:
        print("left the envelope, correlation with the drawn constants: " + ", ".join(f"{k} {r:+.2f}" for k, r in corr.items()))
    print(f"wrote {outdir}/trajectory.csv, trajectory.png, summary.json, episodes.csv")


if __name__ == "__main__":
    main()
