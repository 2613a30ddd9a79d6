"""Tuning of the classical controllers (conf/tune.yaml).

    python experiments/tune.py                      # nominal grid: outputs/tune/<time>/<kind>.csv
    python experiments/tune.py mode=robust          # robust Optuna searches: .../robust_<search>.csv
    python experiments/tune.py out_dir=docs/results/tuning

Nominal: each CSV ranks every combination of the grid on the nominal scenario (best first,
wsr_ppo.controllers.tuning.rank); the first row of each is what conf/compare.yaml uses.
Robust: every trial of the Optuna search on the learned controller's training draws, in trial
order (wsr_ppo.controllers.tuning.robust_search), one file per search; the best trial over the
searches of a controller is ``<controller>_robust`` in conf/compare.yaml, and over its searches
with ``feasible: envelope`` (the draws that can dock inside the envelope, the training draws of
experiment=safe_docking) ``<controller>_robust_feasible``. A search with ``nominal_limits`` admits only
the parameter sets that meet them on the nominal plant (wsr_ppo.controllers.tuning); its best admissible
trial is ``<controller>_robust_feasible_<search's suffix>``.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from wsr_ppo.controllers.tuning import check_nominal_limits, grid_search, robust_search
from wsr_ppo.run.cli import clean_errors, require_int
from wsr_ppo.analysis.evaluation import fmt_time

ROOT = Path(__file__).resolve().parent.parent


def _write(rows: list[dict], path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        # a run that never docked has no recovery time: nan, as in every other CSV
        w.writerows({k: (math.nan if isinstance(v, float) and math.isinf(v) else v) for k, v in r.items()} for r in rows)


def robust(c: dict, params, outdir: Path) -> None:
    """mode=robust: Optuna's search of every entry of ``robust.searches`` (or those in
    ``robust.only``) on the training draws, each starting from its controller's nominal tuning in
    conf/compare.yaml -> robust_<search>.csv."""
    import sys

    sys.path.insert(0, str(ROOT / "experiments"))
    from wsr_ppo.analysis.compare import scenario_params
    from wsr_ppo.analysis.compare import horizon_params

    r = c["robust"]
    for key, low in (("seed", 0), ("draws", 1), ("trials", 1), ("sampler_seed", 0)):
        require_int({f"robust.{key}": r.get(key)}, f"robust.{key}", low)
    searches = r["searches"] or {}
    only = r.get("only")
    for name in only or []:
        if name not in searches:
            raise ConfigError(f"robust.only: {name!r} is not a search of robust.searches (known: {sorted(searches)})")
    nominal = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    for name, spec in searches.items():
        if spec.get("controller") not in nominal or nominal[spec["controller"]]["kind"] == "constant":
            raise ConfigError(f"robust.searches.{name}.controller: not a tunable controller of conf/compare.yaml, got {spec.get('controller')!r}")
        if spec.get("feasible", "all") not in ("all", "envelope"):
            raise ConfigError(f"robust.searches.{name}.feasible: must be 'all' or 'envelope', got {spec['feasible']!r}")
        check_nominal_limits(spec.get("nominal_limits"), f"robust.searches.{name}.nominal_limits")
    p = horizon_params(scenario_params(params, r["scenario"]), r["horizon_s"])
    nominal_plant = horizon_params(params, r["horizon_s"])  # nominal_limits' plant: nominal, from the nominal start
    done = []
    for name, spec in searches.items():
        if only and name not in only:
            continue
        ctrl = nominal[spec["controller"]]
        start = {k: v for k, v in ctrl.items() if k != "kind"}
        ps = p.replace(**{"scenario.feasible": spec.get("feasible", "all")})
        rows = robust_search(ctrl["kind"], spec["space"], spec.get("fixed") or {}, start, ps, r["draws"], r["seed"],
                             r["trials"], r["sampler_seed"], r["rest_v_tol"], spec.get("nominal_limits"), nominal_plant)
        _write(rows, outdir / f"robust_{name}.csv")
        done.append(outdir / f"robust_{name}.csv")
        admissible = [row for row in rows if row.get("admissible", True)]
        if not admissible:
            print(f"{name:<26} none of {len(rows)} trials meets nominal_limits {spec['nominal_limits']}", flush=True)
            continue
        best = max(admissible, key=lambda row: row["score"])
        print(f"{name:<26} best of {len(rows)} trials (#{best['trial']}): " + ", ".join(f"{k}={best[k]:.4g}" for k in list(spec["space"]) + list(spec.get("fixed") or {}))
              + f"  -> docked {best['docked']:.0%}, inside the envelope {best['docked_in_envelope']:.0%}, recovery / bound {best['recovery_over_bound']:.3f}"
              + f"  (nominal tuning, trial 0: {rows[0]['docked']:.0%}, {rows[0]['docked_in_envelope']:.0%}, {rows[0]['recovery_over_bound']:.3f})", flush=True)
    print(f"wrote {', '.join(str(d) for d in done)}")


@hydra.main(version_base="1.3", config_path="../conf", config_name="tune")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    require_int(c, "seed")
    if c["mode"] not in ("nominal", "robust"):
        raise ConfigError(f"mode: must be 'nominal' or 'robust', got {c['mode']!r}")
    params = from_dict(c["env"])
    outdir = Path(cfg.out_dir or HydraConfig.get().runtime.output_dir)
    outdir.mkdir(parents=True, exist_ok=True)
    if c["mode"] == "robust":
        return robust(c, params, outdir)
    for kind, grid in OmegaConf.to_container(cfg.grids, resolve=True).items():
        rows = grid_search(kind, {k: [float(v) for v in vals] for k, vals in grid.items()}, params, seed=int(cfg.seed))
        _write(rows, outdir / f"{kind}.csv")
        best = rows[0]
        print(f"{kind:<9} best of {len(rows):>4}: " + ", ".join(f"{k}={best[k]:g}" for k in grid)
              + f"  -> docked={best['docked']}, recovery {fmt_time(best['recovery_time_s'])}, final |x|={best['final_abs_x_m']:.3f} m")
    print(f"wrote {', '.join(str(outdir / f'{kind}.csv') for kind in cfg.grids)}")


if __name__ == "__main__":
    main()
