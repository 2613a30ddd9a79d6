"""Every figure of the paper's results section from the stored results, no training, no simulation.

    python experiments/figures.py             # = make figures; reads docs/results/, writes docs/figures/

Inputs (committed): docs/results/reproduce/*.csv (experiments/reproduce.py),
docs/results/compare/trajectories.csv (experiments/compare.py) and, where present,
docs/results/docking/*.csv (experiments/ladder.py: the docking variant and its ladder).
Outputs: docs/figures/fig*.png. The paper's reported values (PAPER below, quoted from its text)
are drawn beside ours wherever the paper gives a number.
"""

from __future__ import annotations

import argparse
import csv
import sys
import textwrap
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from envs import load_preset  # noqa: E402
from envs.reward import velocity_limit  # noqa: E402
from wsr_ppo.analysis.stats import pooled_seeds, pooled_wilson_interval, wilson_interval  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
LABEL = {"wsr_e_ppo": "WSR-E-PPO", "no_pbrs": "w/o PBRS", "no_entropy": "w/o entropy", "vanilla_ppo": "vanilla PPO",
         "sac": "SAC", "dr_wsr_e_ppo": "WSR-E-PPO + domain rand.", "kedt_pid": "KEDT+PID", "constant_tension": "constant tension",
         "envelope_tracking": "envelope tracking + FF", "docking": "docking variant (experiment=docking)"}
#: the paper's own numbers (section 5, quoted in docs/reproduction.md)
PAPER = {"start_return": -14000.0, "final_return": -8500.0, "converged_after": 3000, "recovery_s": 80.0, "peak_speed": 0.042,
         "peak_force": 800.0, "current": (0.51, 0.85),
         "robustness": {"initial_position": 1.0, "initial_velocity": 0.9, "compound": 0.9}}
FORCE_TV_N, FORCE_STEP_N = 3528.0, 99.0  # N: issue 19's force quality, experiment=docking's (docs/reproduction.md)
DOCKING_RUNG = "stop_point_feature"  # the top rung of conf/ladder.yaml = experiment=docking
PAPER_STYLE = dict(color="k", marker="*", ms=11, ls="none", zorder=6)


def read(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def columns(path: Path) -> dict[str, np.ndarray]:
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    return {name: data[name] for name in data.dtype.names}


def curves(rows: list[dict], key: str = "agent") -> dict[str, dict[int, tuple[np.ndarray, np.ndarray]]]:
    """agent -> seed -> (episodes, mean return per iteration)."""
    out: dict = defaultdict(dict)
    by = defaultdict(list)
    for r in rows:
        by[(r[key], int(r["seed"]))].append((int(r["episodes"]), float(r["return"])))
    for (agent, seed), pts in by.items():
        pts.sort()
        out[agent][seed] = (np.array([p[0] for p in pts]), np.array([p[1] for p in pts]))
    return out


def batch_size(agent_curves: dict) -> int:
    eps = next(iter(agent_curves.values()))[0]
    return int(eps[1] - eps[0]) if eps.size > 1 else int(eps[0])


def band(ax, agent_curves: dict, label: str, color=None):
    eps = next(iter(agent_curves.values()))[0]
    R = np.array([agent_curves[s][1] for s in sorted(agent_curves)])
    m, sd = R.mean(0), R.std(0, ddof=1) if R.shape[0] > 1 else np.zeros(R.shape[1])
    line, = ax.plot(eps, m, label=f"{label} (mean of {R.shape[0]} seeds)", color=color)
    ax.fill_between(eps, m - sd, m + sd, alpha=0.2, color=line.get_color())
    return line


def paper_return(ax) -> None:
    """The paper's Fig 10: starts near -14 000, converges to ~-8500 after episode 3000."""
    ax.plot([0], [PAPER["start_return"]], **PAPER_STYLE, label="paper: starts at ~-14 000")
    ax.hlines(PAPER["final_return"], PAPER["converged_after"], 4200, colors="k", linestyles="--", lw=1.5,
              label="paper: converged at ~-8500 (episodes 3000-4200)")


def save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def success_box(ax_x, ax_v, p) -> None:
    e = p.episode
    ax_x.axhspan(-e.success_x_tol, e.success_x_tol, color="g", alpha=0.12, label=f"success box |x| < {e.success_x_tol:g} m")
    ax_v.axhspan(-e.success_v_tol, e.success_v_tol, color="g", alpha=0.12, label=f"|v| < {e.success_v_tol:g} m/s")


def main(results: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    rep = results / "reproduce"
    p = load_preset("towing")
    C = curves(read(rep / "learning_curves.csv"))
    T = columns(rep / "trajectories.csv")
    t = T["t_s"]
    B = batch_size(C["wsr_e_ppo"])

    # --- Fig 10: learning curve of WSR-E-PPO, seed 0
    fig, ax = plt.subplots(figsize=(8, 4.5))
    eps, ret = C["wsr_e_ppo"][0]
    ax.plot(eps, ret, label=f"ours, WSR-E-PPO seed 0: mean return of each batch of {B} episodes")
    paper_return(ax)
    ax.set(xlabel="training episodes", ylabel="episodic return", title="Fig 10: learning curve")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    save(fig, out / "fig10_learning_curve.png")

    # --- Figs 11-14: the trained WSR-E-PPO policy (seed 0, deterministic, nominal scenario)
    fig, axes = plt.subplots(4, 1, figsize=(8, 12), sharex=True)
    k = "wsr_e_ppo."
    axes[0].plot(t, T[k + "x"], label="x [m]")
    ax_v = axes[0].twinx()
    ax_v.plot(t, T[k + "v"], color="C1", label="v [m/s]")
    lim = velocity_limit(T[k + "x"], p.reward)
    ax_v.plot(t, -lim, color="C1", ls=":", lw=1, label="velocity envelope -v_limit(x)")
    axes[0].axhspan(-p.episode.success_x_tol, p.episode.success_x_tol, color="g", alpha=0.12, label="success box (x)")
    axes[0].axvline(PAPER["recovery_s"], color="k", ls="--", lw=1, label="paper: docked at ~80 s")
    ax_v.axhline(-PAPER["peak_speed"], color="C1", ls="--", lw=0.8, label="paper: peak -0.042 m/s")
    axes[0].set_ylabel("position x [m]")
    ax_v.set_ylabel("velocity v [m/s]", color="C1")
    axes[0].set_title("Fig 11: kinematics (ours: no docking, overshoot past the dock)")
    h1, l1 = axes[0].get_legend_handles_labels()
    h2, l2 = ax_v.get_legend_handles_labels()
    axes[0].legend(h1 + h2, l1 + l2, fontsize=7, loc="upper right")
    axes[1].plot(t, T[k + "force_cmd"], label="command")
    axes[1].plot(t, T[k + "drive_force"], label="drive output", lw=0.8)
    axes[1].plot(t, T[k + "exit_tension"], label="exit tension", lw=0.8)
    axes[1].plot([1.0], [PAPER["peak_force"]], **PAPER_STYLE, label="paper: peak ~800 N, then 150-200 N")
    axes[1].hlines([150, 200], 30, 80, colors="k", linestyles=":", lw=1)
    axes[1].set(ylabel="force [N]", title="Fig 12: commanded force")
    axes[1].legend(fontsize=7, loc="center right")
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(T[k + "drive_force"] > 1.0, T[k + "exit_tension"] / T[k + "drive_force"], np.nan)
    axes[2].plot(t, ratio, label="ours")
    axes[2].axhline(0.5, color="k", ls="--", lw=1, label="paper: friction takes ~50% (calibrated)")
    axes[2].set(ylabel="exit tension / drive output [-]", title="Fig 13: force transmission ratio")
    axes[2].legend(fontsize=7)
    axes[3].plot(t, T[k + "valve_current"], label="ours")
    axes[3].axhspan(*PAPER["current"], color="k", alpha=0.1, label="paper: 0.51 -> 0.85 A")
    axes[3].set(ylabel="valve current [A]", xlabel="time [s]", title="Fig 14: valve current")
    axes[3].legend(fontsize=7)
    for ax in axes:
        ax.grid(alpha=0.3)
    save(fig, out / "fig11_14_wsr_e_ppo.png")

    # --- Fig 15: WSR-E-PPO over the seeds, mean +- 1 std
    fig, ax = plt.subplots(figsize=(8, 4.5))
    band(ax, C["wsr_e_ppo"], f"ours, WSR-E-PPO, batches of {B}")
    paper_return(ax)
    ax.set(xlabel="training episodes", ylabel="episodic return", title="Fig 15: learning curve over seeds (+-1 std)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    save(fig, out / "fig15_seeds.png")

    # --- Figs 17-19: the ablations
    for num, agent in ((17, "no_pbrs"), (18, "no_entropy"), (19, "vanilla_ppo")):
        if agent not in C:
            print(f"skipped fig {num}: no {agent} runs in the results")
            continue
        fig, axes = plt.subplots(2, 2, figsize=(11, 7))
        band(axes[0, 0], C["wsr_e_ppo"], "WSR-E-PPO", color="0.5")
        band(axes[0, 0], C[agent], LABEL[agent], color="C3")
        axes[0, 0].set(xlabel="training episodes", ylabel=f"episodic return (batch mean, {B} episodes)", title="(a) episodic return")
        axes[0, 0].legend(fontsize=8)
        for ax, key, ylabel, title in ((axes[0, 1], "x", "x [m]", "(b) position"), (axes[1, 0], "v", "v [m/s]", "(c) velocity"),
                                       (axes[1, 1], "force_cmd", "command force [N]", "(d) control force")):
            ax.plot(t, T[f"wsr_e_ppo.{key}"], color="0.5", label="WSR-E-PPO")
            ax.plot(t, T[f"{agent}.{key}"], color="C3", label=LABEL[agent])
            ax.set(xlabel="time [s]", ylabel=ylabel, title=title + " (seed 0, deterministic)")
        success_box(axes[0, 1], axes[1, 0], p)
        axes[1, 0].plot(t, -velocity_limit(T[f"{agent}.x"], p.reward), color="C3", ls=":", lw=1, label="envelope -v_limit(x)")
        for ax in (axes[0, 1], axes[1, 0], axes[1, 1]):
            ax.legend(fontsize=7)
        for ax in axes.flat:
            ax.grid(alpha=0.3)
        fig.suptitle(f"Fig {num}: {LABEL[agent]}")
        save(fig, out / f"fig{num}_{agent}.png")

    # --- Fig 20: training returns of the learned agents
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for agent in (a for a in ("wsr_e_ppo", "vanilla_ppo", "sac") if a in C):
        band(ax, C[agent], LABEL[agent])
    paper_return(ax)
    ax.set(xlabel="training episodes", ylabel=f"episodic return (mean of each batch of {B})", title="Fig 20: training returns (+-1 std over seeds)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    save(fig, out / "fig20_returns.png")

    dock = results / "docking"
    has_docking = (dock / "variants.csv").is_file()

    # --- Figs 21-23: displacement, velocity, force of every controller (docs/results/compare), the
    # docking variant (docs/results/docking, seed 0) and the time-optimal motion
    K = columns(results / "compare" / "trajectories.csv")
    series = {n: (K["t_s"], K[f"{n}.x"], K[f"{n}.v"], K[f"{n}.force_cmd"])
              for n in dict.fromkeys(k.rsplit(".", 1)[0] for k in K if "." in k and not k.startswith("bound."))}
    if has_docking:
        D = columns(dock / "trajectories.csv")
        series["docking"] = (D["t_s"], D[f"{DOCKING_RUNG}.x"], D[f"{DOCKING_RUNG}.v"], D[f"{DOCKING_RUNG}.force_cmd"])
    fig, axes = plt.subplots(4, 1, figsize=(9, 14))
    for name, (tt, x, v, f) in series.items():
        lw, z = (2.2, 5) if name == "docking" else (1.1, 3)
        axes[0].plot(tt, x, label=LABEL.get(name, name), lw=lw, zorder=z)
        axes[1].plot(tt, v, lw=lw, zorder=z)
        axes[2].plot(tt, f, lw=lw, zorder=z)
        axes[3].plot(x, np.abs(v), lw=lw, zorder=z)
    if "bound.x" in K:
        axes[0].plot(K["t_s"], K["bound.x"], "k--", lw=1.6, zorder=6, label="time-optimal motion (the bound)")
        axes[1].plot(K["t_s"], K["bound.v"], "k--", lw=1.6, zorder=6)
        axes[3].plot(K["bound.x"], np.abs(K["bound.v"]), "k--", lw=1.6, zorder=6)
    success_box(axes[0], axes[1], p)
    axes[0].axvline(PAPER["recovery_s"], color="k", ls=":", lw=1.2, label="paper: WSR-E-PPO docked at ~80 s")
    xs = np.linspace(-0.5, 2.6, 600)
    axes[3].plot(xs, velocity_limit(xs, p.reward), color="r", lw=1, ls="-.", label="velocity envelope v_limit(x) (Table 1)")
    axes[3].axhline(PAPER["peak_speed"], color="k", ls=":", lw=1, label="paper: WSR-E-PPO peak 0.042 m/s")
    axes[3].add_patch(plt.Rectangle((-p.episode.success_x_tol, 0), 2 * p.episode.success_x_tol, p.episode.success_v_tol, color="g", alpha=0.25))
    for ax, ylabel, title in zip(axes, ("x [m]", "v [m/s]", "command force [N]", "|v| [m/s]"),
                                 ("Fig 21: displacement", "Fig 22: velocity", "Fig 23: commanded force",
                                  "phase plane: speed against position, with the velocity envelope and the success box")):
        ax.set(ylabel=ylabel, title=title)
        ax.grid(alpha=0.3)
    for ax in axes[:3]:
        ax.set_xlabel("time [s]")
    axes[1].set_ylim(-0.08, 0.06)
    axes[3].set(xlabel="x [m]", xlim=(-0.5, 2.6), ylim=(0, 0.07))
    axes[0].legend(fontsize=7, loc="upper right", ncol=2)
    axes[1].legend(fontsize=7, loc="lower right")
    axes[3].legend(fontsize=7, loc="upper right")
    save(fig, out / "fig21_23_comparison.png")

    # --- Fig 16 (and domain randomisation): robustness Monte Carlo
    rob = [r for r in read(rep / "robustness.csv") if r["measure"] == "success"]
    if has_docking:
        rob += [{**r, "policy": r["policy"].replace(DOCKING_RUNG, "docking")} for r in read(dock / "robustness.csv")
                if r["measure"] == "success" and r["variant"] == DOCKING_RUNG]
    scenarios = list(dict.fromkeys(r["scenario"] for r in rob))
    groups = ["wsr_e_ppo", "dr_wsr_e_ppo", "no_entropy", "vanilla_ppo", "sac", "docking", "kedt_pid", "envelope_tracking", "constant_tension"]

    def pooled(scen: str, group: str):
        rows = [r for r in rob if r["scenario"] == scen and (r["policy"] == group or r["policy"].startswith(group + "_seed"))]
        k, n = sum(int(r["count"]) for r in rows), sum(int(r["episodes"]) for r in rows)
        return (k / n, *wilson_interval(k, n), len(rows)) if n else None

    groups = [g for g in groups if any(pooled(s, g) for s in scenarios)]
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), sharex=True, sharey=True)
    for ax, scen in zip(axes.flat, scenarios):
        y = np.arange(len(groups))[::-1]
        for yi, g in zip(y, groups):
            v = pooled(scen, g)
            color = "C3" if g == "docking" else ("C0" if g in ("wsr_e_ppo", "dr_wsr_e_ppo", "no_entropy", "vanilla_ppo", "sac") else "C7")
            ax.barh(yi, 100 * v[0], 0.7, xerr=[[100 * (v[0] - v[1])], [100 * (v[2] - v[0])]], color=color, capsize=2)
            ax.text(min(100 * v[2] + 1.5, 101), yi, f"{100 * v[0]:.1f}%", va="center", fontsize=8,
                    bbox=dict(facecolor="white", edgecolor="none", pad=0.5, alpha=0.85), zorder=7)
        possible = float(next(r for r in rob if r["scenario"] == scen)["docking_possible"])
        ax.axvline(100 * possible, color="k", ls="--", lw=1.2)
        ax.text(100 * possible - 1, y[-1] - 0.75, f"docking physically possible: {100 * possible:.1f}%", ha="right", fontsize=8)
        if scen in PAPER["robustness"]:
            ax.plot([100 * PAPER["robustness"][scen]], [y[0]], **PAPER_STYLE)
            ax.text(100 * PAPER["robustness"][scen] - 2, y[0] + 0.45, f"paper: {100 * PAPER['robustness'][scen]:.0f}%", ha="right", fontsize=8)
        seeds = {g: pooled(scen, g)[3] for g in groups}
        ax.set_yticks(y, [LABEL.get(g, g) + (f" ({seeds[g]} seeds)" if seeds[g] > 1 else "") for g in groups], fontsize=8)
        ax.set(xlim=(0, 118), ylim=(y[-1] - 1.2, y[0] + 0.9), title=scen)
        ax.grid(alpha=0.3, axis="x")
    fig.supxlabel("success rate on held-out draws [%] (Wilson 95%); star: the paper's WSR-E-PPO; dashed: the time-optimal bound's share", fontsize=10)
    fig.suptitle("Fig 16 as reproduced (make reproduce): 200 draws of seed 20261212 per scenario and policy, 100 s (agents: seeds pooled)\n"
                 "the fair Fig 16 (both tunings, both ceilings, 1000 held-out draws, 200 s) is fig16_robustness.png")
    save(fig, out / "fig16_reproduction.png")

    # --- beyond the paper: domain randomisation, per seed, on the same held-out compound draws
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, scen in zip(axes, [s for s in ("compound", "compound_tied") if s in scenarios]):
        for j, group in enumerate(("wsr_e_ppo", "dr_wsr_e_ppo")):
            if group not in C:
                continue
            rows = sorted((r for r in rob if r["scenario"] == scen and r["policy"].startswith(group + "_seed")), key=lambda r: r["policy"])
            x = np.arange(len(rows)) + (j - 0.5) * 0.38
            rate = np.array([float(r["rate"]) for r in rows])
            err = np.array([[float(r["rate"]) - float(r["wilson_lo"]), float(r["wilson_hi"]) - float(r["rate"])] for r in rows]).T
            ax.bar(x, 100 * rate, 0.38, yerr=100 * err, capsize=3, label=LABEL[group])
            for xi, r in zip(x, rows):
                ax.text(xi, 2, r["policy"].rsplit("_seed", 1)[1], ha="center", fontsize=7)
        possible = float(next(r for r in rob if r["scenario"] == scen)["docking_possible"])
        ax.axhline(100 * possible, color="k", lw=1, ls="--", label="docking physically possible")
        ax.set(title=f"{scen}: success per training seed (Wilson 95%)", xlabel="training seed (numbers in the bars)", xticks=[], ylim=(0, 110))
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_ylabel("success rate [%]")
    axes[0].legend(fontsize=8, loc="upper left")
    save(fig, out / "fig_domain_randomization.png")

    if has_docking:
        ladder_figures(dock, out, p)
    if (results / "safe_docking" / "variants.csv").is_file():
        safe_ladder_figure(results / "safe_docking", out, p)
    # the rounds of the safe-docking ladder (conf/ladder_safe_roundN.yaml): each beside the rung it branches from.
    # Rounds 3 and 9 drew their probes' seeds into a rung of their own; every other round is its probes.
    for d in sorted((results / "safe_docking").glob("round*/variants.csv"), key=lambda f: int(f.parent.name.removeprefix("round"))):
        k = int(d.parent.name.removeprefix("round"))
        round_figure(d.parent, out, f"fig_safe_docking_round{k}.png", probes=k not in (3, 9))
    if list((results / "safe_docking").glob("round*/validation.csv")):
        tradeoff_figure(results / "safe_docking", out)
    if (results / "robustness" / "robustness.csv").is_file():
        fair_robustness_figures(results / "robustness", out)


def ladder_figures(dock: Path, out: Path, p) -> None:
    """The docking ladder (conf/ladder.yaml): what each change does, and the variant's learning."""
    rows = [r for r in read(dock / "variants.csv") if r["kind"] == "rung"]
    rob = [r for r in read(dock / "robustness.csv") if r["measure"] == "docked" and r["scenario"] == "compound"]
    rungs = list(dict.fromkeys(r["variant"] for r in rows))
    fig, axes = plt.subplots(1, 4, figsize=(16, 5.2), sharey=True)
    y = np.arange(len(rungs))[::-1]
    for yi, name in zip(y, rungs):
        rr = [r for r in rows if r["variant"] == name]
        k = sum(r["docked"] == "True" for r in rr)
        axes[0].barh(yi, k, 0.7, color="C2" if k == len(rr) else "C1" if k else "C3")
        axes[0].text(k + 0.1, yi, f"{k}/{len(rr)}", va="center", fontsize=9)
        ratios = [float(r["recovery_over_bound"]) for r in rr if r["docked"] == "True"]
        axes[1].plot(ratios, [yi] * len(ratios), "o", color="C0", alpha=0.8)
        if len(ratios) < len(rr):
            axes[1].text(1.005, yi - 0.3, f"{len(rr) - len(ratios)} not docked", fontsize=7, color="C3")
        q = [r for r in rob if r["variant"] == name]
        kk, n = sum(int(r["count"]) for r in q), sum(int(r["episodes"]) for r in q)
        lo, hi = wilson_interval(kk, n)
        axes[2].barh(yi, 100 * kk / n, 0.7, xerr=[[100 * (kk / n - lo)], [100 * (hi - kk / n)]], color="C0", capsize=3)
        axes[2].text(100 * hi + 1, yi, f"{100 * kk / n:.1f}%", va="center", fontsize=8,
                     bbox=dict(facecolor="white", edgecolor="none", pad=0.5, alpha=0.85), zorder=7)
        axes[3].plot([float(r["policy_std"]) for r in rr], [yi] * len(rr), "s", color="C4", alpha=0.8)
    axes[0].set(xlim=(0, 5.9), xlabel="seeds that dock for good\n(nominal, deterministic policy)", title="(a) nominal docking")
    axes[1].axvline(1.10, color="C3", ls="--", lw=1, label="target 1.10")
    axes[1].axvline(1.05, color="C2", ls=":", lw=1, label="goal 1.05")
    axes[1].axvline(1.0, color="k", lw=1, label="time-optimal bound")
    axes[1].set(xlim=(0.98, 1.3), xlabel="recovery time / time-optimal bound\n(one dot per docked seed)", title="(b) recovery")
    axes[1].legend(fontsize=7, loc="lower right")
    possible = float(next(r for r in read(dock / "robustness.csv") if r["scenario"] == "compound")["docking_possible"])
    axes[2].axvline(100 * possible, color="k", ls="--", lw=1, label=f"physically possible {100 * possible:.1f}%")
    axes[2].axvline(85, color="C3", ls=":", lw=1, label="target 85%")
    axes[2].set(xlim=(0, 112), xlabel="docked on held-out compound draws [%]\n(seeds pooled, Wilson 95%)", title="(c) compound +-10%")
    axes[2].legend(fontsize=7, loc="upper right")
    axes[3].set(xlabel="policy std at the end\n(normalised action; one square per seed)", title="(d) exploration left")
    axes[0].set_yticks(y, [f"{i}. {n}" for i, n in enumerate(rungs)], fontsize=9)
    for ax in axes:
        ax.grid(alpha=0.3, axis="x")
    fig.suptitle("The docking ladder: from Table 4 (top) to experiment=docking (bottom), one change per rung added to those above (seeds: n in (a))")
    save(fig, out / "fig_ladder.png")

    # learning curves: the docking variant against the paper's configuration at the same budget
    C = curves(read(dock / "learning_curves.csv"), key="variant")
    S = defaultdict(dict)
    for r in read(dock / "learning_curves.csv"):
        S[(r["variant"], int(r["seed"]))][int(r["episodes"])] = (float(r["success_rate"]), float(r["policy_std"]))
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    for name, color in ((rungs[0], "0.5"), (DOCKING_RUNG, "C3")):
        band(axes[0], C[name], f"{name} (batches of {batch_size(C[name])})", color=color)
        seeds = sorted(s for (v, s) in S if v == name)
        eps = sorted(S[(name, seeds[0])])
        for j, ax in ((0, axes[1]), (1, axes[2])):
            vals = np.array([[S[(name, s)][e][j] for e in eps] for s in seeds])
            ax.plot(eps, vals.mean(0), color=color, label=f"{name} (mean of {len(seeds)} seeds)")
            ax.fill_between(eps, vals.min(0), vals.max(0), color=color, alpha=0.2)
    axes[0].set(ylabel="episodic return\n(each its own reward: not comparable)", title="docking variant (experiment=docking) against Table 4, same budget")
    axes[1].set(ylabel="training success rate\n(band: min-max over seeds)")
    axes[2].set(ylabel="policy std", xlabel="training episodes")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    save(fig, out / "fig_docking_learning.png")


#: the fair robustness figures: group -> (label, colour)
FAIR = {"paper": ("WSR-E-PPO, paper's settings", "C0"), "docking": ("docking variant", "C3"), "safe_docking": ("safe docking (PPO-Lagrangian)", "C2"),
        "safe_docking_round3": ("safe docking of rounds 3-8", "C8"), "safe_sensors": ("safe docking, trained with sensors", "C4"), "kedt_pid": ("KEDT+PID, nominal tuning", "0.55"),
        "kedt_pid_robust": ("KEDT+PID, robust tuning", "0.3"), "kedt_pid_robust_feasible": ("KEDT+PID, robust on feasible plants", "C7"),
        "envelope_tracking": ("envelope tracking, nominal tuning", "C1"), "envelope_tracking_robust": ("envelope tracking, robust tuning", "C5"),
        "envelope_tracking_robust_feasible": ("envelope tracking, robust on feasible plants", "C9"),
        "envelope_tracking_load_cell": ("load-cell tracker, nominal tuning", "C6"),
        "envelope_tracking_load_cell_robust_feasible": ("load-cell tracker, robust on feasible plants", "k"),
        # held to issue 19's nominal targets for the learned controller (conf/tune.yaml, nominal_limits; the searches
        # with no admissible trial give no controller, so no entry)
        "envelope_tracking_load_cell_robust_feasible_cap105": ("load-cell tracker, robust, nominal <= 1.05 x bound", "olive"),
        "envelope_tracking_load_cell_robust_feasible_cap102": ("load-cell tracker, robust, nominal <= 1.02 x bound", "tan"),
        "kedt_pid_robust_feasible_matched": ("KEDT+PID, robust, matched to safe docking", "maroon"),
        # the trackers with their command shaped (hold and slew), held to the same limits (2026-12-24)
        "envelope_tracking_robust_feasible_matched_smooth": ("envelope tracking, shaped, matched to safe docking", "teal"),
        "envelope_tracking_load_cell_robust_feasible_matched_smooth": ("load-cell tracker, shaped, matched to safe docking", "slateblue")}


def fair_robustness_figures(rob: Path, out: Path) -> None:
    """Fig 16 and its sensor counterpart from docs/results/robustness/robustness.csv
    (experiments/robustness.py): every controller on the same 1000 held-out draws per scenario, the
    classical controllers in both tunings, docked (light) and docked inside the envelope (dark),
    both ceilings."""
    rows = read(rob / "robustness.csv")
    scen_all = list(dict.fromkeys(r["scenario"] for r in rows))

    def row(scen, group, measure):
        rr = [r for r in rows if r["scenario"] == scen and r["group"] == group and r["measure"] == measure]
        pooled = [r for r in rr if r["member"] == "pooled"]
        return (pooled or rr)[0] if rr else None

    def panel(ax, scen, groups):
        y = np.arange(len(groups))[::-1]
        for yi, g in zip(y, groups):
            color = FAIR.get(g, (g, "C7"))[1]
            for j, (measure, alpha) in enumerate((("docked", 0.4), ("docked_in_envelope", 1.0))):
                r = row(scen, g, measure)
                v, lo, hi = (100 * float(r[k]) for k in ("rate", "wilson_lo", "wilson_hi"))
                ax.barh(yi + (0.2 if j == 0 else -0.2), v, 0.38, color=color, alpha=alpha, xerr=[[v - lo], [hi - v]], capsize=2)
                ax.text(min(hi + 1.5, 103), yi + (0.2 if j == 0 else -0.2), f"{v:.1f}%", va="center", fontsize=6.5,
                        bbox=dict(facecolor="white", edgecolor="none", pad=0.3, alpha=0.85), zorder=7)
        r0 = row(scen, groups[0], "docked")
        pos, free = 100 * float(r0["docking_possible"]), 100 * float(r0["docking_possible_free"])
        ax.axvline(pos, color="k", ls="--", lw=1.1)
        ax.axvline(free, color="0.45", ls="-.", lw=1.1)
        if scen in PAPER["robustness"]:
            ax.plot([100 * PAPER["robustness"][scen]], [y[0] + 0.6], **PAPER_STYLE)
        seeds = {g: sum(1 for r in rows if r["scenario"] == scen and r["group"] == g and r["measure"] == "docked" and r["member"] != "pooled") for g in groups}
        ax.set_yticks(y, [FAIR.get(g, (g,))[0] + (f" ({seeds[g]} seeds)" if seeds[g] > 1 else "") for g in groups], fontsize=7.5)
        ax.set(xlim=(0, 118), ylim=(y[-1] - 0.7, y[0] + 1.1))
        ax.set_title(f"{scen}: possible {pos:.1f}% inside the envelope, {free:.1f}% under actuator limits", fontsize=8.5)
        ax.grid(alpha=0.3, axis="x")

    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(color="0.3", alpha=0.4, label="docked"), Patch(color="0.3", label="docked inside the velocity envelope"),
               Line2D([], [], color="k", ls="--", label="docking possible inside the envelope (time-optimal bound <= 200 s)"),
               Line2D([], [], color="0.45", ls="-.", label="possible under the actuator limits alone"),
               Line2D([], [], **PAPER_STYLE, label="the paper's WSR-E-PPO (its success rate)")]
    groups = [g for g in FAIR if any(r["group"] == g for r in rows)] + sorted({r["group"] for r in rows} - set(FAIR))
    n = int(next(r for r in rows if r["member"] != "pooled")["episodes"])
    for name, scens, shape, title in (
            ("fig16_robustness.png", [s for s in ("initial_position", "initial_velocity", "compound", "compound_tied") if s in scen_all], (2, 2),
             "Fig 16, fair: every controller on the same {n} held-out draws per scenario, 200 s; classical controllers in both tunings"),
            ("fig_sensors.png", [s for s in ("sensor_noise", "sensor_latency", "command_delay", "sensor_drift", "sensors", "field") if s in scen_all], (2, 3),
             "Sensors and valve (conf/scenario/): every controller on the same {n} held-out draws per scenario, 200 s")):
        if not scens:
            continue
        fig, axes = plt.subplots(*shape, figsize=(6.4 * shape[1], 4.9 * shape[0] + 0.9), sharey=True, squeeze=False)
        for ax, scen in zip(axes.flat, scens):
            panel(ax, scen, groups)
        for ax in list(axes.flat)[len(scens):]:
            ax.axis("off")
        fig.suptitle(title.format(n=n), fontsize=11)
        fig.supxlabel("share of the held-out draws [%] (Wilson 95% per distinct draw; learned: seeds pooled); docked = in the box from the recovery time on, at rest at 200 s", fontsize=9)
        fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, bbox_to_anchor=(0.5, 0.03), framealpha=0.95)
        fig.tight_layout(rect=(0, 0.09, 1, 1))
        fig.savefig(out / name, dpi=110)  # not save(): its tight_layout would drop the legend's margin
        plt.close(fig)
        print(f"wrote {out / name}")


def robust_bars(ax, rob: list[dict], scen: str, legend: bool = True) -> tuple[float, float]:
    """The held-out draws of one scenario (robustness.csv rows of experiments/ladder.py): each
    variant's (seeds pooled) or controller's share docked and docked inside the envelope, with
    Wilson 95% intervals per distinct draw, beside both ceilings (returned: the shares possible
    inside the envelope and under the actuator limits alone)."""
    held = [r for r in rob if r.get("draws", "heldout") == "heldout" and r["scenario"] == scen]
    names = list(dict.fromkeys(r["variant"] for r in held))
    yy = np.arange(len(names))[::-1]
    for yi, name in zip(yy, names):
        for j, (measure, color) in enumerate((("docked", "C0"), ("docked_in_envelope", "C2"))):
            q = [r for r in held if r["variant"] == name and r["measure"] == measure]
            k, n, d = sum(int(r["count"]) for r in q), sum(int(r["episodes"]) for r in q), int(q[0]["episodes"])
            lo, hi = pooled_wilson_interval(k, n, d)
            ax.barh(yi + (0.18 if j == 0 else -0.18), 100 * k / n, 0.34, color=color, xerr=[[100 * (k / n - lo)], [100 * (hi - k / n)]], capsize=2,
                    label=("docked" if j == 0 else "docked inside the envelope") if yi == yy[0] else None)
    pos, free_pos = float(held[0]["docking_possible"]), float(held[0]["docking_possible_free"])
    ax.axvline(100 * pos, color="k", ls="--", lw=1, label=f"possible inside the envelope {100 * pos:.1f}%")
    ax.axvline(100 * free_pos, color="0.5", ls="-.", lw=1, label=f"possible under actuator limits {100 * free_pos:.1f}%")
    ax.set_yticks(yy, names, fontsize=8)
    ax.set(xlim=(0, 135), ylim=(-0.6, len(names) + (1.6 if legend else 0.2)),
           xlabel=f"held-out {scen} draws [%]\n(rungs: seeds pooled; Wilson 95% per distinct draw)")
    if legend:
        ax.legend(fontsize=7, loc="upper center", ncol=2, framealpha=0.95)
    ax.grid(alpha=0.3, axis="x")
    return pos, free_pos


def round_figure(safe: Path, out: Path, name: str, probes: bool = False) -> None:
    """A later round of the safe-docking ladder (conf/ladder_safe_round3.yaml to _round15.yaml): its rungs
    (and, with ``probes``, its probes, seed 0) and the classical controllers on the round's own
    held-out draws, every scenario."""
    rob, rows = read(safe / "robustness.csv"), read(safe / "variants.csv")
    probe_names = list(dict.fromkeys(r["variant"] for r in rows if r["kind"] == "probe"))
    rob = [r for r in rob if probes or r["variant"] not in probe_names]
    scens = list(dict.fromkeys(r["scenario"] for r in rob if r.get("draws", "heldout") == "heldout"))
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig, axes = plt.subplots(1, len(scens), figsize=(5.2 * len(scens), 5.6), sharey=True, squeeze=False)
    for ax, scen in zip(axes[0], scens):
        pos, free = robust_bars(ax, rob, scen, legend=False)
        if scen in PAPER["robustness"]:  # the paper's WSR-E-PPO, its success rate (Fig 16), above the top bar
            ax.plot([100 * PAPER["robustness"][scen]], [ax.get_ylim()[1] - 0.45], **PAPER_STYLE)
        ax.set_title(f"{scen}\npossible {100 * pos:.1f}% inside the envelope,\n{100 * free:.1f}% under the actuator limits alone", fontsize=9)
    n = int(next(r for r in rob if r.get("draws", "heldout") == "heldout")["episodes"])
    rungs = list(dict.fromkeys(r["variant"] for r in rows if r["kind"] == "rung"))
    handles = [Patch(color="C0", label="docked"), Patch(color="C2", label="docked inside the velocity envelope"),
               Line2D([], [], color="k", ls="--", label="docking possible inside the envelope"),
               Line2D([], [], color="0.5", ls="-.", label="possible under the actuator limits alone"),
               Line2D([], [], **PAPER_STYLE, label="the paper's WSR-E-PPO (its success rate)")]
    which = pooled_seeds(int(r["seed"]) for r in rows if r["kind"] == "probe")  # a probe's bars pool its seeds
    what = f"the rung{'s' if len(rungs) > 1 else ''} {', '.join(rungs)} (5 seeds each)" + (f", the probes {', '.join(probe_names)} ({which})" if probes else "")
    title = f"Safe docking, {safe.name}: {what} and the classical controllers on the round's own {n} held-out draws per scenario, 200 s"
    fig.suptitle(textwrap.fill(title, 270), fontsize=11 if not probes else 9.5)  # ~270 characters fit the width at 9.5 pt
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8.5, bbox_to_anchor=(0.5, 0.01), framealpha=0.95)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(out / name, dpi=110)  # not save(): its tight_layout would drop the legend's margin
    plt.close(fig)
    print(f"wrote {out / name}")


def validation_runs(safe: Path) -> tuple[dict, dict]:
    """Every distinct learned run in the rounds' validation.csv under ``safe``: ({key: its row in the latest round
    listing it}, {key: the rounds listing it}). A run is known by its numbers (seed, nominal recovery, policy std,
    the four validation shares), not its name: a probe's seeds copied into a rung, a rung exported as a committed
    policy, a committed rung listed by every round are one run."""
    runs, rounds = {}, defaultdict(set)
    for f in sorted(safe.glob("round*/validation.csv"), key=lambda f: int(f.parent.name.removeprefix("round"))):
        k = int(f.parent.name.removeprefix("round"))
        for r in read(f):  # the latest round's row (and name) of each run
            key = (r["seed"], r["recovery_over_bound"], round(float(r["policy_std"]), 5),
                   *(r[f"val_{s}_docked_in_envelope"] for s in ("initial_position", "initial_velocity", "compound", "compound_tied")))
            runs[key] = r
            rounds[key].add(k)
    return runs, rounds


def tradeoff_figure(safe: Path, out: Path) -> None:
    """Every learned run of the safe-docking rounds on the validation draws (seed 4242, 200 per scenario, the
    same in every round since the third): nominal recovery / in-envelope bound against the compound draws docked
    inside the envelope, beside issue 19's target; each run once (``validation_runs``)."""
    from wsr_ppo.analysis.compare import ENVELOPE_SHARE, ENVELOPE_TOL

    runs, rounds = validation_runs(safe)
    inside = {k: r for k, r in runs.items() if r["docked"] == "True" and float(r["envelope_time_share"]) <= ENVELOPE_SHARE
              and float(r["envelope_excess_mps"]) <= ENVELOPE_TOL}
    ceiling = {float(r["val_compound_docking_possible"]) for r in runs.values()}
    assert len(ceiling) == 1, f"the rounds' validation draws differ: compound ceilings {sorted(ceiling)}"
    ceiling = 100 * ceiling.pop()
    last = max(max(v) for v in rounds.values())
    groups = {"every other run (rounds 3-29)": dict(color="0.55", marker="o", ms=4, alpha=0.6),
              "experiment=safe_docking_curve (policies/safe_curve_seed0-4)": dict(color="C2", marker="D", ms=7),
              "experiment=safe_docking (policies/safe_docking_seed0-4)": dict(color="C0", marker="s", ms=6)}
    def group(key, r):  # the committed rungs as the last round names them (policies/safe_docking_seed* were re-exported in round 9)
        if r["variant"] in ("safe_docking_curve", "safe_docking") and last in rounds[key]:
            return next(g for g in groups if f"experiment={r['variant']} " in g)
        if min(rounds[key]) >= 30:
            return f"round {min(rounds[key])}: {r['variant']}"
        return "every other run (rounds 3-29)"

    def smooth(r):  # issue 19's force-quality target: no rougher than experiment=docking
        return float(r["force_tv_N"]) <= FORCE_TV_N and float(r["force_max_step_N"]) <= FORCE_STEP_N
    late = sorted({group(k, r) for k, r in inside.items()} - set(groups))
    for i, g in enumerate(late):
        groups[g] = dict(color=f"C{[1, 3, 4, 5, 6, 8, 9][i % 7]}", marker="^v<>Ph*"[i % 7], ms=7)
    fig, ax = plt.subplots(figsize=(14, 6))
    ax.axhline(ceiling, color="k", ls="--", lw=1)
    ax.text(1.055, ceiling + 0.5, f"ceiling: docking possible inside the envelope ({ceiling:.1f}%)", fontsize=8)
    ax.fill_between([1.0, 1.05], ceiling - 2, 100, color="C2", alpha=0.12, lw=0,
                    label="issue 19's target: <= 1.05 x the bound, within 2 points of the ceiling")
    for g, style in groups.items():
        for ok in (True, False):  # hollow: rougher than the force-quality target
            pts = [(float(r["recovery_over_bound"]), 100 * float(r["val_compound_docked_in_envelope"]))
                   for k, r in inside.items() if group(k, r) == g and smooth(r) == ok]
            if pts:
                xs, ys = zip(*pts)
                face = {} if ok else dict(mfc="none", mew=1.3)
                ax.plot(xs, ys, ls="none", label=f"{g} ({len(pts)}{'' if ok else ', rougher'})", **style, **face)
    bound = {round(float(r["bound_s"]), 6) for r in runs.values()}  # s: the nominal in-envelope bound
    assert len(bound) == 1, f"the rounds' nominal plants differ: bounds {sorted(bound)} s"
    bound = bound.pop()
    ax.plot([PAPER["recovery_s"] / bound], [100 * PAPER["robustness"]["compound"]], **PAPER_STYLE,
            label=f"the paper's WSR-E-PPO: its {PAPER['recovery_s']:g} s, its compound success rate")
    cut = 1.35  # x, the axis' end: the slowest runs are counted, not drawn
    far = sum(float(r["recovery_over_bound"]) > cut for r in inside.values())
    ax.set_xlim(1.0, cut)
    low = sum(100 * float(r["val_compound_docked_in_envelope"]) < 35 for r in inside.values())
    ax.set_ylim(35, 100)
    ax.set_xlabel("nominal recovery time / in-envelope time-optimal bound (deterministic policy, 200 s)")
    ax.set_ylabel("compound +-10% validation draws docked inside the envelope [%]")
    n_out = len(runs) - len(inside)
    ax.set_title(textwrap.fill(f"Every learned run of the safe-docking rounds 3-{last} on the validation draws (seed 4242, 200 per scenario): "
                               f"{len(inside)} dock on the nominal plant inside the envelope and are drawn ({far} slower than {cut} x "
                               f"and {low} under 35% off the axes); {n_out} do not (not drawn). Hollow: rougher than issue 19's force quality "
                               f"(force TV > {FORCE_TV_N:g} N or a step > {FORCE_STEP_N:g} N). The paper's star: its success, not docking inside the envelope at 200 s", 110), fontsize=9.5)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.95)  # beside the axes: no run hidden
    save(fig, out / "fig_safe_docking_tradeoff.png")


def safe_ladder_figure(safe: Path, out: Path, p) -> None:
    """The safe-docking ladder (conf/ladder_safe.yaml): what the constraint costs in recovery time
    and buys in envelope share, and the held-out compound draws beside the classical controllers
    and both ceilings."""
    rows = [r for r in read(safe / "variants.csv") if r["kind"] == "rung"]
    rob = read(safe / "robustness.csv")
    rungs = list(dict.fromkeys(r["variant"] for r in rows))
    fig, axes = plt.subplots(1, 4, figsize=(20, 6.2), gridspec_kw={"width_ratios": [1.1, 1.0, 1.1, 1.0]})
    y = np.arange(len(rungs))[::-1]
    for yi, name in zip(y, rungs):
        rr = [r for r in rows if r["variant"] == name]
        ratios = [float(r["recovery_over_bound"]) for r in rr if r["docked"] == "True"]
        axes[0].plot(ratios, [yi] * len(ratios), "o", color="C0", alpha=0.8)
        axes[0].text(1.295, yi + 0.15, f"{len(ratios)}/{len(rr)} docked", fontsize=8, ha="right")
        share = [100 * float(r["envelope_time_share"]) for r in rr]
        axes[1].plot(share, [yi] * len(share), "s", color="C3", alpha=0.8)
    axes[0].axvline(1.0, color="k", lw=1, label="time-optimal bound inside the envelope")
    axes[0].axvline(1.05, color="C3", ls="--", lw=1, label="target 1.05")
    axes[0].axvline(1.02, color="C2", ls=":", lw=1, label="goal 1.02")
    free = float(rows[0]["bound_free_s"]) / float(rows[0]["bound_s"])
    axes[0].axvline(free, color="0.5", ls="-.", lw=1, label=f"bound without the envelope ({free:.3f})")
    paper = PAPER["recovery_s"] / float(rows[0]["bound_s"])
    axes[0].plot([paper], [len(rungs) - 0.55], **PAPER_STYLE, label=f"paper's WSR-E-PPO: {PAPER['recovery_s']:.0f} s ({paper:.3f})")
    axes[0].set(xlim=(0.9, 1.30), xlabel="recovery / in-envelope bound\n(nominal, 200 s; one dot per docked seed)", title="(a) recovery time")
    axes[1].axvline(0.5, color="C3", ls="--", lw=1, label="target: at most 0.5% of the steps")
    axes[1].set(xlim=(-0.3, 6.5), xlabel="steps above the velocity envelope [% of 2000]\n(nominal; one square per seed)", title="(b) the envelope")
    for ax in axes[:2]:
        ax.set_yticks(y, [f"{i}. {n}" for i, n in enumerate(rungs)], fontsize=9)
        ax.set_ylim(-0.6, len(rungs) + 1.2)  # room for the legend above the top rung
        ax.grid(alpha=0.3, axis="x")
        ax.legend(fontsize=7, loc="upper center", ncol=2, framealpha=0.95)
    # (c) held-out compound draws: docked, and docked inside the envelope, rungs and classical controllers
    probes = {r["variant"] for r in read(safe / "variants.csv") if r["kind"] == "probe"}
    robust_bars(axes[2], [r for r in rob if r["variant"] not in probes], "compound")
    axes[2].set(title="(c) robustness, 200 s (classical: nominal and robust tuning)")
    # (d) speed against position, seed 0 of each rung, beside the envelope
    T = columns(safe / "trajectories.csv")
    for name in rungs:
        if f"{name}.x" in T:
            axes[3].plot(T[f"{name}.x"], -1000 * T[f"{name}.v"], lw=1.2, label=name)
    xs = np.linspace(0.0, 2.5, 400)
    axes[3].plot(xs, 1000 * velocity_limit(xs, p.reward), "k--", lw=1, label="velocity envelope")
    axes[3].set(xlim=(2.55, -0.05), ylim=(0, 62), xlabel="position x [m] (dock at 0)", ylabel="approach speed -v [mm/s]", title="(d) nominal approach, seed 0")
    axes[3].legend(fontsize=7, loc="lower center", framealpha=0.9)
    axes[3].grid(alpha=0.3)
    branches = rungs[rungs.index("envelope_constraint") + 1:] if "envelope_constraint" in rungs else []
    fig.suptitle("Safe docking (conf/ladder_safe.yaml): experiment=docking (top) to the envelope as a constraint"
                 + (f", then its branches ({', '.join(branches)})" if branches else "") + "; 5 seeds each, evaluated to 200 s")
    save(fig, out / "fig_safe_docking.png")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, default=ROOT / "docs" / "results")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    a = ap.parse_args()
    for need in ("reproduce/learning_curves.csv", "reproduce/trajectories.csv", "reproduce/robustness.csv", "compare/trajectories.csv"):
        if not (a.results / need).is_file():
            print(f"error: --results: {a.results / need} does not exist (experiments/reproduce.py and compare.py write it)", file=sys.stderr)
            sys.exit(2)
    main(a.results, a.out)
