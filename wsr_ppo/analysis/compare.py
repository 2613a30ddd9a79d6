"""The comparison harness (paper 5.5): any set of force policies on the same scenarios and seeds,
beside the time-optimal bound. One table, one set of trajectories.

Every policy (classical controller or trained actor) runs through envs.closed_loop.run on the
same batch of scenario draws, for the whole episode (``episode.terminate_on_success`` off, so a
controller that leaves the box again is seen), measured by wsr_ppo.analysis.evaluation.episode_metrics.
Per policy the table gives rates for the yes/no metrics and, for the rest, the mean over the
episodes (times over the episodes that docked; nan if none did).
"""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from envs.arresting_gear import ArrestingGearVectorEnv
from envs.closed_loop import in_episode, run
from envs.reward import velocity_limit
from envs.params import EnvParams, ScenarioParams
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.model import PlantModel
from wsr_ppo.analysis.evaluation import METRICS, NO_RECOVERY, episode_metrics

SCENARIOS = Path(__file__).resolve().parents[2] / "conf" / "scenario"

#: table columns besides METRICS: the bound and the ratio to it
BOUND_COLUMNS = {
    "bound_s": "time-optimal bound inside the velocity envelope [s] (mean over the draws)",
    "recovery_over_bound": "recovery time / bound, per docked episode, mean [-]",
    "bound_free_s": "time-optimal bound under the actuator limits alone (no envelope) [s]",
    "recovery_over_bound_free": "recovery time / bound without the envelope, per docked episode, mean [-]",
    "docking_possible": "share of the draws for which docking inside the velocity envelope is possible (bound <= horizon)",
    "docking_possible_free": "share of the draws for which docking is possible under the actuator limits alone (free bound <= horizon)",
    "docked_in_envelope": "share of the draws docked while keeping the envelope (<= 0.5 mm/s over it at every step, above it on <= 0.5% of the steps)",
    "docked_impossible_in_envelope": "share of the draws docked although the bound says docking inside the envelope is impossible",
    "impossible_excess_mps": "largest envelope excess of those docked-but-impossible episodes [m/s] (nan: none)",
}


#: an episode keeps the envelope when |v| exceeds it by at most ENVELOPE_TOL [m/s] at every step and
#: on at most ENVELOPE_SHARE of the steps (issue 19's targets; "docked_in_envelope")
ENVELOPE_TOL = 0.0005
ENVELOPE_SHARE = 0.005



def scenario_params(params, name: str):
    """The env parameters with conf/scenario/<name>.yaml as their per-episode draws."""
    s = OmegaConf.to_container(OmegaConf.load(SCENARIOS / f"{name}.yaml"))
    for base in s.pop("defaults", []) or []:
        s = {**OmegaConf.to_container(OmegaConf.load(SCENARIOS / f"{base}.yaml")), **s}
    return params.replace(**{f"scenario.{k}": v for k, v in s.items()})


def with_scenario(params, name: str):
    """The env parameters with their own scenario replaced by conf/scenario/<name>.yaml alone (a
    policy trained on a spread of starts or on feasible plants is judged on the scenario's draws)."""
    fresh = ScenarioParams(0.0, 0.0)
    return scenario_params(params.replace(**{f"scenario.{f.name}": getattr(fresh, f.name) for f in dataclasses.fields(fresh)}), name)


def keeps_envelope(m: dict) -> np.ndarray:
    """(n,) bool: the episodes of ``episode_metrics`` that keep the velocity envelope."""
    return (m["envelope_excess_mps"] <= ENVELOPE_TOL) & (m["envelope_time_share"] <= ENVELOPE_SHARE)


def bounds(params: EnvParams, episodes: int, seed: int) -> tuple[np.ndarray, np.ndarray, time_optimal.Solution]:
    """(bound with envelope, bound without, solution) for each draw of the scenario, with each
    draw's true constants and initial state (the same draws closed_loop.run makes). Draws with
    the same plant and start (a scenario that only draws sensor noise) are solved once."""
    env = ArrestingGearVectorEnv(episodes, params, autoreset_mode="disabled")
    env.reset(seed=seed)
    model = PlantModel.of_env(env)
    key = np.column_stack([env.x, env.v] + [model.values[k] for k in sorted(model.values)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    m, x, v = model.take(first), env.x[first], env.v[first]
    s = time_optimal.solve(m, x, v, params, envelope=True)
    sol = time_optimal.Solution(**{f.name: getattr(s, f.name)[..., inverse] for f in dataclasses.fields(s)})  # draws: the last axis
    free = time_optimal.bound(m, x, v, params, envelope=False)[inverse]
    return sol.time, free, sol


def horizon_params(params: EnvParams, horizon_s: float | None) -> EnvParams:
    """The comparison's plant: episodes run on after docking, for ``horizon_s`` [s] (None: the
    episode's own max_steps)."""
    over = {"episode.terminate_on_success": False}
    if horizon_s is not None:
        over["episode.max_steps"] = int(round(horizon_s / params.episode.dt))
    return params.replace(**over)


def compare(params: EnvParams, policies: dict, episodes: int = 1, seed: int = 0, horizon_s: float | None = None,
            rest_v_tol: float | None = None, per_episode: dict | None = None, solved: tuple | None = None, keep_runs: bool = True):
    """Run every ``name: policy(x, v) -> force`` on the same draws for ``horizon_s`` [s] (None:
    the episode's max_steps). ``rest_v_tol`` [m/s]: docked also needs |v| below it at the end.
    Returns (rows, runs, solution): one table row per policy, {name: closed_loop.run result}, the
    bound's solution. ``per_episode``, if given, receives {name: episode metrics} and the draws'
    bounds under "bound" and "bound_free". ``solved``: the ``bounds`` of these draws, if already
    computed; ``keep_runs`` false: runs is empty (a run of 1000 draws to 200 s is ~0.2 GB)."""
    params = horizon_params(params, horizon_s)
    horizon = params.episode.max_steps * params.episode.dt
    bound, free, sol = solved or bounds(params, episodes, seed)
    if per_episode is not None:
        per_episode.update(bound=bound, bound_free=free)
    rows, runs = [], {}
    for name, policy in policies.items():
        out = run(params, policy, episodes, seed=seed)
        if keep_runs:
            runs[name] = out
        m = episode_metrics(out, params, rest_v_tol)
        if per_episode is not None:
            per_episode[name] = m
        row = {"controller": name, "episodes": episodes}
        for key in METRICS:
            val = m[key]
            if val.dtype == bool:
                row[key] = float(val.mean())
            elif key.endswith("_s"):
                row[key] = float(val[np.isfinite(val)].mean()) if np.isfinite(val).any() else math.nan
            else:
                row[key] = float(val.mean())
        ok = np.isfinite(m["recovery_time_s"]) & np.isfinite(bound)
        row["bound_s"] = float(bound[np.isfinite(bound)].mean()) if np.isfinite(bound).any() else math.nan
        row["recovery_over_bound"] = float((m["recovery_time_s"][ok] / bound[ok]).mean()) if ok.any() else math.nan
        row["bound_free_s"] = float(free[np.isfinite(free)].mean()) if np.isfinite(free).any() else math.nan
        okf = np.isfinite(m["recovery_time_s"]) & np.isfinite(free)
        row["recovery_over_bound_free"] = float((m["recovery_time_s"][okf] / free[okf]).mean()) if okf.any() else math.nan
        row["docking_possible"] = float((bound <= horizon).mean())
        row["docking_possible_free"] = float((free <= horizon).mean())
        row["docked_in_envelope"] = float((m["docked"] & keeps_envelope(m)).mean())
        flagged = m["docked"] & ~(bound <= horizon)  # docked where the envelope says it cannot be
        row["docked_impossible_in_envelope"] = float(flagged.mean())
        row["impossible_excess_mps"] = float(m["envelope_excess_mps"][flagged].max()) if flagged.any() else math.nan
        rows.append(row)
    return rows, runs, sol


def episode_rows(out: dict, params, seed: int) -> list[dict]:
    """One row per episode: its metrics (evaluation.METRICS), whether it kept the envelope, where and
    when it exceeded the envelope most (x [m], t [s]), and its plant's drawn constants (seed: the draws')."""
    m = episode_metrics(out, params)
    excess = np.where(in_episode(out), np.abs(out["v"]) - velocity_limit(out["x"], params.reward), -np.inf)
    worst = np.argmax(excess, 0)
    n = excess.shape[1]
    env = ArrestingGearVectorEnv(n, params, autoreset_mode="disabled")
    env.reset(seed=seed)  # the same draws as the run's
    drawn = {k: v for k, v in env.values.items() if np.ptp(v) > 0}
    kept = keeps_envelope(m)
    return [{"episode": i, "kept_envelope": bool(kept[i]), **{k: _num(m[k][i]) for k in METRICS},
             "worst_excess_x_m": float(out["x"][worst[i], i]), "worst_excess_t_s": float((worst[i] + 1) * params.episode.dt),
             "x0_m": float(env.x[i]), "v0_mps": float(env.v[i]), **{k: float(v[i]) for k, v in drawn.items()}} for i in range(n)]


def _num(v):
    return bool(v) if isinstance(v, np.bool_) else float(v)


def breach_correlations(rows: list[dict]) -> dict[str, float]:
    """Pearson correlation over the episodes of "left the envelope" (0/1) with each drawn constant
    (and start) that varies; {} when every episode kept it, or left it."""
    left = np.array([not r["kept_envelope"] for r in rows], dtype=float)
    if len(rows) < 3 or left.min() == left.max():
        return {}
    keys = [k for k in rows[0] if k in ("x0_m", "v0_mps") or "." in k]
    out = {}
    for k in keys:
        col = np.array([r[k] for r in rows])
        if np.ptp(col) > 0:
            out[k] = float(np.corrcoef(col, left)[0, 1])
    return dict(sorted(out.items(), key=lambda kv: -abs(kv[1])))


VALIDATION = ("success", "docked", "docked_in_envelope", "recovery_over_bound", "envelope_time_share", "docking_possible")


def validation(params: EnvParams, policy, spec: dict) -> dict:
    """A policy on the validation draws that a choice (a search's objective) is made on: ``spec``
    = {scenario (conf/scenario/<name>), episodes, seed, horizon_s [s], rest_v_tol [m/s]}, the draws
    from the plant of ``params`` with its own scenario replaced. Rates over the draws of success,
    docked and docked inside the envelope; recovery / bound (mean over the docked draws), envelope
    time share (mean), the share of draws where docking inside the envelope is possible."""
    p = with_scenario(params, spec["scenario"])
    row = compare(p, {"policy": policy}, spec["episodes"], spec["seed"], spec["horizon_s"], spec["rest_v_tol"], keep_runs=False)[0][0]
    return {k: row[k] for k in VALIDATION}


# ---------------------------------------------------------------------------- files
COLUMNS = ("controller", "success", "docked", "first_entry_s", "recovery_time_s", "bound_s", "recovery_over_bound",
           "bound_free_s", "recovery_over_bound_free", "overshoot_m", "peak_speed_mps", "envelope_time_share", "envelope_excess_mps", "peak_force_N",
           "force_tv_N", "force_max_step_N", "hydraulic_energy_J", "final_abs_x_m", "final_abs_v_mps", "at_rest", "rest_x_m", "return",
           "docked_in_envelope", "docking_possible", "docking_possible_free", "docked_impossible_in_envelope", "impossible_excess_mps", "episodes")


def write_csv(rows: list[dict], path: str | Path) -> Path:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(COLUMNS))
        w.writeheader()
        w.writerows({k: r[k] for k in COLUMNS} for r in rows)
    return Path(path)


def _fmt(key: str, v) -> str:
    if isinstance(v, str):
        return v
    if isinstance(v, float) and math.isnan(v):
        return NO_RECOVERY if key in ("first_entry_s", "recovery_time_s", "recovery_over_bound", "recovery_over_bound_free") else "-"
    if key in ("success", "docked", "at_rest", "docked_in_envelope", "docking_possible", "docking_possible_free", "docked_impossible_in_envelope"):
        return f"{100 * v:.0f}%"
    if key == "envelope_time_share":
        return f"{100 * v:.1f}%"
    if key.endswith("_N") or key.endswith("_J") or key == "return":
        return f"{v:.0f}"
    if key.endswith("_s"):
        return f"{v:.1f}"
    if key in ("recovery_over_bound", "recovery_over_bound_free"):
        return f"{v:.3f}"
    if key == "episodes":
        return f"{v:d}"
    return f"{v:.3f}"


def write_markdown(rows: list[dict], path: str | Path, title: str) -> Path:
    """The table as Markdown, with a legend of every column."""
    legend = {**METRICS, **BOUND_COLUMNS, "controller": "controller or trained policy", "episodes": "scenario draws"}
    lines = [f"# {title}", "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(k, r[k]) for k in COLUMNS) + " |" for r in rows]
    lines += ["", "Columns:", ""] + [f"- `{k}`: {legend[k]}" for k in COLUMNS]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def write_trajectories(runs: dict, sol: time_optimal.Solution, params: EnvParams, csv_path, png_path, title: str, index: int = 0):
    """Position, velocity and command force of episode ``index`` of every policy (cf. Figs 21-23),
    and the time-optimal motion (dashed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dt = params.episode.dt
    T = max(out["x"].shape[0] for out in runs.values())
    cols, data = ["t_s"], [np.arange(1, T + 1) * dt]
    for name, out in runs.items():
        for key in ("x", "v", "force_cmd"):
            col = out[key][:, index]
            cols.append(f"{name}.{key}")
            data.append(np.pad(col, (0, T - col.size), mode="edge"))
    tb, xb, vb = time_optimal.trajectory(sol, index)
    if np.isfinite(tb[-1]):  # the time-optimal motion on the same clock (nan after it docks)
        for key, series in (("x", xb), ("v", vb)):
            cols.append(f"bound.{key}")
            data.append(np.interp(data[0], tb, series, right=np.nan))
    np.savetxt(csv_path, np.column_stack(data), delimiter=",", header=",".join(cols), comments="", fmt="%.8g")

    fig, axes = plt.subplots(3, 1, figsize=(12.5, 10), sharex=True)
    colors = plt.get_cmap("tab20").colors  # 20 distinct colours (the default cycle repeats after 10), then dashed
    for i, (name, out) in enumerate(runs.items()):
        t = np.arange(1, out["x"].shape[0] + 1) * dt
        style = {"color": colors[i % len(colors)], "ls": "-" if i < len(colors) else "--"}
        for ax, key in zip(axes, ("x", "v", "force_cmd")):
            ax.plot(t, out[key][:, index], label=name, lw=1.2, **style)
    if np.isfinite(tb[-1]):
        axes[0].plot(tb, xb, "k--", lw=1, label=f"time-optimal motion (bound {sol.time[index]:.1f} s)")
        axes[1].plot(tb, vb, "k--", lw=1)
    e = params.episode
    axes[0].axhspan(-e.success_x_tol, e.success_x_tol, color="g", alpha=0.12)
    axes[1].axhspan(-e.success_v_tol, e.success_v_tol, color="g", alpha=0.12)
    for ax, label in zip(axes, ("position x [m]", "velocity v [m/s]", "command force [N]")):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the axes: no curve hidden
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110, bbox_inches="tight")  # the legend outside the axes kept whole
    plt.close(fig)
