"""Collect the reproduction runs into small result files (conf/reproduce.yaml), for `make figures`.

    python experiments/reproduce.py            # reads outputs/runs/, writes docs/results/reproduce/
    python experiments/reproduce.py stage=export   # the paper-settings runs behind Fig 16 -> policies/paper_seed<k>

Writes, all small enough for git:
  runs.csv             one row per trained run: final return (last 10 iterations), evaluation
  learning_curves.csv  per run and iteration: mean return, success rate (Figs 10, 15, 17-20)
  nominal.csv          every agent and seed on the nominal scenario through the comparison
                       harness (wsr_ppo.analysis.compare), beside the classical controllers and the bound
  trajectories.csv     seed 0 of every agent on the nominal scenario, deterministic: x, v,
                       command force, drive force, exit tension, valve current (Figs 11-14, 17-19)
  robustness.csv       Fig 16: success counts, rates and Wilson 95% intervals per scenario and
                       policy on held-out draws, and the share of draws the bound says can dock
  tables.md            Tables 1-4 echoed from the configs the runs used
  summary.md           the headline numbers: final returns over seeds with 95% t-intervals,
                       success rates per scenario pooled over seeds with Wilson 95% intervals
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import hydra
import numpy as np
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError, from_dict
from envs.closed_loop import run
from wsr_ppo.analysis import compare
from wsr_ppo import controllers
from wsr_ppo.analysis.evaluation import force_policy
from wsr_ppo.analysis.stats import t_interval, wilson_interval
from wsr_ppo.run.cli import clean_errors, load_actor

ROOT = Path(__file__).resolve().parent.parent
SERIES = ("x", "v", "force_cmd", "drive_force", "exit_tension", "valve_current", "load_pressure")


def _write(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _read(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def collect_runs(runs_dir: Path, agents: dict) -> tuple[list[dict], list[dict], dict]:
    runs, curves = [], []
    for prefix, seeds in agents.items():
        for seed in seeds:
            d = runs_dir / f"{prefix}_seed{seed}"
            if not (d / "summary.json").is_file():
                raise ConfigError(f"runs_dir: run {d} is missing or unfinished (no summary.json); `make reproduce` trains it")
            summary = json.loads((d / "summary.json").read_text())
            it = _read(d / "iterations.csv")
            ret = np.array([float(r["charts/episodic_return"]) for r in it])
            runs.append({"agent": prefix, "seed": seed, "episodes": summary["episodes"], "train_time_s": summary["train_time_s"],
                         "final_return": float(ret[-10:].mean()), "final_train_success": float(np.mean([float(r["charts/success_rate"]) for r in it[-10:]])),
                         "eval_det_success": summary["eval_deterministic"]["success_rate"],
                         "eval_sto_success": summary["eval_stochastic"]["success_rate"],
                         "eval_det_final_abs_x_m": summary["eval_deterministic"]["final_abs_x_m"]})
            curves += [{"agent": prefix, "seed": seed, "iteration": int(r["iteration"]), "episodes": int(r["episodes"]),
                        "return": float(r["charts/episodic_return"]), "success_rate": float(r["charts/success_rate"])} for r in it]
    # loaded once every run is found: a missing one is refused before the first (and torch) is loaded
    actors = {(prefix, seed): load_actor(runs_dir / f"{prefix}_seed{seed}")[0] for prefix, seeds in agents.items() for seed in seeds}
    return runs, curves, actors


def tables(run_dir: Path, sac_dir: Path | None) -> str:
    """Tables 1-4 of the paper, echoed from the saved configs of the runs."""
    c = OmegaConf.to_container(OmegaConf.load(run_dir / "config.yaml"))
    env, a = c["env"], c["algo"]
    r = env["reward"]
    out = ["# Tables 1-4 as used (echoed from " + str(run_dir / "config.yaml") + ")", "",
           "## Table 1: reward", "", "| parameter | value |", "|---|---|"]
    out += [f"| {k} | {r[k]} |" for k in ("k1", "k2", "a_p", "v_min", "v_max", "k3", "gamma", "x_max", "k4")]
    out += [f"| success box (delta_x, delta_v) | {env['episode']['success_x_tol']} m, {env['episode']['success_v_tol']} m/s |", "",
            "## Table 2: networks", "", "| network | layers |", "|---|---|",
            f"| actor | 2 -> {' -> '.join(map(str, a['actor_hidden']))} -> 1 (tanh) |",
            f"| critic | 2 -> {' -> '.join(map(str, a['critic_hidden']))} -> 1 (tanh) |"]
    if sac_dir is not None:
        s = OmegaConf.to_container(OmegaConf.load(sac_dir / "config.yaml"))["algo"]
        h = " -> ".join(map(str, s["hidden"]))
        out += [f"| SAC actor | 2 -> {h} -> 2 x 1 (mean, log std; ReLU) |", f"| SAC Q networks (2) | 3 -> {h} -> 1 (ReLU) |"]
    out += ["", "## Table 3: physical parameters", "", "| parameter | value |", "|---|---|"]
    for section in ("uuv", "hydro", "geometry", "friction", "drive"):
        out += [f"| {section}.{k} | {v if v is not None else 'null (derived)'} |" for k, v in env[section].items()]
    out += [f"| episode.dt | {env['episode']['dt']} s |", "", "## Table 4: training", "", "| parameter | value |", "|---|---|"]
    out += [f"| {k} | {v} |" for k, v in a.items() if k not in ("actor_hidden", "critic_hidden")]
    out += [f"| total_episodes | {c['total_episodes']} |", f"| seed | {c['seed']} |"]
    return "\n".join(out) + "\n"


def summary_md(runs: list[dict], rob: list[dict], episodes: int) -> str:
    """Markdown tables of the headline numbers (docs/reproduction.md quotes them)."""
    lines = ["# Headline numbers (experiments/reproduce.py)", "",
             "## Training over seeds (return: mean of the last 10 iterations; 95% t-interval over seeds)", "",
             "| agent | seeds | final return | 95% t-interval | train success (last 10 it.) | eval success det / stoch (nominal) |",
             "|---|---|---|---|---|---|"]
    for agent in dict.fromkeys(r["agent"] for r in runs):
        rr = [r for r in runs if r["agent"] == agent]
        m, lo, hi = t_interval([r["final_return"] for r in rr])
        det = np.mean([r["eval_det_success"] for r in rr])
        sto = np.mean([r["eval_sto_success"] for r in rr])
        tr = np.mean([r["final_train_success"] for r in rr])
        ci = f"[{lo:.0f}, {hi:.0f}]" if np.isfinite(lo) else "-"
        lines.append(f"| {agent} | {len(rr)} | {m:.0f} | {ci} | {tr:.0%} | {det:.0%} / {sto:.0%} |")
    scen = list(dict.fromkeys(r["scenario"] for r in rob))
    lines += ["", f"## Success rate on held-out draws ({episodes} per scenario and policy; agents pooled over their seeds; Wilson 95%)", "",
              "| policy | " + " | ".join(scen) + " |", "|---|" + "---|" * len(scen)]
    groups = dict.fromkeys(r["policy"].rsplit("_seed", 1)[0] for r in rob)
    for g in groups:
        cells = []
        for sc in scen:
            rows = [r for r in rob if r["scenario"] == sc and r["measure"] == "success" and r["policy"].rsplit("_seed", 1)[0] == g]
            k, n = sum(r["count"] for r in rows), sum(r["episodes"] for r in rows)
            lo, hi = wilson_interval(k, n)
            cells.append(f"{k / n:.1%} [{lo:.1%}, {hi:.1%}]")
        lines.append(f"| {g} | " + " | ".join(cells) + " |")
    possible = [next(r for r in rob if r["scenario"] == sc)["docking_possible"] for sc in scen]
    lines.append("| *docking physically possible (bound <= 100 s)* | " + " | ".join(f"{p:.1%}" for p in possible) + " |")
    return "\n".join(lines) + "\n"


def export(c: dict, runs_dir: Path) -> None:
    """stage=export: the final actors of the agents in ``export`` ({run-name prefix: policy name}),
    every seed of ``agents``, as committed policies (policies/<name>_seed<k>; wsr_ppo.run.export)."""
    from wsr_ppo.run.export import commit_policy
    from wsr_ppo.run.provenance import git_commit
    from wsr_ppo.run.checkpoint import POLICIES

    head = git_commit(ROOT)
    for prefix, name in (c.get("export") or {}).items():
        if prefix not in c["agents"]:
            raise ConfigError(f"export.{prefix}: not an agent of `agents` (known: {sorted(c['agents'])})")
        for seed in c["agents"][prefix]:
            d = runs_dir / f"{prefix}_seed{seed}"
            if not (d / "summary.json").is_file():
                raise ConfigError(f"runs_dir: run {d} is missing or unfinished (no summary.json); `make reproduce` trains it")
            cmd = f"python experiments/train.py experiment=paper algo={prefix} seed={seed}"
            commit_policy(d, POLICIES, f"{name}_seed{seed}", f"{prefix} with the paper's settings (Table 4, 4200 episodes): behind Fig 16 and docs/results/reproduce",
                          cmd, f"`experiments/reproduce.py stage=export` at {head}")
            print(f"exported {d} -> {POLICIES / name}_seed{seed}.pt, .ts")


@hydra.main(version_base="1.3", config_path="../conf", config_name="reproduce")
@clean_errors
def main(cfg: DictConfig) -> None:
    c = OmegaConf.to_container(cfg, resolve=True)
    params = from_dict(c["env"])
    runs_dir, out = Path(c["runs_dir"]), Path(c["out_dir"])
    if c["stage"] not in ("all", "export"):
        raise ConfigError(f"stage: must be 'all' or 'export', got {c['stage']!r}")
    if c["stage"] == "export":
        return export(c, runs_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs, curves, actors = collect_runs(runs_dir, c["agents"])
    _write(out / "runs.csv", runs)
    _write(out / "learning_curves.csv", curves)
    compare_cfg = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))
    classical = compare_cfg["controllers"]
    import torch

    def policies(p, seed: int):
        pol = {name: controllers.make(spec, p, name) for name, spec in classical.items()}
        for (prefix, s), actor in actors.items():
            pol[f"{prefix}_seed{s}"] = force_policy(actor, p, deterministic=True, generator=torch.Generator().manual_seed(seed))
        return pol

    # --- nominal: every agent and seed beside the controllers and the bound
    rows, _, _ = compare.compare(params, policies(params, 0), episodes=1, seed=0)
    _write(out / "nominal.csv", [{k: r[k] for k in compare.COLUMNS} for r in rows])
    # --- trajectories of seed 0 (the paper's figures show one run), with termination as in training
    traj = {}
    for prefix in (a for a, seeds in c["agents"].items() if seeds):
        o = run(params, force_policy(actors[(prefix, c["agents"][prefix][0])], params, True), 1, seed=0)
        traj.update({f"{prefix}.{k}": o[k][:, 0] for k in SERIES})
    T = max(v.size for v in traj.values())
    cols = {"t_s": np.arange(1, T + 1) * params.episode.dt, **{k: np.pad(v, (0, T - v.size), mode="edge") for k, v in traj.items()}}
    np.savetxt(out / "trajectories.csv", np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="", fmt="%.8g")
    # --- Fig 16: robustness Monte Carlo on held-out draws
    rob = []
    R = c["robustness"]
    for scen in R["scenarios"]:
        p = compare.scenario_params(params, scen)
        rows, _, _ = compare.compare(p, policies(p, R["seed"]), R["episodes"], R["seed"])
        for r in rows:
            for what in ("success", "docked"):
                k = int(round(r[what] * R["episodes"]))
                lo, hi = wilson_interval(k, R["episodes"])
                rob.append({"scenario": scen, "policy": r["controller"], "measure": what, "episodes": R["episodes"], "count": k,
                            "rate": k / R["episodes"], "wilson_lo": lo, "wilson_hi": hi,
                            "docking_possible": r["docking_possible"], "bound_s": r["bound_s"]})
        print(f"robustness {scen}: bound says docking possible in {rows[0]['docking_possible']:.1%} of the draws")
    _write(out / "robustness.csv", rob)
    (out / "summary.md").write_text(summary_md(runs, rob, R["episodes"]))
    sac = runs_dir / f"sac_seed{c['agents']['sac'][0]}" if c["agents"].get("sac") else None
    (out / "tables.md").write_text(tables(runs_dir / f"wsr_e_ppo_seed{c['agents']['wsr_e_ppo'][0]}", sac))
    print(f"wrote {out}/runs.csv, learning_curves.csv, nominal.csv, trajectories.csv, robustness.csv, tables.md, summary.md")


if __name__ == "__main__":
    main()
