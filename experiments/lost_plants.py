"""Which held-out compound plants every controller loses, by the water's push at the dock speed.

    python experiments/lost_plants.py    # = make lost-plants -> docs/results/safe_docking/lost_plants.{csv,md,png}

Reads each controller's outcome on every held-out draw (docs/results/robustness/outcomes.csv.gz,
written by make robustness; no controller of the table is run again), computes each draw's net
hydrodynamic force at the envelope's dock speed (wsr_ppo/analysis/lost_plants.py), and tabulates the
share of the draws docked inside the envelope by that push. Then it flies the load-cell tracker
``told.base`` (conf/compare.yaml) on the same draws at each margin of ``told.margins``: as it is,
reading the push from a fit of the force balance (envelope_load_cell_fit: deployable), and told each
draw's true push (ToldPushTracker: privileged, an instrument, not a controller of record; no margin
is tuned or chosen here), beside each margin's nominal recovery / bound. ``runs``
({group: [run directory or committed policy, ...]}, none by default) adds learned policies that the
robustness table does not hold (a ladder round's probes), flown here on the same draws:

    python experiments/lost_plants.py out_dir=docs/results/safe_docking/round20 \
        'runs={told_push_0999: [outputs/ladder_safe/probe_told_push_0999_seed0, outputs/ladder_safe/probe_told_push_0999_seed1]}'

Writes to out_dir:
  lost_plants.csv   one row per push bin: its draws, those possible inside the envelope, every share
  lost_plants.md    that table, and the three trackers' margins: nominal recovery, the draws kept
  lost_plants.png   the figure (the groups of ``figure``, the three trackers, the draws per bin)
"""

from __future__ import annotations

import csv
import gzip
import math
from pathlib import Path

import hydra
import numpy as np
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from envs.scenarios import nominal_dock_push
from wsr_ppo import controllers
from wsr_ppo.analysis import compare
from wsr_ppo.analysis.lost_plants import ToldPushTracker, by_push, push_of_draws
from wsr_ppo.run.checkpoint import checkpoint_of
from wsr_ppo.run.cli import clean_errors, one_torch_thread, require_int

ROOT = Path(__file__).resolve().parent.parent
_EXPERIMENTS = str(ROOT / "experiments")
DOCKED_IN_ENVELOPE = 4  # experiments/robustness.py: CODE["docked_in_envelope"]


def _members(c: dict):
    import sys

    if _EXPERIMENTS not in sys.path:
        sys.path.insert(0, _EXPERIMENTS)
    from robustness import members

    return members(c)


def read_outcomes(path: Path, scenario: str, episodes: int) -> dict[str, np.ndarray]:
    """{column: (episodes,) int} of outcomes.csv.gz's rows of ``scenario``, in draw order."""
    with gzip.open(path, "rt", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["scenario"] == scenario]
    if [int(r["draw"]) for r in rows] != list(range(episodes)):
        raise ConfigError(f"outcomes_csv: {path} holds {len(rows)} draws of {scenario}, not draws 0-{episodes - 1} "
                          "(`python experiments/robustness.py` writes it with the same episodes)")
    return {k: np.array([int(r[k]) for r in rows]) for k in rows[0] if k not in ("scenario", "draw")}


def kept_by_group(codes: dict[str, np.ndarray], groups: dict) -> dict[str, np.ndarray]:
    """{group: (members, draws) bool} docked inside the envelope."""
    out = {}
    for group, mems in groups.items():
        missing = [n for n, _ in mems if n not in codes]
        if missing:
            raise ConfigError(f"outcomes_csv: no column {missing[0]!r} (run `python experiments/robustness.py` with this config)")
        out[group] = np.stack([(codes[n] & DOCKED_IN_ENVELOPE) > 0 for n, _ in mems])
    return out


def told_runs(c: dict, params, plants, push: np.ndarray, solved) -> tuple[list[dict], dict[str, np.ndarray]]:
    """The told tracker, its base and the base reading the fitted push (envelope_load_cell_fit,
    deployable) at each margin: rows (margin, nominal / bound, kept as it is, fitted, told) and
    {name: kept (draws,)} for the bin table."""
    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    base = dict(spec[c["told"]["base"]])
    base.pop("kind")
    nominal = compare.horizon_params(params, c["horizon_s"])
    rows, kept = [], {}
    for margin in [base["margin"], *c["told"]["margins"]]:
        kw = {**base, "margin": float(margin)}
        pols = {f"load_cell_m{margin:.3f}": controllers.make({"kind": "envelope_load_cell", **kw}, plants, "told.base"),
                f"fit_m{margin:.3f}": controllers.make({"kind": "envelope_load_cell_fit", **kw}, plants, "told.base"),
                f"told_m{margin:.3f}": ToldPushTracker(plants, push, **kw)}
        pe: dict = {}
        compare.compare(plants, pols, c["episodes"], c["seed"], None, c["rest_v_tol"], per_episode=pe, solved=solved, keep_runs=False)
        nom = compare.compare(nominal, {"load_cell": controllers.make({"kind": "envelope_load_cell", **kw}, nominal, "told.base"),
                                        "fit": controllers.make({"kind": "envelope_load_cell_fit", **kw}, nominal, "told.base"),
                                        "told": ToldPushTracker(nominal, np.array([nominal_dock_push(nominal)]), **kw)}, 1, 0, None, c["rest_v_tol"], keep_runs=False)[0]
        row = {"margin": float(margin)}
        for r in nom:
            row[f"nominal_docked_in_envelope_{r['controller']}"] = r["docked_in_envelope"]
            row[f"nominal_over_bound_{r['controller']}"] = r["recovery_over_bound"]
        for name in pols:
            kept[name] = pe[name]["docked"] & compare.keeps_envelope(pe[name])
            row["kept_" + name.split("_m")[0]] = float(kept[name].mean())
        rows.append(row)
    return rows, kept


def fitted_runs(c: dict, params, plants, solved) -> tuple[list[dict], dict[str, np.ndarray]]:
    """Each load-cell tracker of ``fitted`` with its push fitted (envelope_load_cell_fit, its own
    parameters unchanged): rows (name, nominal recovery / bound, force TV, largest step, as it is and
    fitted) and {name + "_fit": kept (draws,)} for the bin table."""
    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    nominal = compare.horizon_params(params, c["horizon_s"])
    rows, kept = [], {}
    for name in c.get("fitted") or []:
        kw = dict(spec[name])
        kw.pop("kind")
        fit = {"kind": "envelope_load_cell_fit", **kw}
        pe: dict = {}
        compare.compare(plants, {name: controllers.make(fit, plants, f"fitted.{name}")}, c["episodes"], c["seed"], None, c["rest_v_tol"],
                        per_episode=pe, solved=solved, keep_runs=False)
        kept[name + "_fit"] = pe[name]["docked"] & compare.keeps_envelope(pe[name])
        nom = compare.compare(nominal, {"as_is": controllers.make(spec[name], nominal, f"fitted.{name}"),
                                        "fit": controllers.make(fit, nominal, f"fitted.{name}")}, 1, 0, None, c["rest_v_tol"], keep_runs=False)[0]
        row = {"controller": name}
        for r in nom:
            for key in ("docked_in_envelope", "recovery_over_bound", "force_tv_N", "force_max_step_N"):
                row[f"nominal_{key}_{r['controller']}"] = r[key]
        rows.append(row)
    return rows, kept


def _pct(v: float) -> str:
    return "-" if math.isnan(v) else f"{v:.0%}"


def _bin(r: dict) -> str:
    lo = "-inf" if math.isinf(r["push_lo_N"]) else f"{r['push_lo_N']:g}"
    hi = "inf" if math.isinf(r["push_hi_N"]) else f"{r['push_hi_N']:g}"
    return f"({lo}, {hi}]"


def report(bins: list[dict], told: list[dict], fitted: list[dict], c: dict, push_nominal: float, possible: np.ndarray, low_share: float,
           overall: dict[str, float]) -> str:
    names = [k for k in bins[0] if k not in ("push_lo_N", "push_hi_N", "draws", "possible")]
    groups = [n for n in names if not n.startswith(("load_cell_m", "fit_m", "told_m"))]
    lines = ["# Which compound plants are lost (experiments/lost_plants.py, conf/lost_plants.yaml)", "",
             f"{c['episodes']} held-out {c['plants']} draws (seed {c['seed']}), {c['horizon_s']:g} s; every controller's outcome read from "
             f"`{c['outcomes_csv']}`. The push: each draw's net hydrodynamic force at the envelope's dock speed, H(-v_min) [N] (outward, "
             f"braking, when > 0), {push_nominal:.0f} N on the nominal plant; the last decimetres to the dock are a coast braked by it alone. "
             f"Possible inside the envelope: {possible.mean():.1%} of the draws; {low_share:.1%} of the possible ones push by 100 N or less.", "",
             "Share of each bin's draws docked inside the envelope (a learned group: pooled over its seeds):", "",
             "| push [N] | draws | possible | " + " | ".join(groups) + " |", "|---" * (3 + len(groups)) + "|"]
    lines += [f"| {_bin(r)} | {r['draws']} | {r['possible']} | " + " | ".join(_pct(r[g]) for g in groups) + " |" for r in bins]
    lines += ["", f"The load-cell tracker `{c['told']['base']}` (conf/compare.yaml) at each margin: as it is (the push extrapolated "
              "from the current speed with the nominal drag's shape); reading the push from a least-squares fit of the force balance "
              "since the episode began (`envelope_load_cell_fit`, wsr_ppo/controllers/push_fit.py: deployable, the state and the load "
              "cell only; its prior and residual fixed by physics in advance); and told each draw's true push (`ToldPushTracker`, "
              "privileged: an instrument, not a controller of record). The margins are a fixed grid, none is chosen. On the nominal "
              "plant the told value is the nominal one, from which the load cell's estimates depart only by their observers' errors "
              "(tests/test_lost_plants.py, tests/test_push_fit.py):", "",
              "| margin | nominal / in-envelope bound: as it is | fitted | told | docked inside the envelope: as it is | the push fitted "
              "(deployable) | told the push | ceiling |",
              "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['margin']:.3f} | {r['nominal_over_bound_load_cell']:.4f} | {r['nominal_over_bound_fit']:.4f} | "
              f"{r['nominal_over_bound_told']:.4f} | {r['kept_load_cell']:.1%} | {r['kept_fit']:.1%} | {r['kept_told']:.1%} | "
              f"{possible.mean():.1%} |" for r in told]
    if fitted:
        lines += ["", "The load-cell trackers of `fitted` with their push fitted (`envelope_load_cell_fit`: each tracker's own parameters, "
                  "only its estimate of the push replaced; none re-tuned). Nominal plant, 200 s, as it is / fitted; held-out draws "
                  "docked inside the envelope, as it is (outcomes.csv.gz) / fitted (flown here):", "",
                  "| controller | nominal / bound | force TV [N] | largest step [N] | docked inside the envelope: as it is | the push fitted | ceiling |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {r['controller']} | {r['nominal_recovery_over_bound_as_is']:.4f} / {r['nominal_recovery_over_bound_fit']:.4f} | "
                  f"{r['nominal_force_tv_N_as_is']:.0f} / {r['nominal_force_tv_N_fit']:.0f} | "
                  f"{r['nominal_force_max_step_N_as_is']:.0f} / {r['nominal_force_max_step_N_fit']:.0f} | {overall[r['controller']]:.1%} | "
                  f"{overall[r['controller'] + '_fit']:.1%} | {possible.mean():.1%} |" for r in fitted]
    told_cols = [n for n in names if n.startswith(("load_cell_m", "fit_m", "told_m"))]
    lines += ["", "The same by push bin:", "", "| push [N] | " + " | ".join(told_cols) + " |", "|---" * (1 + len(told_cols)) + "|"]
    lines += [f"| {_bin(r)} | " + " | ".join(_pct(r[n]) for n in told_cols) + " |" for r in bins]
    return "\n".join(lines) + "\n"


def nominal_ratios(c: dict, params, groups: dict) -> dict[str, float]:
    """{group of ``figure``: its nominal recovery / in-envelope bound (the median over its seeds; inf: not docked)}."""
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.cli import load_actor

    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    out = {}
    for group in [*c["figure"], *(c.get("runs") or {})]:
        pols = {n: force_policy(load_actor(n)[0], params) if t == "learned" else controllers.make(spec[n], params, f"controllers.{n}") for n, t in groups[group]}
        rows = compare.compare(params, pols, 1, 0, c["horizon_s"], c["rest_v_tol"], keep_runs=False)[0]
        out[group] = float(np.median([r["recovery_over_bound"] if r["docked"] == 1.0 else math.inf for r in rows]))
    return out


def figure(bins: list[dict], told: list[dict], ratios: dict[str, float], c: dict, path: Path) -> None:
    from wsr_ppo.analysis.plots import _pyplot

    plt = _pyplot()
    fig, (ax, axn) = plt.subplots(2, 1, figsize=(12.0, 6.4), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    x = np.arange(len(bins))
    colors = plt.get_cmap("tab20").colors
    cols = [k for k in bins[0] if k.startswith(("load_cell_m", "fit_m", "told_m"))]
    first, last = cols[0], cols[-1]  # the base at its own margin, told at the slowest
    fast, fast_fit, fast_told, slow = (told[i][f"nominal_over_bound_{k}"] for i, k in ((0, "load_cell"), (0, "fit"), (0, "told"), (-1, "told")))
    def label(g):
        return f"{g} ({ratios[g]:.3f} x)" if math.isfinite(ratios[g]) else f"{g} (half its seeds or more not docked nominally)"

    series = [(g, "-", "o", label(g)) for g in c["figure"]] + [(g, "-.", "s", label(g)) for g in c.get("runs") or {}] + [
        (first, "--", "^", f"{c['told']['base'].replace('envelope_tracking_load_cell_robust_feasible', 'load-cell tracker')} ({fast:.3f} x)"),
        (first.replace("load_cell", "fit"), (0, (5, 1, 1, 1)), "D", f"the same reading the fitted push (deployable; {fast_fit:.3f} x)"),
        (first.replace("load_cell", "told"), "--", "v", f"the same told the push (privileged; {fast_told:.3f} x)"),
        (last.replace("load_cell", "told"), ":", "v", f"told the push, margin {told[-1]['margin']:.2f} ({slow:.3f} x)")]
    for i, (name, ls, marker, label) in enumerate(series):
        ax.plot(x, [100 * r[name] for r in bins], ls=ls, marker=marker, color=colors[i % len(colors)], label=label)
    ax.plot(x, [100 * r["possible"] / r["draws"] if r["draws"] else math.nan for r in bins], "k-", lw=5, alpha=0.25, zorder=0,
            label="ceiling: possible inside the envelope")
    ax.set_ylabel("docked inside the envelope [%]")
    ax.set_ylim(-3, 103)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5, framealpha=0.95, title="(n x): nominal recovery / in-envelope bound",
              title_fontsize=7.5)
    axn.bar(x, [r["draws"] for r in bins], color="0.75", label="draws")
    axn.bar(x, [r["possible"] for r in bins], color="0.4", label="possible inside the envelope")
    axn.set_ylabel("draws")
    axn.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5)
    axn.set_xticks(x, [_bin(r).replace(", ", ",\n") for r in bins], fontsize=8)
    axn.set_xlabel("the water's push at the dock speed, H(-v_min) [N] (nominal plant: 169 N)")
    ax.set_title(f"held-out {c['plants']} draws (seed {c['seed']}) by the plant's push at the dock speed")
    fig.tight_layout()
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)


def check(c: dict) -> dict:
    """The groups of the robustness table, every key checked before any work."""
    require_int(c, "episodes", 1), require_int(c, "seed")
    if c["plants"] not in ("compound", "compound_tied"):
        raise ConfigError(f"plants: 'compound' or 'compound_tied', got {c['plants']!r}")
    edges = c["edges"]
    if (not isinstance(edges, list) or len(edges) < 2 or any(isinstance(e, bool) or not isinstance(e, (int, float)) for e in edges)
            or any(b <= a for a, b in zip(edges, edges[1:]))):
        raise ConfigError(f"edges: an ascending list of at least two numbers [N], got {edges!r}")
    if not (ROOT / c["outcomes_csv"]).is_file():
        raise ConfigError(f"outcomes_csv: {c['outcomes_csv']} does not exist (`python experiments/robustness.py` writes it)")
    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    base = c["told"]["base"]
    if spec.get(base, {}).get("kind") != "envelope_load_cell":
        raise ConfigError(f"told.base: not a load-cell tracker (kind envelope_load_cell) of conf/compare.yaml: {base!r}")
    fitted = c.get("fitted") or []
    if not isinstance(fitted, list) or any(spec.get(n, {}).get("kind") != "envelope_load_cell" for n in fitted):
        bad = fitted if not isinstance(fitted, list) else next(n for n in fitted if spec.get(n, {}).get("kind") != "envelope_load_cell")
        raise ConfigError(f"fitted: not a load-cell tracker (kind envelope_load_cell) of conf/compare.yaml: {bad!r}")
    margins = c["told"]["margins"]
    if not isinstance(margins, list) or any(isinstance(m, bool) or not isinstance(m, (int, float)) or not 0 < m <= 1 for m in margins):
        raise ConfigError(f"told.margins: a list of numbers in (0, 1], got {margins!r}")
    groups = _members(c)
    unknown = [g for g in [*c["figure"], *fitted] if g not in groups]
    if unknown:
        key = "figure" if unknown[0] in c["figure"] else "fitted"
        raise ConfigError(f"{key}: {unknown[0]!r} is not a group of the robustness table (known: {sorted(groups)})")
    runs = c.get("runs") or {}
    if not isinstance(runs, dict) or any(not isinstance(v, list) or not v for v in runs.values()):
        raise ConfigError(f"runs: a mapping of group -> a list of run directories or committed policies, got {runs!r}")
    clash = [g for g in runs if g in groups]
    if clash:
        raise ConfigError(f"runs.{clash[0]}: the name is a group of the robustness table")
    groups = {**groups, **{g: [(str(n), "learned") for n in names] for g, names in runs.items()}}
    for group in [*c["figure"], *runs]:
        for name, tuning in groups[group]:
            if tuning == "learned":
                checkpoint_of(name)  # a missing policy fails here, before torch is imported
    return groups


def fly_runs(c: dict, plants, solved, groups: dict) -> dict[str, np.ndarray]:
    """{group of ``runs``: (members, draws) bool} docked inside the envelope, flown on the draws."""
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.cli import load_actor

    out = {}
    for group in c.get("runs") or {}:
        pols = {n: force_policy(load_actor(n)[0], plants) for n, _ in groups[group]}
        pe: dict = {}
        compare.compare(plants, pols, c["episodes"], c["seed"], None, c["rest_v_tol"], per_episode=pe, solved=solved, keep_runs=False)
        out[group] = np.stack([pe[n]["docked"] & compare.keeps_envelope(pe[n]) for n in pols])
    return out


@hydra.main(config_path="../conf", config_name="lost_plants", version_base="1.3")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    groups = check(c)
    one_torch_thread()
    codes = read_outcomes(ROOT / c["outcomes_csv"], c["plants"], c["episodes"])
    runs = list(c.get("runs") or {})
    kept = kept_by_group(codes, {g: m for g, m in groups.items() if g not in runs})
    params = from_dict(c["env"])
    plants = compare.horizon_params(compare.scenario_params(params, c["plants"]), c["horizon_s"])
    push = push_of_draws(plants, c["episodes"], c["seed"])
    solved = compare.bounds(plants, c["episodes"], c["seed"])
    possible = solved[0] <= plants.episode.max_steps * plants.episode.dt
    if not np.array_equal(possible, codes["possible"] > 0):
        raise ConfigError(f"outcomes_csv: its 'possible' column is not that of these draws (seed {c['seed']}, {c['episodes']} episodes)")
    kept.update(fly_runs(c, plants, solved, groups))
    told, told_kept = told_runs(c, params, plants, push, solved)
    fitted, fitted_kept = fitted_runs(c, params, plants, solved)
    kept.update(fitted_kept)
    bins = by_push(push, possible, {**kept, **told_kept}, c["edges"])
    out = Path(c["out_dir"])
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "lost_plants.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(bins[0]))
        w.writeheader()
        w.writerows(bins)
    low = float((possible & (push <= 100.0)).sum() / possible.sum())
    overall = {g: float(k.mean()) for g, k in kept.items()}
    text = report(bins, told, fitted, c, nominal_dock_push(params), possible, low, overall)
    (out / "lost_plants.md").write_text(text)
    figure(bins, told, nominal_ratios(c, compare.horizon_params(params, c["horizon_s"]), groups), c, out / "lost_plants.png")
    print(text)
    print(f"wrote {out}/lost_plants.csv, lost_plants.md, lost_plants.png")


if __name__ == "__main__":
    main()
