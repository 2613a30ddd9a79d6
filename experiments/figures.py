"""Every figure of the paper's results section from the stored results, no training, no simulation.

    python experiments/figures.py             # = make figures; reads docs/results/, writes docs/figures/

Inputs (committed): docs/results/reproduce/*.csv (experiments/reproduce.py) and
docs/results/compare/trajectories.csv (experiments/compare.py). Outputs: docs/figures/fig*.png.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from wsr_ppo.stats import wilson_interval  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
LABEL = {"wsr_e_ppo": "WSR-E-PPO", "no_pbrs": "w/o PBRS", "no_entropy": "w/o entropy", "vanilla_ppo": "vanilla PPO",
         "sac": "SAC", "dr_wsr_e_ppo": "WSR-E-PPO + domain rand.", "kedt_pid": "KEDT+PID", "constant_tension": "constant tension",
         "envelope_tracking": "envelope tracking + FF"}


def read(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def columns(path: Path) -> dict[str, np.ndarray]:
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    return {name: data[name] for name in data.dtype.names}


def curves(rows: list[dict]) -> dict[str, dict[int, tuple[np.ndarray, np.ndarray]]]:
    """agent -> seed -> (episodes, mean return per iteration)."""
    out: dict = defaultdict(dict)
    by = defaultdict(list)
    for r in rows:
        by[(r["agent"], int(r["seed"]))].append((int(r["episodes"]), float(r["return"])))
    for (agent, seed), pts in by.items():
        pts.sort()
        out[agent][seed] = (np.array([p[0] for p in pts]), np.array([p[1] for p in pts]))
    return out


def band(ax, agent_curves: dict, label: str, color=None):
    eps = next(iter(agent_curves.values()))[0]
    R = np.array([agent_curves[s][1] for s in sorted(agent_curves)])
    m, sd = R.mean(0), R.std(0, ddof=1) if R.shape[0] > 1 else np.zeros(R.shape[1])
    line, = ax.plot(eps, m, label=f"{label} (mean of {R.shape[0]} seeds)", color=color)
    ax.fill_between(eps, m - sd, m + sd, alpha=0.2, color=line.get_color())
    return line


def save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def main(results: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    rep = results / "reproduce"
    C = curves(read(rep / "learning_curves.csv"))
    T = columns(rep / "trajectories.csv")
    t = T["t_s"]

    # --- Fig 10: learning curve of WSR-E-PPO, seed 0
    fig, ax = plt.subplots(figsize=(8, 4))
    eps, ret = C["wsr_e_ppo"][0]
    ax.plot(eps, ret, label="WSR-E-PPO, seed 0: mean return of each batch of 30 episodes")
    ax.set(xlabel="training episodes", ylabel="episodic return", title="Fig 10: learning curve")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out / "fig10_learning_curve.png")

    # --- Figs 11-14: the trained WSR-E-PPO policy (seed 0, deterministic, nominal scenario)
    fig, axes = plt.subplots(4, 1, figsize=(8, 11), sharex=True)
    p = "wsr_e_ppo."
    axes[0].plot(t, T[p + "x"], label="x [m]")
    ax_v = axes[0].twinx()
    ax_v.plot(t, T[p + "v"], color="C1", label="v [m/s]")
    axes[0].set_ylabel("position x [m]")
    ax_v.set_ylabel("velocity v [m/s]", color="C1")
    axes[0].set_title("Fig 11: kinematics")
    axes[1].plot(t, T[p + "force_cmd"], label="command")
    axes[1].plot(t, T[p + "drive_force"], label="drive output", lw=0.8)
    axes[1].plot(t, T[p + "exit_tension"], label="exit tension", lw=0.8)
    axes[1].set(ylabel="force [N]", title="Fig 12: commanded force")
    axes[1].legend(fontsize=8)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(T[p + "drive_force"] > 1.0, T[p + "exit_tension"] / T[p + "drive_force"], np.nan)
    axes[2].plot(t, ratio)
    axes[2].set(ylabel="exit tension / drive output [-]", title="Fig 13: force transmission ratio")
    axes[3].plot(t, T[p + "valve_current"])
    axes[3].set(ylabel="valve current [A]", xlabel="time [s]", title="Fig 14: valve current")
    for ax in axes:
        ax.grid(alpha=0.3)
    save(fig, out / "fig11_14_wsr_e_ppo.png")

    # --- Fig 15: WSR-E-PPO over the seeds, mean +- 1 std
    fig, ax = plt.subplots(figsize=(8, 4))
    band(ax, C["wsr_e_ppo"], "WSR-E-PPO")
    ax.set(xlabel="training episodes", ylabel="episodic return", title="Fig 15: learning curve over seeds (+-1 std)")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out / "fig15_seeds.png")

    # --- Figs 17-19: the ablations
    for num, agent in ((17, "no_pbrs"), (18, "no_entropy"), (19, "vanilla_ppo")):
        if agent not in C:
            print(f"skipped fig {num}: no {agent} runs in the results")
            continue
        fig, axes = plt.subplots(2, 2, figsize=(11, 7))
        band(axes[0, 0], C["wsr_e_ppo"], "WSR-E-PPO", color="0.5")
        band(axes[0, 0], C[agent], LABEL[agent], color="C3")
        axes[0, 0].set(xlabel="training episodes", ylabel="episodic return", title="(a) episodic return")
        axes[0, 0].legend(fontsize=8)
        for ax, key, ylabel, title in ((axes[0, 1], "x", "x [m]", "(b) position"), (axes[1, 0], "v", "v [m/s]", "(c) velocity"),
                                       (axes[1, 1], "force_cmd", "command force [N]", "(d) control force")):
            ax.plot(t, T[f"wsr_e_ppo.{key}"], color="0.5", label="WSR-E-PPO")
            ax.plot(t, T[f"{agent}.{key}"], color="C3", label=LABEL[agent])
            ax.set(xlabel="time [s]", ylabel=ylabel, title=title + " (seed 0, deterministic)")
            ax.legend(fontsize=8)
        for ax in axes.flat:
            ax.grid(alpha=0.3)
        fig.suptitle(f"Fig {num}: {LABEL[agent]}")
        save(fig, out / f"fig{num}_{agent}.png")

    # --- Fig 20: training returns of the learned agents
    fig, ax = plt.subplots(figsize=(8, 4))
    for agent in (a for a in ("wsr_e_ppo", "vanilla_ppo", "sac") if a in C):
        band(ax, C[agent], LABEL[agent])
    ax.set(xlabel="training episodes", ylabel="episodic return", title="Fig 20: training returns (+-1 std over seeds)")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out / "fig20_returns.png")

    # --- Figs 21-23: displacement, velocity, force of every controller (docs/results/compare)
    K = columns(results / "compare" / "trajectories.csv")
    names = list(dict.fromkeys(k.rsplit(".", 1)[0] for k in K if "." in k and not k.startswith("bound.")))
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    for name in names:
        for ax, key in zip(axes, ("x", "v", "force_cmd")):
            ax.plot(K["t_s"], K[f"{name}.{key}"], label=LABEL.get(name, name), lw=1.2)
    if "bound.x" in K:
        axes[0].plot(K["t_s"], K["bound.x"], "k--", lw=1, label="time-optimal motion")
        axes[1].plot(K["t_s"], K["bound.v"], "k--", lw=1)
    for ax, ylabel, title in zip(axes, ("x [m]", "v [m/s]", "command force [N]"),
                                 ("Fig 21: displacement", "Fig 22: velocity", "Fig 23: commanded force")):
        ax.set(ylabel=ylabel, title=title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    save(fig, out / "fig21_23_comparison.png")

    # --- Fig 16 (and domain randomisation): robustness Monte Carlo
    rob = [r for r in read(rep / "robustness.csv") if r["measure"] == "success"]
    scenarios = list(dict.fromkeys(r["scenario"] for r in rob))
    groups = ["wsr_e_ppo", "dr_wsr_e_ppo", "sac", "vanilla_ppo", "kedt_pid", "envelope_tracking", "constant_tension"]

    def pooled(scen: str, group: str):
        rows = [r for r in rob if r["scenario"] == scen and (r["policy"] == group or r["policy"].startswith(group + "_seed"))]
        k, n = sum(int(r["count"]) for r in rows), sum(int(r["episodes"]) for r in rows)
        return (k / n, *wilson_interval(k, n), len(rows)) if n else None

    fig, ax = plt.subplots(figsize=(11, 5.5))
    width = 0.8 / len(groups)
    for j, group in enumerate(groups):
        vals = [pooled(s, group) for s in scenarios]
        if not any(vals):
            continue
        x = np.arange(len(scenarios)) + (j - len(groups) / 2 + 0.5) * width
        rate = np.array([v[0] if v else np.nan for v in vals])
        err = np.array([[v[0] - v[1], v[2] - v[0]] if v else [0, 0] for v in vals]).T
        seeds = max(v[3] for v in vals if v)
        ax.bar(x, 100 * rate, width, yerr=100 * err, capsize=2, label=LABEL.get(group, group) + (f" ({seeds} seeds pooled)" if seeds > 1 else ""))
    possible = [float(next(r for r in rob if r["scenario"] == s)["docking_possible"]) for s in scenarios]
    ax.scatter(np.arange(len(scenarios)), 100 * np.array(possible), marker="_", s=2000, color="k", zorder=5,
               label="docking physically possible (time-optimal bound <= 100 s)")
    ax.set_xticks(np.arange(len(scenarios)), scenarios)
    ax.set(ylabel="success rate [%] (Wilson 95%)", ylim=(0, 105), title="Fig 16: robustness Monte Carlo on held-out draws")
    ax.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.08))
    ax.grid(alpha=0.3, axis="y")
    save(fig, out / "fig16_robustness.png")

    # --- beyond the paper: domain randomisation, per seed, on the same held-out compound draws
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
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
        ax.axhline(100 * possible[scenarios.index(scen)], color="k", lw=1, ls="--", label="docking physically possible")
        ax.set(title=f"{scen}: success per training seed (Wilson 95%)", xlabel="training seed (numbers in the bars)", xticks=[])
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_ylabel("success rate [%]")
    axes[0].legend(fontsize=8)
    save(fig, out / "fig_domain_randomization.png")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", type=Path, default=ROOT / "docs" / "results")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    a = ap.parse_args()
    main(a.results, a.out)
