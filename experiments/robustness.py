"""Every controller on the same held-out draws of every scenario, the sensor scenarios included:
the fair robustness table and Fig 16 (conf/robustness.yaml; issue 24). No training: the learned
controllers are the committed policies (policies/, by name), the classical ones are those of
conf/compare.yaml in both tunings (nominal grid, robust Optuna search on the training draws).

    python experiments/robustness.py                     # = make robustness -> docs/results/robustness/
    python experiments/robustness.py scenarios=[sensors] episodes=100 out_dir=/tmp/rob

Per scenario the draws are the held-out set (``seed``, ``episodes`` distinct draws; the same for
every controller and seed), every controller runs to ``horizon_s`` and "docked" needs the UUV at
rest at the end (``rest_v_tol``), as in experiments/compare.py. Both ceilings are computed per draw
on the true plant: docking possible inside the velocity envelope, and under the actuator limits
alone (the sensors do not change what the plant can do). Rates of a group of seeds are pooled;
their Wilson 95% intervals count the *distinct* draws (``episodes``), not seeds x draws.
Writes to out_dir:
  robustness.csv   one row per scenario, controller (group and member) and measure
  table.md         per scenario: every group's docked and docked-inside-envelope rate, recovery / bound,
                   envelope share; the ceilings
  headline.md      per scenario: the best learned group, the best classical controller of each tuning, the ceilings
  outcomes.csv.gz  per scenario and draw: whether it can dock inside the envelope and under the actuator limits
                   alone, and every controller's outcome (1 entered the box + 2 docked + 4 docked inside the envelope)
  paired.csv       per scenario, learned group and measure: its rate against each classical controller's and
                   the ceiling's on the same draws, the paired difference with its bootstrap 95% interval over the
                   distinct draws, each seed's exact McNemar p and the verdict (wsr_ppo.analysis.stats)
  paired.md        paired.csv's rows of the ``paired.groups``, docked inside the envelope
"""

from __future__ import annotations

import csv
import gzip
import io
import math
from pathlib import Path

import hydra
import numpy as np
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from wsr_ppo import controllers
from wsr_ppo.analysis import compare
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.analysis.stats import mcnemar_exact, paired_difference, pooled_wilson_interval, wilson_interval
from wsr_ppo.run.checkpoint import checkpoint_of
from wsr_ppo.run.cli import clean_errors, load_actor, one_torch_thread, require_int

ROOT = Path(__file__).resolve().parent.parent

MEASURES = ("success", "docked", "docked_in_envelope")  # success: entered the box at least once (the paper's Fig 16 measure)
#: bits of a draw's outcome in outcomes.csv.gz
CODE = {"success": 1, "docked": 2, "docked_in_envelope": 4}
PAIRED = ("scenario", "group", "against", "tuning", "measure", "draws", "rate", "against_rate", "diff", "ci_low", "ci_high",
          "draws_above", "draws_below", "mcnemar_p_min", "mcnemar_p_max", "verdict")
COLUMNS = ("scenario", "group", "member", "tuning", "measure", "episodes", "count", "rate", "wilson_lo", "wilson_hi", "recovery_over_bound",
           "envelope_time_share", "envelope_excess_mps", "rest_x_m", "docking_possible", "docking_possible_free", "bound_s", "bound_free_s")


def members(c: dict) -> dict[str, list[tuple[str, str]]]:
    """group -> [(member name, tuning)]: the classical controllers are groups of one ("nominal" or
    "robust" tuning, by ``_robust`` in the name in conf/compare.yaml), the learned groups their policies."""
    nominal = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    out = {}
    for name in c["classical"] or []:
        if name not in nominal:
            raise ConfigError(f"classical.{name}: not a controller of conf/compare.yaml (known: {sorted(nominal)})")
        out[name] = [(name, "robust" if "_robust" in name else "nominal")]
    for group, names in (c["learned"] or {}).items():
        if group in out:
            raise ConfigError(f"learned.{group}: the name is a classical controller's")
        out[group] = [(n, "learned") for n in names]
    if not out:
        raise ConfigError("classical, learned: nothing to evaluate")
    return out


def evaluate(c: dict, params) -> tuple[list[dict], dict[str, dict[str, np.ndarray]]]:
    """(robustness.csv's rows, per scenario {"possible", "possible_free", member: outcome code} over the draws)."""
    groups = members(c)
    spec = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]
    actors = {n: load_actor(n)[0] for g in groups.values() for n, tuning in g if tuning == "learned"}
    n, rows, outcomes = c["episodes"], [], {}
    for scen in c["scenarios"]:
        p = compare.horizon_params(compare.scenario_params(params, scen), c["horizon_s"])
        solved = compare.bounds(p, n, c["seed"])
        bound, free = solved[0], solved[1]
        horizon = p.episode.max_steps * p.episode.dt
        ceil = {"docking_possible": float((bound <= horizon).mean()), "docking_possible_free": float((free <= horizon).mean()),
                "bound_s": float(bound[np.isfinite(bound)].mean()), "bound_free_s": float(free[np.isfinite(free)].mean())}
        outcomes[scen] = codes = {"possible": bound <= horizon, "possible_free": free <= horizon}
        for group, mems in groups.items():
            pooled = {m: 0 for m in MEASURES}
            for name, tuning in mems:
                pol = force_policy(actors[name], p) if tuning == "learned" else controllers.make(spec[name], p, f"controllers.{name}")
                pe: dict = {}
                (row,), _, _ = compare.compare(p, {name: pol}, n, c["seed"], None, c["rest_v_tol"], per_episode=pe, solved=solved, keep_runs=False)
                m = pe[name]
                got = {"success": m["success"], "docked": m["docked"], "docked_in_envelope": m["docked"] & compare.keeps_envelope(m)}
                counts = {k: int(v.sum()) for k, v in got.items()}
                codes[name] = sum(CODE[k] * v.astype(np.int64) for k, v in got.items())
                for measure in MEASURES:
                    pooled[measure] += counts[measure]
                    lo, hi = wilson_interval(counts[measure], n)
                    rows.append({"scenario": scen, "group": group, "member": name, "tuning": tuning, "measure": measure, "episodes": n,
                                 "count": counts[measure], "rate": counts[measure] / n, "wilson_lo": lo, "wilson_hi": hi,
                                 **{k: row[k] for k in ("recovery_over_bound", "envelope_time_share", "envelope_excess_mps", "rest_x_m")}, **ceil})
            if len(mems) > 1:  # the group pooled over its seeds
                mine = [r for r in rows if r["scenario"] == scen and r["group"] == group]
                for measure in MEASURES:
                    k, tot = pooled[measure], n * len(mems)
                    lo, hi = pooled_wilson_interval(k, tot, n)
                    rows.append({"scenario": scen, "group": group, "member": "pooled", "tuning": "learned", "measure": measure, "episodes": tot,
                                 "count": k, "rate": k / tot, "wilson_lo": lo, "wilson_hi": hi,
                                 **{key: float(np.nanmean([r[key] for r in mine if r["measure"] == measure])) for key in
                                    ("recovery_over_bound", "envelope_time_share", "envelope_excess_mps", "rest_x_m")}, **ceil})
            best = next(r for r in _group_rows(rows, scen, "docked_in_envelope") if r["group"] == group)
            print(f"{scen:<16} {group:<26} docked inside the envelope {best['rate']:6.1%} [{best['wilson_lo']:.1%}, {best['wilson_hi']:.1%}]"
                  f"  (ceiling {ceil['docking_possible']:.1%})", flush=True)
    return rows, outcomes


def write_outcomes(outcomes: dict[str, dict[str, np.ndarray]], path: Path) -> None:
    """outcomes.csv.gz: one row per scenario and draw (byte-identical for the same outcomes: no time stamp)."""
    names = list(next(iter(outcomes.values())))
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(["scenario", "draw", *names])
    for scen, codes in outcomes.items():
        for i in range(len(codes["possible"])):
            w.writerow([scen, i, *(int(codes[k][i]) for k in names)])
    with open(path, "wb") as f, gzip.GzipFile(filename="", mode="wb", fileobj=f, mtime=0) as z:
        z.write(text.getvalue().encode())


def _hit(codes: dict[str, np.ndarray], name: str, measure: str) -> np.ndarray:
    """(draws,) bool: ``name``'s draws that meet ``measure``; the ceilings' names: the draws that can dock
    (inside the envelope for docked_in_envelope, under the actuator limits alone for docked)."""
    if name == "ceiling":
        return codes["possible"] if measure == "docked_in_envelope" else codes["possible_free"]
    return (codes[name] & CODE[measure]) > 0


def paired(outcomes: dict[str, dict[str, np.ndarray]], groups: dict[str, list[tuple[str, str]]], margin: float) -> list[dict]:
    """paired.csv's rows: per scenario, learned group and measure (docked inside the envelope, docked), the
    group (its seeds averaged per draw) against the ceiling and each classical controller on the same draws.
    Verdict against a controller: "above" / "below" where the 95% interval of the difference excludes 0,
    else "not distinguished"; against the ceiling: "within the margin" where the interval of group - ceiling
    lies above ``-margin`` (issue 19: within 2 points), else "not within"."""
    classical = [(g, mems[0][1]) for g, mems in groups.items() if mems[0][1] != "learned"]
    rows = []
    for scen, codes in outcomes.items():
        for group, mems in groups.items():
            if mems[0][1] != "learned":
                continue
            for measure in ("docked_in_envelope", "docked"):
                mine = np.stack([_hit(codes, name, measure) for name, _ in mems])
                for against, tuning in [("ceiling", "ceiling"), *classical]:
                    other = _hit(codes, against, measure)
                    d = paired_difference(mine, other)
                    if against == "ceiling":  # group - ceiling <= 0: within the margin where all of its interval is above -margin
                        verdict = "within the margin" if d["ci_low"] > -margin else "not within"
                    else:
                        verdict = "above" if d["ci_low"] > 0 else "below" if d["ci_high"] < 0 else "not distinguished"
                    p = [mcnemar_exact(seed, other) for seed in mine]
                    rows.append({"scenario": scen, "group": group, "against": against, "tuning": tuning, "measure": measure, "draws": d["draws"],
                                 "rate": float(mine.mean()), "against_rate": float(other.mean()), "diff": d["diff"], "ci_low": d["ci_low"],
                                 "ci_high": d["ci_high"], "draws_above": d["above"], "draws_below": d["below"],
                                 "mcnemar_p_min": min(p), "mcnemar_p_max": max(p), "verdict": verdict})
    return rows


def check_paired(c: dict, groups: dict[str, list[tuple[str, str]]]) -> float:
    """The ``paired`` block's keys, checked before any work; returns the ceiling margin."""
    pc = c.get("paired") or {}
    margin = pc.get("ceiling_margin")
    if isinstance(margin, bool) or not isinstance(margin, (int, float)) or not 0 <= margin < 1:
        raise ConfigError(f"paired.ceiling_margin: must be a rate in [0, 1), got {margin!r}")
    for g in pc.get("groups") or []:
        if g not in groups or groups[g][0][1] != "learned":
            raise ConfigError(f"paired.groups: {g!r} is not a learned group (learned: {sorted(c['learned'] or {})})")
    return float(margin)


def _p_range(r: dict) -> str:
    lo, hi = f"{r['mcnemar_p_min']:.2g}", f"{r['mcnemar_p_max']:.2g}"
    return lo if lo == hi else f"{lo} to {hi}"


def paired_table(rows: list[dict], c: dict) -> str:
    """paired.md: the ``paired.groups``' rows, docked inside the envelope, pairs that differ on some draw."""
    margin = c["paired"]["ceiling_margin"]
    out = ["# Paired comparisons on the same held-out draws", "",
           f"{c['episodes']} held-out draws per scenario (seed {c['seed']}), {c['horizon_s']:g} s; docked inside the velocity envelope. "
           "Each learned group's seeds are averaged per draw; the difference (group - other, in points) has a paired bootstrap 95% interval "
           "over the distinct draws (BCa, scipy.stats.bootstrap); each seed against the other has an exact McNemar test (p, the smallest and "
           "largest over the seeds). Verdict against a controller: above / below where the interval excludes 0. Against the ceiling "
           f"(the draws that can dock inside the envelope): within the margin where the interval's far end is less than {100 * margin:g} "
           "points below it (issue 19's margin, fixed before any variant was trained). Each interval is a 95% statement on its own (not "
           "adjusted for the number of pairs), over the draws for these trained policies: the spread of training over seeds is what the "
           "per-seed McNemar p's show. Pairs equal on every draw are left out and counted.",
           "Produced by `python experiments/robustness.py` from the same runs as robustness.csv; every pair of every group is in paired.csv.", ""]
    for group in c["paired"]["groups"] or []:
        out += [f"## {group}", "", "| scenario | against | tuning | group | against | difference [points] | 95% interval | draws above / below | McNemar p per seed | verdict |",
                "|---|---|---|---|---|---|---|---|---|---|"]
        same = 0
        for r in rows:
            if r["group"] != group or r["measure"] != "docked_in_envelope":
                continue
            if r["draws_above"] == r["draws_below"] == 0:
                same += 1
                continue
            out.append(f"| {r['scenario']} | {r['against']} | {r['tuning']} | {100 * r['rate']:.1f}% | {100 * r['against_rate']:.1f}% | "
                       f"{100 * r['diff']:+.1f} | [{100 * r['ci_low']:+.1f}, {100 * r['ci_high']:+.1f}] | {r['draws_above']} / {r['draws_below']} | "
                       f"{_p_range(r)} | {r['verdict']} |")
        out += ["", f"{same} pairs equal on every draw (both 100% or the same draws) are not listed.", ""]
    return "\n".join(out)


def _group_rows(rows: list[dict], scen: str, measure: str) -> list[dict]:
    """One row per group of a scenario: the pooled row of a learned group, the row of a classical one."""
    out: dict[str, dict] = {}
    for r in rows:
        if r["scenario"] == scen and r["measure"] == measure and (r["member"] == "pooled" or r["group"] not in out):
            out[r["group"]] = r
    return list(out.values())


def pct(r: dict) -> str:
    return f"{100 * r['rate']:.1f}% [{100 * r['wilson_lo']:.1f}, {100 * r['wilson_hi']:.1f}]"


def tables(rows: list[dict], c: dict) -> tuple[str, str]:
    what = f"{c['episodes']} held-out draws per scenario (seed {c['seed']}), {c['horizon_s']:g} s, docked = in the box from the recovery time on and |v| < {1000 * c['rest_v_tol']:g} mm/s at the end"
    table = ["# Robustness of every controller on the same held-out draws", "", f"{what}. Learned groups: 5 seeds pooled, Wilson 95% per distinct draw.",
             "Produced by `python experiments/robustness.py` (conf/robustness.yaml) from the committed policies; no training.", ""]
    head = ["# Fair comparison: for each scenario the best learned controller, the best classical controller of each tuning, and the ceilings", "",
            f"{what}. Best = most draws docked inside the velocity envelope (the paper's constraint); docked alone beside it. "
            "Classical tunings: nominal = the grid on the nominal plant (docs/results/tuning/<kind>.csv), robust = Optuna on the learned "
            "controllers' training draws (docs/results/tuning/robust_<name>.csv).", "",
            "| scenario | ceiling inside the envelope | ceiling under actuator limits | best learned | docked in envelope | docked | best classical, nominal tuning | docked in envelope | docked | best classical, robust tuning | docked in envelope | docked |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for scen in c["scenarios"]:
        env_rows, dock_rows = _group_rows(rows, scen, "docked_in_envelope"), {r["group"]: r for r in _group_rows(rows, scen, "docked")}
        r0 = env_rows[0]
        table += [f"## {scen}", "", f"Ceilings: docking possible inside the envelope {100 * r0['docking_possible']:.1f}% of the draws (bound {r0['bound_s']:.1f} s), "
                  f"under the actuator limits alone {100 * r0['docking_possible_free']:.1f}% (bound {r0['bound_free_s']:.1f} s).", "",
                  "| controller | tuning | docked inside the envelope | docked | recovery / in-envelope bound | steps above the envelope | largest excess [mm/s] | rest x [m] |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in env_rows:
            d = dock_rows[r["group"]]
            rec = "-" if not math.isfinite(d["recovery_over_bound"]) else f"{d['recovery_over_bound']:.3f}"
            table.append(f"| {r['group']} | {r['tuning']} | {pct(r)} | {pct(d)} | {rec} | {100 * d['envelope_time_share']:.2f}% | "
                         f"{1000 * max(0.0, d['envelope_excess_mps']):.2f} | {d['rest_x_m']:+.3f} |")
        table.append("")
        cells = []
        for tuning in ("learned", "nominal", "robust"):
            cand = [r for r in env_rows if r["tuning"] == tuning]
            if not cand:
                cells += ["-", "-", "-"]
                continue
            b = max(cand, key=lambda r: (r["count"] / r["episodes"], dock_rows[r["group"]]["rate"]))
            cells += [b["group"], pct(b), pct(dock_rows[b["group"]])]
        head.append(f"| {scen} | {100 * r0['docking_possible']:.1f}% | {100 * r0['docking_possible_free']:.1f}% | " + " | ".join(cells) + " |")
    return "\n".join(table) + "\n", "\n".join(head) + "\n"


@hydra.main(version_base="1.3", config_path="../conf", config_name="robustness")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    require_int(c, "episodes", 1), require_int(c, "seed")
    for key in ("horizon_s", "rest_v_tol"):
        v = c.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise ConfigError(f"{key}: must be a number > 0, got {v!r}")
    if not c["scenarios"]:
        raise ConfigError("scenarios: empty")
    params = from_dict(c["env"])
    for scen in c["scenarios"]:
        if not (ROOT / "conf" / "scenario" / f"{scen}.yaml").is_file():
            raise ConfigError(f"scenarios: unknown scenario {scen!r} (conf/scenario/)")
    groups = members(c)
    margin = check_paired(c, groups)
    learned = [name for g in (c["learned"] or {}).values() for name in g]
    for name in learned:
        checkpoint_of(name)  # a missing policy fails here, before torch is imported
    for name in learned:
        load_actor(name)  # one that does not fit its config, before any work
    one_torch_thread()
    rows, outcomes = evaluate(c, params)
    out = Path(c["out_dir"])
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "robustness.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(COLUMNS))
        w.writeheader()
        w.writerows(rows)
    table, head = tables(rows, c)
    (out / "table.md").write_text(table)
    (out / "headline.md").write_text(head)
    write_outcomes(outcomes, out / "outcomes.csv.gz")
    pairs = paired(outcomes, groups, margin)
    with open(out / "paired.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(PAIRED))
        w.writeheader()
        w.writerows(pairs)
    (out / "paired.md").write_text(paired_table(pairs, c))
    print(head)
    print(f"wrote {out}/robustness.csv, table.md, headline.md, outcomes.csv.gz, paired.csv, paired.md")


if __name__ == "__main__":
    main()
