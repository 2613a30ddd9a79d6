"""The docking ladder: from the paper's configuration to a learned controller that docks, one
change at a time, and every other variant tried on the way (conf/ladder.yaml).

    python experiments/ladder.py                    # = make ladder: train what is missing, evaluate, tabulate
    python experiments/ladder.py stage=train        # only train (re-entrant: finished runs are skipped)
    python experiments/ladder.py stage=train hydra/launcher=slurm hydra.launcher.partition=<p>   # on a cluster
    python experiments/ladder.py stage=evaluate     # only evaluate the finished runs
    python experiments/ladder.py --config-name ladder_safe stage=validation   # the runs on the validation draws only

Training: each variant and seed is the training ``experiments/train.py <overrides> seed=K
run_dir=<runs_dir>/<name>_seed<K> if_exists=skip`` would run; the missing ones are one Hydra
multirun of this script (``-m stage=train job=<name>_seed<K>,...``, each job training in its
process) through the launcher named on the command line (hydra/launcher=slurm, submitit_local,
ray_cpu; default joblib, two at a time). The rungs are cumulative (a rung's overrides are those of
every rung above it plus its own, or with ``base: <rung>`` those of that rung plus its own: a branch
of the ladder); probes list their overrides in full. A rung with ``policies: <name>_seed{seed}`` is
the committed policies of that name (policies/, as ``load_actor`` reads them), evaluated, never
retrained: its training metrics (return, success, wall-clock) are those the policy file does not hold.

Evaluation, per run: the deterministic policy on the nominal scenario through the comparison
harness (docked for good, recovery / time-optimal bound, overshoot, force quality), the
stochastic policy over ``stochastic_episodes`` nominal episodes, and success / docking on the
held-out robustness draws (``robustness.seed``, which no training iteration and no choice used).
``horizon_s`` / ``rest_v_tol`` (conf/ladder_safe.yaml: 200 s, 1 mm/s) set the evaluation horizon
and the rest condition of "docked"; ``validation`` draws are what a choice is made on
(stage=validation evaluates only the nominal plant and those, never the held-out draws, into
validation.csv); ``classical: true`` adds the classical controllers of conf/compare.yaml on the same
held-out draws. Intervals of rates pooled over seeds are Wilson intervals on the number of
*distinct* draws (every seed sees the same draws).
Writes to ``out_dir``:
  variants.csv     one row per variant and seed: overrides, every metric (failures included)
  ladder.md        the ladder table: per rung, docking k/n, recovery / bound (median, worst),
                   overshoot, held-out compound success (Wilson 95%), policy std, wall-clock
  robustness.csv   held-out success and docking counts per scenario and run (Fig 16)
  nominal.csv      the nominal comparison rows of every run, beside the classical controllers
  learning_curves.csv, trajectories.csv   per run / for seed 0 of each rung (figures.py)
"""

from __future__ import annotations

import csv
import json
import os
import shlex
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import math

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from envs import from_dict
from wsr_ppo import controllers
from wsr_ppo.analysis import compare
from wsr_ppo.run.config import ConfigError
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.analysis.stats import pooled_seeds, pooled_wilson_interval, wilson_interval
from wsr_ppo.run.cli import clean_errors, load_actor, one_torch_thread
from wsr_ppo.run.jobs import check, compose_training, train_with
from wsr_ppo.run.sweep import launch

ROOT = Path(__file__).resolve().parent.parent

SERIES = ("x", "v", "force_cmd")


def variants(c: dict) -> list[dict]:
    """Every variant as {name, kind (rung|probe), change, overrides (full list), seeds, policies
    (a rung's committed policies, '<name>_seed{seed}'; None: trained here)}."""
    out, acc, of = [], [], {}
    for r in c["rungs"]:  # each rung adds to the one above it, or to the rung named by its `base`
        if r.get("base") is not None and r["base"] not in of:
            raise ConfigError(f"rungs: {r['name']}.base: no rung {r['base']!r} above it")
        acc = (of[r["base"]] if r.get("base") is not None else acc) + list(r["overrides"])
        of[r["name"]] = acc
        pol = r.get("policies")
        if pol is not None and (not isinstance(pol, str) or "{seed}" not in pol):
            raise ConfigError(f"rungs: {r['name']}.policies: a committed policy name with {{seed}} in it (e.g. 'safe_docking_seed{{seed}}'), got {pol!r}")
        out.append({"name": r["name"], "kind": "rung", "change": r["change"], "overrides": acc, "seeds": list(c["seeds"]), "policies": pol})
    for p in c.get("probes") or []:
        if p.get("policies") is not None:
            raise ConfigError(f"probes: {p['name']}.policies: only a rung may be read from committed policies")
        out.append({"name": p["name"], "kind": "probe", "change": p["change"], "overrides": list(p["overrides"]), "seeds": list(p["seeds"]),
                    "policies": None})
    names = [v["name"] for v in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"rungs/probes: the name {dup[0]!r} is used twice")
    return out


def jobs(c: dict, runs_dir: Path) -> dict[str, list[str]]:
    """Every training of the ladder, ``<variant>_seed<k>``: its experiments/train.py overrides, in
    launch order (the top rung (experiment=docking) first, the paper's configuration last, then
    the probes: what matters most is there soonest)."""
    vs = [v for v in variants(c) if v["policies"] is None]  # committed policies are not trained
    order = [v for v in vs if v["kind"] == "rung"][::-1] + [v for v in vs if v["kind"] == "probe"]
    names = {f"{v['name']}_seed{s}": (v, s) for v in order for s in v["seeds"]}
    return {n: v["overrides"] + [f"seed={s}", f"run_dir={(runs_dir / n).resolve()}", "if_exists=skip", "progress=false"]
            for n, (v, s) in names.items()}


def train(c: dict, runs_dir: Path, hc) -> None:
    """The trainings not yet finished, as one Hydra multirun of this script (stage=train job=...)
    through the launcher given on the command line (hydra/launcher=slurm, ...; default joblib,
    two at a time). Each job's config is composed and checked here first."""
    every = jobs(c, runs_dir)
    todo = [n for n in every if not (runs_dir / n / "summary.json").is_file()]
    print(f"{len(every) - len(todo)} of {len(every)} runs already trained; training {len(todo)}", flush=True)
    for n in todo:
        try:
            check(compose_training(every[n]))
        except ConfigError as exc:
            raise ConfigError(f"{n} ({' '.join(every[n][:-4])}): {exc}") from exc
    if todo:
        launch(Path(__file__).resolve(), hc, "job", todo, ("stage=train",))


def train_job(c: dict, runs_dir: Path, job: str) -> dict:
    """One job of the training multirun: the run ``job`` (<variant>_seed<k>) trained in this
    process, its console in <runs_dir>/<job>.log; returns its summary (the multirun report)."""
    every = jobs(c, runs_dir)
    if job not in every:
        raise ConfigError(f"job: {job!r} is not a run of this ladder (e.g. {next(iter(every))!r})")
    runs_dir.mkdir(parents=True, exist_ok=True)
    with open(runs_dir / f"{job}.log", "a") as log, redirect_stdout(log), redirect_stderr(log):
        return train_with(every[job])


def _last(path: Path, key: str, n: int = 1) -> float:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return float(np.mean([float(r[key]) for r in rows[-n:]]))


def run_metrics(run_dir: Path) -> dict:
    """What a run's own files say: final policy std, return, training success, wall-clock."""
    s = load_actor(run_dir)[1]
    summary = json.loads((run_dir / "summary.json").read_text())
    it = run_dir / "iterations.csv"
    return {"policy_std": _last(it, "charts/policy_std"), "final_return": _last(it, "charts/episodic_return", 10),
            "train_success": _last(it, "charts/success_rate", 10), "train_time_s": summary["train_time_s"],
            "episodes": summary["episodes"], "scenario_trained": _scenario_name(s.env)}


def policy_metrics(name: str) -> dict:
    """What a committed policy's file says (its final actor and config): no training logs."""
    actor, s = load_actor(name)
    return {"policy_std": float(actor.log_std.detach().exp().mean()), "final_return": math.nan, "train_success": math.nan,
            "train_time_s": math.nan, "episodes": s.top["total_episodes"], "scenario_trained": _scenario_name(s.env)}


def _draws(names: list[str], params, c: dict, R: dict, what: str, classical: dict | None = None) -> tuple[list[dict], dict]:
    """Every run (and classical controller) on the draws of ``R`` (seed, episodes, scenarios):
    (count rows per policy, scenario and measure, {name: {"<scen>_docked": rate}})."""
    rob, m = [], {}
    for scen in R["scenarios"]:
        p = compare.scenario_params(params, scen)
        pols = {n: force_policy(c["_actors"][n], p, True) for n in names}
        pols.update({k: controllers.make(spec, p, k) for k, spec in (classical or {}).items()})
        per = {}
        rows = compare.compare(p, pols, R["episodes"], R["seed"], c.get("horizon_s"), c.get("rest_v_tol"), per_episode=per, keep_runs=False)[0]
        horizon = compare.horizon_params(p, c.get("horizon_s")).episode.max_steps * p.episode.dt
        possible, possible_free = per["bound"] <= horizon, per["bound_free"] <= horizon
        for r in rows:
            e = per[r["controller"]]
            inside = compare.keeps_envelope(e)
            counts = {"success": e["success"], "docked": e["docked"], "docked_in_envelope": e["docked"] & inside,
                      "docked_impossible_in_envelope": e["docked"] & ~possible}
            for measure, hit in counts.items():
                rob.append({"policy": r["controller"], "scenario": scen, "draws": what, "measure": measure, "episodes": R["episodes"],
                            "count": int(hit.sum()), "docking_possible": float(possible.mean()), "docking_possible_free": float(possible_free.mean())})
            m.setdefault(r["controller"], {}).update({f"{scen}_docked": r["docked"], f"{scen}_docked_in_envelope": float(counts["docked_in_envelope"].mean()),
                                                      f"{scen}_docking_possible": float(possible.mean())})
        print(f"{what} {scen}: {len(pols)} policies on {R['episodes']} draws (seed {R['seed']})", flush=True)
    return rob, m


def evaluate_all(names: list[str], actors: dict, params, c: dict, heldout: bool = True) -> tuple[dict, list[dict], dict]:
    """Every run on the same draws, one comparison per scenario (the bound is computed once per
    draw): ({name: metrics}, robustness rows, {name: nominal trajectory}). The held-out draws
    are evaluated only with ``heldout`` (stage=validation never computes them)."""
    H, tol = c.get("horizon_s"), c.get("rest_v_tol")
    det = {n: force_policy(actors[n], params, True) for n in names}
    rows, runs, _ = compare.compare(params, det, 1, 0, H, tol)
    m = {r["controller"]: {"docked": r["docked"] == 1.0, **{k: r[k] for k in NOMINAL}} for r in rows}
    import torch

    gen = torch.Generator().manual_seed(c["stochastic_seed"])  # one stream, the runs in order
    sto = compare.compare(params, {n: force_policy(actors[n], params, False, gen) for n in names}, c["stochastic_episodes"], 0, H, tol)[0]
    for r in sto:
        m[r["controller"]]["stochastic_docked"] = r["docked"]
    c = {**c, "_actors": actors}
    rob = []
    if c.get("validation"):
        val, vm = _draws(names, params, c, c["validation"], "validation")
        rob += val
        for n in names:
            m[n].update({f"val_{k}": v for k, v in vm[n].items()})
    if heldout:
        held, hm = _draws(names, params, c, c["robustness"], "heldout", c.get("_classical"))
        rob += held
        for n, v in hm.items():
            m.setdefault(n, {}).update(v)
    traj = {n: {k: runs[n][k][:, 0] for k in SERIES} for n in names}
    return m, rob, traj


#: the nominal comparison columns kept per run
NOMINAL = ("recovery_time_s", "bound_s", "recovery_over_bound", "bound_free_s", "recovery_over_bound_free", "overshoot_m",
           "peak_speed_mps", "envelope_time_share", "envelope_excess_mps", "peak_force_N", "force_tv_N", "force_max_step_N",
           "final_abs_x_m", "final_abs_v_mps", "rest_x_m")


def _scenario_name(env) -> str:
    s = env.scenario
    if s.perturb:
        return "compound" + ("_tied" if s.thrust == "tied" else f"+{s.tied_share:.0%}_tied" if s.tied_share else "")
    return "nominal" if not (s.x0_range or s.v0_range) else f"x0+-{s.x0_range:g} m, v0+-{s.v0_range:g} m/s"


def _fmt_interval(k: int, n: int, distinct: int | None = None) -> str:
    """k of n as a rate with its Wilson 95% interval; ``distinct``: the number of distinct draws
    behind the n (the same draws reused by every seed): the interval is that of the pooled rate on
    the distinct draws, not on n (which would overstate the precision)."""
    lo, hi = pooled_wilson_interval(k, n, n if distinct is None else distinct)
    return f"{k / n:.1%} [{lo:.1%}, {hi:.1%}]"


def _pooled(rob: list[dict], group: str, scen: str, measure: str, draws: str = "heldout") -> str:
    q = [x for x in rob if x["variant"] == group and x["scenario"] == scen and x["measure"] == measure and x.get("draws", "heldout") == draws]
    if not q:
        return "-"
    return _fmt_interval(sum(x["count"] for x in q), sum(x["episodes"] for x in q), q[0]["episodes"])


def ladder_md(rows: list[dict], rob: list[dict], c: dict) -> str:
    R = c["robustness"]
    scen = R["scenarios"]
    H = c.get("horizon_s") or 100.0
    rest = c.get("rest_v_tol")
    docked_means = f"in the box from the recovery time to {H:g} s" + (f" and |v| < {1000 * rest:g} mm/s at the end" if rest else "")
    lines = [f"# The docking ladder (experiments/ladder.py, conf/{c.get('_config_name', 'ladder')}.yaml)", "",
             "Cumulative: each rung adds one change to the rung above. Nominal scenario, deterministic policy, one episode per seed "
             f"(the seeds of a rung: n in 'nominal docked k/n'), docked = {docked_means}. Held-out robustness: {R['episodes']} distinct draws "
             f"per scenario (seed {R['seed']}), the same draws for every seed, pooled over the seeds; Wilson 95% on the {R['episodes']} distinct draws. "
             "Recovery / bound over the seeds that docked (a seed that did not dock counts as a failure, never dropped); the bound is the "
             "time-optimal one inside the velocity envelope, 'free' the one under the actuator limits alone.", ""]
    head = ["rung", "change", "nominal docked", "recovery / bound, median (worst)", "recovery / free bound, median", "above envelope, worst [% of steps]",
            "envelope excess, worst [mm/s]", "overshoot median (worst) [m]", "rest x, worst abs [m]", "stochastic docked"]
    head += [f"{s} docked" for s in scen]
    if any(x["measure"] == "docked_in_envelope" for x in rob):
        head += [f"{s} docked inside the envelope" for s in scen if s.startswith("compound")]
    head += ["peak force / force TV / largest step, worst [N]", "policy std", "train time [s]"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for group in dict.fromkeys(r["variant"] for r in rows):
        rr = [r for r in rows if r["variant"] == group]
        k = sum(r["docked"] for r in rr)
        ratio = np.array([r["recovery_over_bound"] for r in rr if r["docked"]])
        free = np.array([r.get("recovery_over_bound_free", math.nan) for r in rr if r["docked"]])
        over = np.array([r["overshoot_m"] for r in rr])
        rat = f"{np.median(ratio):.3f} ({ratio.max():.3f})" if ratio.size else "-"
        if ratio.size and ratio.size < len(rr):
            rat += f", {len(rr) - ratio.size} not docked"
        cells = [group, rr[0]["change"].replace("|", ""), f"{k}/{len(rr)}", rat, f"{np.median(free):.3f}" if free.size else "-",
                 f"{100 * max(r['envelope_time_share'] for r in rr):.1f}", f"{1000 * max(0.0, max(float(r.get('envelope_excess_mps', math.nan)) for r in rr)):.2f}",
                 f"{np.median(over):.3f} ({over.max():.3f})", f"{max(abs(float(r.get('rest_x_m', math.nan))) for r in rr):.3f}",
                 f"{np.mean([r['stochastic_docked'] for r in rr]):.0%}"]
        cells += [_pooled(rob, group, s, "docked") for s in scen]
        if any(x["measure"] == "docked_in_envelope" for x in rob):
            cells += [_pooled(rob, group, s, "docked_in_envelope") for s in scen if s.startswith("compound")]
        cells += [f"{max(r['peak_force_N'] for r in rr):.0f} / {max(r['force_tv_N'] for r in rr):.0f} / {max(r['force_max_step_N'] for r in rr):.0f}",
                  f"{np.mean([r['policy_std'] for r in rr]):.2f}", _fmt_seconds(np.mean([r['train_time_s'] for r in rr]))]
        lines.append("| " + " | ".join(cells) + " |")
    classical = [x for x in rob if x["variant"] not in {r["variant"] for r in rows} and x.get("draws", "heldout") == "heldout"]
    if classical:  # the classical controllers on the same held-out draws, and the ceilings
        which = pooled_seeds(k for p in c.get("probes") or [] for k in p["seeds"])  # a probe's rows pool its seeds
        lines += ["", f"The probes ({which}) and the classical controllers (conf/compare.yaml) on the same held-out draws ({R['episodes']} per scenario, {H:g} s):", "",
                  "| controller | " + " | ".join(f"{s} docked" for s in scen) + " | " + " | ".join(f"{s} docked inside the envelope" for s in scen if s.startswith("compound")) + " |",
                  "|---|" + "---|" * (len(scen) + sum(s.startswith("compound") for s in scen))]
        for name in dict.fromkeys(x["variant"] for x in classical):
            lines.append(f"| {name} | " + " | ".join(_pooled(rob, name, s, "docked") for s in scen) + " | "
                         + " | ".join(_pooled(rob, name, s, "docked_in_envelope") for s in scen if s.startswith("compound")) + " |")
        first = {s: next(x for x in rob if x["scenario"] == s and x.get("draws", "heldout") == "heldout") for s in scen}
        lines.append("| ceiling: docking possible inside the envelope (bound <= horizon) | " + " | ".join(f"{first[s]['docking_possible']:.1%}" for s in scen) + " | |")
        lines.append("| ceiling: docking possible under the actuator limits alone | " + " | ".join(f"{first[s]['docking_possible_free']:.1%}" for s in scen) + " | |")
    return "\n".join(lines) + "\n"


def _fmt_seconds(t: float) -> str:
    return "-" if math.isnan(t) else f"{t:.0f}"  # -: committed policies, whose files hold no wall-clock


def _write(path: Path, rows: list[dict]) -> None:
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, restval="")
        w.writeheader()
        w.writerows(rows)


def _finished_runs(c: dict, runs_dir: Path, skip_missing: bool):
    names, actors, info = [], {}, {}
    for v in variants(c):
        for seed in v["seeds"]:
            d = runs_dir / f"{v['name']}_seed{seed}"
            if v["policies"] is not None:  # committed: policies/<name>.pt
                pol = v["policies"].format(seed=seed)
                names.append(d.name)
                actors[d.name] = load_actor(pol)[0]
                info[d.name] = {"variant": v["name"], "kind": v["kind"], "seed": seed, "change": v["change"],
                                "overrides": " ".join(v["overrides"]), "policy": f"policies/{pol}.pt", **policy_metrics(pol)}
                continue
            if not (d / "summary.json").is_file():
                if skip_missing:
                    print(f"not yet trained: {d}", flush=True)
                    continue
                raise ConfigError(f"runs_dir: run {d} is missing or unfinished (no summary.json); `python experiments/ladder.py stage=train` trains it")
            name = d.name
            names.append(name)
            actors[name] = load_actor(d)[0]
            info[name] = {"variant": v["name"], "kind": v["kind"], "seed": seed, "change": v["change"],
                          "overrides": " ".join(v["overrides"]), **run_metrics(d)}
    return names, actors, info


def validate(c: dict, runs_dir: Path, out: Path) -> None:
    """stage=validation: every finished run on the nominal plant and the validation draws only
    (what variants are chosen on); the held-out draws are not computed. -> validation.csv"""
    params = from_dict(c["env"])
    names, actors, info = _finished_runs(c, runs_dir, skip_missing=True)
    one_torch_thread()
    out.mkdir(parents=True, exist_ok=True)
    m, rob, _ = evaluate_all(names, actors, params, c, heldout=False)
    _write(out / "validation.csv", [{**info[n], **m[n]} for n in names])
    for n in names:
        r = m[n]
        print(f"{n}: nominal docked {r['docked']}, recovery / bound {r['recovery_over_bound']:.3f}, above envelope {r['envelope_time_share']:.2%}, "
              f"excess {1000 * max(0.0, r['envelope_excess_mps']):.2f} mm/s; validation " + ", ".join(f"{k} {v:.1%}" for k, v in r.items() if k.startswith("val_")))
    print(f"wrote {out}/validation.csv")


def curve_row(variant: str, seed: int, r: dict) -> dict:
    """learning_curves.csv's row of one iteration (a row of the run's iterations.csv): a constrained run's cost and
    multiplier; a Sauté run without the multiplier (algo.saute alone) logs its cost, and its multiplier is nan."""
    row = {"variant": variant, "seed": seed, "episodes": int(r["episodes"]), "return": float(r["charts/episodic_return"]),
           "success_rate": float(r["charts/success_rate"]), "policy_std": float(r["charts/policy_std"])}
    if "charts/episode_cost" in r:
        row["episode_cost"] = float(r["charts/episode_cost"])
        row["lagrange_multiplier"] = float(r.get("charts/lagrange_multiplier") or "nan")
    return row


def evaluate(c: dict, runs_dir: Path, out: Path) -> None:
    params = from_dict(c["env"])
    names, actors, info = _finished_runs(c, runs_dir, skip_missing=False)  # a missing run before torch is imported
    one_torch_thread()
    out.mkdir(parents=True, exist_ok=True)
    if c.get("classical"):  # the classical controllers of conf/compare.yaml on the same held-out draws
        c = {**c, "_classical": OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))["controllers"]}
    m, rob, traj = evaluate_all(names, actors, params, c)
    rows = [{**info[n], **m[n]} for n in names]
    for r in rob:
        r["variant"] = info[r["policy"]]["variant"] if r["policy"] in info else r["policy"]
    curves = []
    for n in names:
        if info[n].get("policy"):
            continue  # a committed policy: no training log
        with open(runs_dir / n / "iterations.csv", newline="") as f:
            curves += [curve_row(info[n]["variant"], info[n]["seed"], r) for r in csv.DictReader(f)]
    _write(out / "variants.csv", rows)
    _write(out / "robustness.csv", [{**r, "rate": r["count"] / r["episodes"], "wilson_lo": wilson_interval(r["count"], r["episodes"])[0],
                                     "wilson_hi": wilson_interval(r["count"], r["episodes"])[1]} for r in rob])
    _write(out / "learning_curves.csv", curves)
    lowest = {v["name"]: min(v["seeds"]) for v in variants(c)}
    first = {n: t for n, t in traj.items() if info[n]["seed"] == lowest[info[n]["variant"]]}  # each variant's lowest seed
    T = max(len(t["x"]) for t in first.values())
    cols = {"t_s": np.arange(1, T + 1) * params.episode.dt}
    for n, t in first.items():
        cols.update({f"{info[n]['variant']}.{k}": s for k, s in t.items()})
    np.savetxt(out / "trajectories.csv", np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="", fmt="%.8g")
    (out / "ladder.md").write_text(ladder_md([r for r in rows if r["kind"] == "rung"], rob, c))
    for r in rows:
        print(f"{r['variant']}_seed{r['seed']}: docked {r['docked']}, recovery / bound {r['recovery_over_bound']:.3f}, overshoot {r['overshoot_m']:.3f} m, "
              f"above envelope {r['envelope_time_share']:.2%}")
    print(f"wrote {out}/variants.csv, ladder.md, robustness.csv, learning_curves.csv, trajectories.csv")


def export(c: dict, runs_dir: Path) -> None:
    """stage=export: the final actor of every seed of the rungs in ``export`` ({rung: name}) as a
    small committed policy, policies/<name>_seed<k>.pt and .ts, with its row in policies/index.md
    (what it is, the command that trained it, the commit; wsr_ppo.run.export.commit_policy)."""
    from wsr_ppo.run.export import commit_policy
    from wsr_ppo.run.checkpoint import POLICIES

    from wsr_ppo.run.provenance import git_commit

    head = git_commit(ROOT)
    by = f"`experiments/ladder.py --config-name {c.get('_config_name', 'ladder')} stage=export` at {head}"
    for v in variants(c):
        if v["name"] not in (c.get("export") or {}):
            continue
        if v["policies"] is not None:
            raise ConfigError(f"export: {v['name']} is read from committed policies ({v['policies']}); there is no run to export")
        for seed in v["seeds"]:
            d = runs_dir / f"{v['name']}_seed{seed}"
            name = f"{c['export'][v['name']]}_seed{seed}"
            cmd = "python experiments/train.py " + " ".join(shlex.quote(o) for o in v["overrides"] + [f"seed={seed}"])  # as a shell takes it: '{a,b}' quoted
            commit_policy(d, POLICIES, name, f"{v['name']}: {v['change']}", cmd, by)
            print(f"exported {d} -> {POLICIES / name}.pt" + (", .ts" if (POLICIES / f"{name}.ts").is_file() else " (no policy.ts)"))


@hydra.main(version_base="1.3", config_path="../conf", config_name="ladder")
@clean_errors
def main(cfg: DictConfig) -> dict | None:
    c = OmegaConf.to_container(cfg, resolve=True)
    if c["stage"] not in ("all", "train", "validation", "evaluate", "export"):
        raise ConfigError(f"stage: must be 'all', 'train', 'validation', 'evaluate' or 'export', got {c['stage']!r}")
    hc = HydraConfig.get()
    c["_config_name"] = hc.job.config_name
    variants(c)
    runs_dir, out = Path(c["runs_dir"]), Path(c["out_dir"])
    if hc.mode == RunMode.MULTIRUN:  # a job of the training multirun that stage=train launches
        if c["stage"] != "train" or not c.get("job"):
            raise ConfigError("job: a multirun of ladder.py is its training: stage=train job=<variant>_seed<k>,... (stage=train without -m launches it)")
        return train_job(c, runs_dir, c["job"])
    if c.get("job"):
        raise ConfigError("job: set by the training multirun only; stage=train trains every missing run")
    if c["stage"] == "validation" and not c.get("validation"):
        raise ConfigError("validation: stage=validation needs validation draws (seed, episodes, scenarios)")
    if c["stage"] in ("all", "train"):
        train(c, runs_dir, hc)
    if c["stage"] == "validation":
        validate(c, runs_dir, out)
    if c["stage"] in ("all", "evaluate"):
        evaluate(c, runs_dir, out)
    if c["stage"] == "export":
        export(c, runs_dir)


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    main()
