"""Compare controllers and trained policies on the same scenarios (paper 5.5, Figs 21-23) beside
the time-optimal bound. See conf/compare.yaml.

    python experiments/compare.py +policies.wsr_e_ppo=outputs/train/wsr_e_ppo/<run>

Writes compare.csv, compare.md, trajectories.csv and trajectories.png to out_dir.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from wsr_ppo.analysis import compare
from wsr_ppo import controllers
from wsr_ppo.analysis.evaluation import fmt_time, force_policy
from wsr_ppo.run.checkpoint import checkpoint_of
from wsr_ppo.run.cli import clean_errors, load_actor, one_torch_thread, require_bool, require_int


def env_differences(trained, here) -> list[tuple[str, object, object]]:
    """(dotted key, trained value, value here) for every physics or episode parameter that differs;
    the reward, the scenario draws and whether episodes end at success are what a comparison sets
    itself, so they are not compared."""
    a, b = trained.to_dict(), here.to_dict()
    out = []
    for section in a:
        if section in ("reward", "scenario"):
            continue
        for key in a[section]:
            if (section, key) != ("episode", "terminate_on_success") and a[section][key] != b[section][key]:
                out.append((f"{section}.{key}", a[section][key], b[section][key]))
    return out


def build_policies(cfg: dict, params):
    """name -> policy(x, v) for every configured controller and trained policy."""
    require_int(cfg, "episodes", 1), require_int(cfg, "seed"), require_bool(cfg, "stochastic")
    for key in ("horizon_s", "rest_v_tol"):
        v = cfg.get(key)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0):
            raise ConfigError(f"{key}: must be a number > 0 or null, got {v!r}")
    for path in (cfg["policies"] or {}).values():
        checkpoint_of(path)  # a missing one before the controllers' braking curves (~3 s)
    policies = {name: controllers.make(spec, params, f"controllers.{name}") for name, spec in (cfg["controllers"] or {}).items()}
    for name, path in (cfg["policies"] or {}).items():
        actor, s = load_actor(path)
        if differ := env_differences(s.env, params):
            print(f"warning: policies.{name} was trained on another plant or episode than this comparison's: "
                  + ", ".join(f"env.{k} {a!r} (trained) vs {b!r} (here)" for k, a, b in differ), file=sys.stderr)
        import torch  # loaded by load_actor above; here, not at the top: bad input is refused before it (wsr_ppo.run.cli)

        gen = torch.Generator().manual_seed(cfg["seed"])
        policies[name] = force_policy(actor, params, deterministic=not cfg["stochastic"], generator=gen)
    if not policies:
        raise ConfigError("controllers: nothing to compare (no controllers and no policies)")
    return policies


@hydra.main(version_base="1.3", config_path="../conf", config_name="compare")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    params = from_dict(c["env"])
    policies = build_policies(c, params)
    one_torch_thread()
    outdir = Path(c["out_dir"] or HydraConfig.get().runtime.output_dir)
    outdir.mkdir(parents=True, exist_ok=True)
    rows, runs, sol = compare.compare(params, policies, c["episodes"], c["seed"], c.get("horizon_s"), c.get("rest_v_tol"))
    horizon = c.get("horizon_s") or params.episode.max_steps * params.episode.dt
    what = f"{params.hydro.mode} preset, {c['episodes']} episode(s), seed {c['seed']}, {horizon:g} s"
    compare.write_csv(rows, outdir / "compare.csv")
    compare.write_markdown(rows, outdir / "compare.md", f"Comparison: {what}")
    compare.write_trajectories(runs, sol, params, outdir / "trajectories.csv", outdir / "trajectories.png", f"Comparison: {what}")
    (outdir / "compare_config.json").write_text(json.dumps({k: c.get(k) for k in ("episodes", "seed", "stochastic", "horizon_s", "rest_v_tol", "controllers", "policies")}, indent=2))
    r0 = rows[0]
    print(f"{horizon:g} s horizon; ceilings: docking possible inside the envelope {r0['docking_possible']:.1%} "
          f"(bound {fmt_time(r0['bound_s'])}), under the actuator limits alone {r0['docking_possible_free']:.1%} (bound {fmt_time(r0['bound_free_s'])})")
    for r in rows:
        ratio = "-" if r["recovery_over_bound"] != r["recovery_over_bound"] else f"{r['recovery_over_bound']:.3f}"
        print(f"{r['controller']:<24} docked {r['docked']:>4.0%} ({r['docked_in_envelope']:.0%} inside the envelope)  recovery {fmt_time(r['recovery_time_s']):>8} (/ in-envelope bound {ratio})  "
              f"above envelope {r['envelope_time_share']:.2%} of steps, excess {1000 * max(0.0, r['envelope_excess_mps']):.2f} mm/s  "
              f"rest x {r['rest_x_m']:+.3f} m, |v| {1000 * r['final_abs_v_mps']:.2f} mm/s"
              + (f"  [{r['docked_impossible_in_envelope']:.1%} docked where impossible inside the envelope]" if r["docked_impossible_in_envelope"] else ""))
    print(f"wrote {outdir}/compare.csv, compare.md, trajectories.csv, trajectories.png")


if __name__ == "__main__":
    main()
