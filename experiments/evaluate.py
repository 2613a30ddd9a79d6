"""Evaluate a trained policy: trajectory (x, v, command force, tension, current, pressure,
friction, reward) as CSV and a plot, plus summary statistics. See conf/evaluate.yaml.

    python experiments/evaluate.py checkpoint=outputs/train/wsr_e_ppo/<run>
"""

from __future__ import annotations

import json
from pathlib import Path

import hydra
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from envs.closed_loop import run
from wsr_ppo import plots
from wsr_ppo.evaluation import force_policy, summarize
from wsr_ppo.train import load_actor


def evaluate_checkpoint(checkpoint: str | Path, outdir: str | Path, env_overrides: dict | None = None, episodes: int = 1,
                        seed: int = 0, deterministic: bool = True) -> dict:
    actor, s = load_actor(checkpoint)
    params = s.env.replace(**env_overrides) if env_overrides else s.env
    gen = torch.Generator().manual_seed(seed)
    out = run(params, force_policy(actor, params, deterministic, gen), episodes, seed=seed)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    summary = {"checkpoint": str(checkpoint), "env_overrides": env_overrides or {}, "deterministic": deterministic, **summarize(out, params)}
    plots.save_trajectory_csv(out, params, outdir / "trajectory.csv")
    plots.trajectory(out, params, outdir / "trajectory.png", title=f"{s.algo['name']} ({'deterministic' if deterministic else 'stochastic'}), {checkpoint}")
    (outdir / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


@hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    outdir = Path(HydraConfig.get().runtime.output_dir)
    overrides = OmegaConf.to_container(cfg.env_overrides, resolve=True) if cfg.env_overrides else None
    s = evaluate_checkpoint(cfg.checkpoint, outdir, overrides, cfg.episodes, cfg.seed, cfg.deterministic)
    t = s["recovery_time_s"]
    print(f"success {s['success_rate']:.0%}, recovery {t:.1f} s, peak |v| {s['peak_speed_mps']:.3f} m/s, final |x| {s['final_abs_x_m']:.3f} m")
    print(f"wrote {outdir}/trajectory.csv, trajectory.png, summary.json")


if __name__ == "__main__":
    main()
