"""The robust frontier on the compound draws, and every controller of the robustness table on it.

    python experiments/frontier.py       # = make frontier -> docs/results/safe_docking/frontier.{csv,md,png}

The frontier (wsr_ppo/analysis/frontier.py): for each target share q, the share of the held-out
compound draws kept inside the velocity envelope by a controller that brings every plant to the
same states and follows the dock-crossing curve that q of them keep, beside the nominal recovery
that costs (in-envelope bound under that curve / the in-envelope bound). Each controller's point:
its nominal recovery / bound (deterministic, ``horizon_s``; a learned group: the median over its
seeds) and its share of the same draws docked inside the envelope (robustness.csv, pooled over a
group's seeds). Writes to out_dir:
  frontier.csv          the frontier, one row per target share
  frontier_points.csv   one row per controller (group)
  frontier.md           both tables and the ceiling
  frontier.png          the figure
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import hydra
import numpy as np
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from wsr_ppo import controllers
from wsr_ppo.analysis import compare
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.analysis.frontier import frontier
from wsr_ppo.run.cli import clean_errors, load_actor, require_int

ROOT = Path(__file__).resolve().parent.parent
_EXPERIMENTS = str(ROOT / "experiments")


def _members(c: dict):
    import sys

    if _EXPERIMENTS not in sys.path:
        sys.path.insert(0, _EXPERIMENTS)
    from robustness import members

    return members(c)


def points(c: dict, params) -> list[dict]:
    """Every group of the robustness table: nominal recovery / bound and the compound rate."""
    with open(ROOT / c["robustness_csv"], newline="") as f:
        rob = [r for r in csv.DictReader(f) if r["scenario"] == c["plants"] and r["measure"] == "docked_in_envelope"]
    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    out = []
    for group, mems in _members(c).items():
        mine = [r for r in rob if r["group"] == group and r["member"] == ("pooled" if len(mems) > 1 else mems[0][0])]
        if len(mine) != 1 or int(mine[0]["episodes"]) != c["episodes"] * len(mems):
            raise ConfigError(f"robustness_csv: no {c['plants']} row of {group} over {c['episodes']} draws x {len(mems)} in {c['robustness_csv']} "
                              "(`python experiments/robustness.py` writes it)")
        pols = {n: force_policy(load_actor(n)[0], params) if t == "learned" else controllers.make(spec[n], params, f"controllers.{n}") for n, t in mems}
        rows = compare.compare(params, pols, 1, 0, c["horizon_s"], c["rest_v_tol"], keep_runs=False)[0]
        ratios = [r["recovery_over_bound"] if r["docked"] == 1.0 else math.inf for r in rows]
        out.append({"group": group, "tuning": mems[0][1], "seeds": len(mems), "nominal_docked": sum(r["docked"] for r in rows),
                    "nominal_over_bound_median": float(np.median(ratios)), "nominal_over_bound_worst": float(max(ratios)),
                    "docked_in_envelope": float(mine[0]["rate"]), "wilson_lo": float(mine[0]["wilson_lo"]), "wilson_hi": float(mine[0]["wilson_hi"]),
                    "docking_possible": float(mine[0]["docking_possible"])})
    return out


def _write(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def report(front: list[dict], pts: list[dict], c: dict) -> str:
    ceiling = pts[0]["docking_possible"]
    lines = ["# The robust frontier on the compound draws (experiments/frontier.py, conf/frontier.yaml)", "",
             f"{c['episodes']} held-out {c['plants']} draws (seed {c['seed']}), {c['horizon_s']:g} s. The frontier: a controller that brings every plant to the same "
             "states (as one cruising at the envelope's 0.05 m/s does) and follows the dock-crossing curve that a share q of the plants keep; "
             "'kept' = the draws whose own curve lies above it everywhere (they cross the dock at <= 6 mm/s), 'nominal / bound' = the nominal "
             "plant's in-envelope bound under that curve over its in-envelope bound. Not a bound for every policy on (x, v) "
             "(wsr_ppo/analysis/frontier.py says why).", "",
             f"Ceiling: docking possible inside the envelope on {ceiling:.1%} of the draws.", "",
             "| target share q | kept inside the envelope | nominal / in-envelope bound |", "|---|---|---|"]
    lines += [f"| {r['share']:.3f} | {r['kept_in_envelope']:.1%} | {r['nominal_over_bound']:.3f} |" for r in front]
    lines += ["", "Every controller of the robustness table (docs/results/robustness/), its nominal recovery / bound (median over a group's seeds) "
              "and its share of the same draws docked inside the envelope, beside the frontier's share at its nominal recovery:", "",
              "| controller | tuning | nominal docked | nominal / bound, median (worst) | docked inside the envelope [Wilson 95%] | frontier at its nominal recovery |",
              "|---|---|---|---|---|---|"]
    for p in pts:
        at = _frontier_at(front, p["nominal_over_bound_median"])
        lines.append(f"| {p['group']} | {p['tuning']} | {p['nominal_docked']:g}/{p['seeds']} | {p['nominal_over_bound_median']:.3f} ({p['nominal_over_bound_worst']:.3f}) | "
                     f"{p['docked_in_envelope']:.1%} [{p['wilson_lo']:.1%}, {p['wilson_hi']:.1%}] | {'-' if at is None else f'{at:.1%}'} |")
    return "\n".join(lines) + "\n"


def _frontier_at(front: list[dict], ratio: float) -> float | None:
    """The most the frontier keeps at a nominal recovery / bound of at most ``ratio``."""
    ok = [r["kept_in_envelope"] for r in front if r["nominal_over_bound"] <= ratio]
    return max(ok) if ok and math.isfinite(ratio) else None


def figure(front: list[dict], pts: list[dict], path: Path) -> None:
    from wsr_ppo.analysis.plots import _pyplot

    plt = _pyplot()
    f = [r for r in front if math.isfinite(r["nominal_over_bound"])]
    fig, ax = plt.subplots(figsize=(10.5, 4.8))
    ax.plot([r["nominal_over_bound"] for r in f], [100 * r["kept_in_envelope"] for r in f], "k-", lw=1.5, label="frontier: one coast curve for every plant")
    ax.axhline(100 * pts[0]["docking_possible"], color="0.5", ls="--", lw=1, label="ceiling: possible inside the envelope")
    markers = {"learned": "o", "nominal": "s", "robust": "D"}
    colors = plt.get_cmap("tab20").colors  # 20 distinct colours: the default cycle's 10 repeat beyond 10 points
    for i, p in enumerate(pts):
        if not math.isfinite(p["nominal_over_bound_median"]):
            continue
        y = 100 * p["docked_in_envelope"]
        hollow = p["group"].endswith("_feasible")  # tuned on the feasible plants: often on top of the all-plant tuning
        ax.errorbar(p["nominal_over_bound_median"], y, yerr=[[y - 100 * p["wilson_lo"]], [100 * p["wilson_hi"] - y]], fmt=markers[p["tuning"]],
                    ms=11 if hollow else 7, mfc="none" if hollow else None, mew=1.6 if hollow else None, capsize=3, color=colors[i % len(colors)],
                    label=f"{p['group']} ({p['tuning']})")
    ax.axvline(1.05, color="tab:red", ls=":", lw=1, label="target: 1.05 x bound")
    ax.set_xlabel("nominal recovery / in-envelope time-optimal bound")
    ax.set_ylabel("compound draws docked inside the envelope [%]")
    ax.set_xlim(0.98, 2.0)
    ax.set_ylim(-2, 100)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5, framealpha=0.95)  # outside: no point hidden
    fig.tight_layout()
    fig.savefig(path, dpi=150, bbox_inches="tight")  # the legend outside the axes is kept whole
    plt.close(fig)


@hydra.main(config_path="../conf", config_name="frontier", version_base="1.3")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    require_int(c, "episodes", 1), require_int(c, "seed"), require_int(c, "grid", 10)
    if c["plants"] not in ("compound", "compound_tied"):
        raise ConfigError(f"plants: the frontier compares plants from one start: 'compound' or 'compound_tied', got {c['plants']!r}")
    shares = c["shares"]
    if not shares or any(isinstance(q, bool) or not isinstance(q, (int, float)) or not 0 < q <= 1 for q in shares):
        raise ConfigError(f"shares: a list of numbers in (0, 1], got {shares!r}")
    if not (ROOT / c["robustness_csv"]).is_file():
        raise ConfigError(f"robustness_csv: {c['robustness_csv']} does not exist (`python experiments/robustness.py` writes it)")
    params = from_dict(c["env"])
    _members(c)
    for g in (c["learned"] or {}).values():
        for name in g:
            load_actor(name)  # a missing policy fails here, before any work
    params = compare.horizon_params(params, c["horizon_s"])
    front = frontier(params, compare.scenario_params(params, c["plants"]), c["episodes"], c["seed"], shares, c["grid"])
    pts = points(c, params)
    out = Path(c["out_dir"])
    out.mkdir(parents=True, exist_ok=True)
    _write(out / "frontier.csv", front)
    _write(out / "frontier_points.csv", pts)
    text = report(front, pts, c)
    (out / "frontier.md").write_text(text)
    figure(front, pts, out / "frontier.png")
    print(text)
    print(f"wrote {out}/frontier.csv, frontier_points.csv, frontier.md, frontier.png")


if __name__ == "__main__":
    main()
