"""Our PPO against Stable-Baselines3's PPO on standard Gymnasium tasks (make validate), with the
statistics to say whether they are the same (issue 23).

    python experiments/validate.py                     # conf/validate.yaml: every task, both algorithms, each task's seeds
    python experiments/validate.py tasks=[pendulum]    # one task
    python experiments/validate.py stage=collect       # tables and figures from the committed runs only
    python experiments/validate.py stage=timing        # each side alone, one run after another: steps/s -> timing.csv

Each task's hyperparameters (conf/validate.yaml) are mapped onto our trainer
(``experiments/train.py experiment=gym ...``, one run directory per seed) and onto
``stable_baselines3.PPO`` with the same budget, networks, initialisation, normalisation and
evaluation (``eval_episodes`` deterministic episodes, seeds eval_seed + k, statistics frozen).
Seeds are paired: seed k fixes the first reset of environment i to k + i on both sides
(``env.reset_seed``; SB3's make_vec_env(seed=k)). The trainings not yet committed are one Hydra
multirun of this script (job=<task>/<algo>_seed<k>,...) through the launcher named on the command
line, task by task, seed pair by seed pair; each finished run's small results go to
out_dir/runs/<task>/<algo>_seed<k>/ (summary.json, curve.csv) as it ends. Writes to out_dir:
  runs.csv          every committed run: final deterministic return, AUC, steps, wall-clock, versions
  table.md          per task and side: mean [95% t], IQM [95% stratified bootstrap] (rliable), seeds, published value
  equivalence.md    per task: paired TOST (statsmodels) of the final return and the AUC at the margin fixed in conf/
  aggregate.md      rliable over the tasks: IQM of normalised scores, P(ours > SB3), with bootstrap intervals
  learning_curves.csv, fig_validation.png (mean and 95% band per checkpoint), fig_profiles.png (performance profiles)
"""

from __future__ import annotations

import csv
import json
import logging
import math
import time
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from envs import ConfigError
from wsr_ppo.run.cli import clean_errors, require_int
from wsr_ppo.run.jobs import check, compose_training, train_with
from wsr_ppo.run.sweep import launch
from wsr_ppo.analysis.stats import t_interval, tost_paired

ROOT = Path(__file__).resolve().parent.parent

ALGOS = ("ours", "sb3")
TASK_KEYS = ("id", "seeds", "tost", "ortho_init", "total_steps", "num_envs", "num_steps", "minibatch_size", "update_epochs", "gamma",
             "gae_lambda", "lr", "anneal_lr", "clip_coef", "clip_value", "ent_coef", "vf_coef", "max_grad_norm", "normalize",
             "log_std_init", "hidden", "published")
LABEL = {"ours": "ours", "sb3": "Stable-Baselines3"}
T_BAND_MIN = 5  # seeds from which the learning curves' band is the 95% t-interval of the mean (below: min-max)


def _half_range(env_id: str) -> np.ndarray:
    import gymnasium as gym

    env = gym.make(env_id)
    try:
        return 0.5 * (env.action_space.high - env.action_space.low)
    finally:
        env.close()


def our_overrides(t: dict, c: dict) -> list[str]:
    """The task's settings as experiments/train.py overrides (experiment=gym: CleanRL's conventions)."""
    batch = t["num_envs"] * t["num_steps"]
    half = _half_range(t["id"])
    if not np.allclose(half, half[0]):
        raise ConfigError(f"task_settings.{t['name']}.id: {t['id']} has unequal action ranges; log_std_init cannot be matched by one number")
    # SB3 samples the action in the env's units, we (action_map affine) on [-1, 1]: the same sigma in env units
    clip = t.get("action_map", "affine") == "clip"
    log_std = t["log_std_init"] if clip else t["log_std_init"] - math.log(float(half[0]))
    return ["experiment=gym", f"env.id={t['id']}", f"env.num_envs={t['num_envs']}", f"rollout.num_steps={t['num_steps']}",
            f"total_steps={t['total_steps']}", f"env.normalize_obs={t['normalize']}", f"env.normalize_reward={t['normalize']}",
            f"algo.num_minibatches={max(1, batch // t['minibatch_size'])}", f"algo.update_epochs={t['update_epochs']}",
            f"algo.gamma={t['gamma']}", f"algo.gae_lambda={t['gae_lambda']}", f"algo.actor_lr={t['lr']}", f"algo.critic_lr={t['lr']}",
            f"algo.anneal_lr={t['anneal_lr']}", f"algo.clip_coef={t['clip_coef']}",
            f"algo.clip_value={'null' if t['clip_value'] is None else t['clip_value']}", f"algo.ent_coef={t['ent_coef']}",
            f"algo.vf_coef={t['vf_coef']}", f"algo.max_grad_norm={t['max_grad_norm']}", f"algo.log_std_init={log_std!r}",
            "algo.value_clip=clipped_prediction",  # SB3's clip_range_vf (V8): the peer here is SB3, not CleanRL
            f"algo.actor_hidden={list(t['hidden'])}", f"algo.critic_hidden={list(t['hidden'])}",
            f"algo.ortho_init={t['ortho_init']}", f"env.action_map={t.get('action_map', 'affine')}",
            f"eval.episodes={c['eval_episodes']}", f"eval.seed={c['eval_seed']}"]


def train_sb3(t: dict, c: dict, seed: int, run_dir: Path) -> dict:
    """Stable-Baselines3 PPO with the task's settings; writes episodes.csv, its diagnostics
    (approx_kl, clip_fraction, explained_variance, std, ...) to run_dir/tb/ (TensorBoard, beside
    ours), the trained model (model.zip, vecnormalize.pkl) and summary.json in the layout of our runs."""
    import gymnasium as gym
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from wsr_ppo.run.provenance import versions

    torch.set_num_threads(1)
    run_dir.mkdir(parents=True, exist_ok=True)
    venv = VecMonitor(make_vec_env(t["id"], n_envs=t["num_envs"], seed=seed), str(run_dir / "monitor"))  # env i: reset seed seed + i
    if t["normalize"]:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0, clip_reward=10.0, gamma=t["gamma"])
    lr = t["lr"]
    model = PPO("MlpPolicy", venv, learning_rate=(lambda f: f * lr) if t["anneal_lr"] else lr, n_steps=t["num_steps"],
                batch_size=min(t["minibatch_size"], t["num_envs"] * t["num_steps"]), n_epochs=t["update_epochs"], gamma=t["gamma"],
                gae_lambda=t["gae_lambda"], clip_range=t["clip_coef"], clip_range_vf=t["clip_value"], ent_coef=t["ent_coef"],
                vf_coef=t["vf_coef"], max_grad_norm=t["max_grad_norm"], seed=seed, device="cpu", verbose=0, tensorboard_log=str(run_dir / "tb"),
                policy_kwargs={"log_std_init": t["log_std_init"], "net_arch": {"pi": list(t["hidden"]), "vf": list(t["hidden"])},
                               "activation_fn": torch.nn.Tanh, "ortho_init": t["ortho_init"]})
    t0 = time.perf_counter()
    model.learn(total_timesteps=t["total_steps"])
    elapsed = time.perf_counter() - t0
    model.save(run_dir / "model.zip")  # the trained policy (and below its normalisation), to look at after the run
    if t["normalize"]:
        venv.save(str(run_dir / "vecnormalize.pkl"))
    with open(run_dir / "monitor.monitor.csv") as f:
        f.readline()  # the monitor's JSON header
        rows = list(csv.DictReader(f))
    steps = np.cumsum([int(r["l"]) for r in rows])  # one env: exact; several: approximate end steps
    with open(run_dir / "episodes.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("episode", "step", "return", "length"))
        w.writerows((k, int(s), float(r["r"]), int(r["l"])) for k, (s, r) in enumerate(zip(steps, rows)))
    env = gym.make(t["id"])
    returns = []
    for k in range(c["eval_episodes"]):
        obs, _ = env.reset(seed=c["eval_seed"] + k)
        ret, done = 0.0, False
        while not done:
            o = venv.normalize_obs(obs[None]) if t["normalize"] else obs[None]
            a, _ = model.predict(o, deterministic=True)
            obs, r, te, tr, _ = env.step(a[0])
            ret, done = ret + float(r), te or tr
        returns.append(ret)
    env.close()
    r = np.asarray(returns)
    summary = {"run_dir": str(run_dir), "algo": "sb3_ppo", "env_id": t["id"], "seed": seed, "env_steps": int(model.num_timesteps),
               "episodes": len(rows), "train_time_s": round(elapsed, 2),
               "eval_deterministic": {"episodes": int(r.size), "return_mean": float(r.mean()), "return_std": float(r.std()), "returns": r.tolist()},
               "versions": {**versions(), "stable-baselines3": stable_baselines3.__version__}}
    (run_dir / "summary.json.tmp").write_text(json.dumps(summary, indent=2))
    (run_dir / "summary.json.tmp").replace(run_dir / "summary.json")
    return summary


def _seeds(c: dict, t: dict) -> list[int]:
    return list(c["seeds"]) if c.get("seeds") is not None else list(t["seeds"])


def jobs(c: dict, tasks: list[dict], runs_dir: Path) -> dict[str, tuple[str, dict, int, Path]]:
    """Every training, ``<task>/<algo>_seed<k>``: (algo, task, seed, run dir), task by task in
    the order of ``tasks``, seed by seed, ours then SB3's: a stopped sweep leaves whole pairs."""
    return {f"{t['name']}/{a}_seed{s}": (a, t, s, (runs_dir / t["name"] / f"{a}_seed{s}").resolve())
            for t in tasks for s in _seeds(c, t) for a in c["algos"] if not (a == "sb3" and t.get("sb3_from"))}  # sb3_from: pairs with those


def kept(out_dir: Path, job: str) -> Path:
    """Where a finished run's small results are committed: out_dir/runs/<task>/<algo>_seed<k>/."""
    return out_dir / "runs" / job


def keep(summary: dict, t: dict, c: dict, out_dir: Path, job: str) -> None:
    """A finished run's summary and binned learning curve into out_dir/runs/<job>/ (atomically):
    what the tables are made from, so that a later session (or machine) needs no outputs/."""
    d = kept(out_dir, job)
    d.mkdir(parents=True, exist_ok=True)
    run = Path(summary["run_dir"])
    curve = _curve(run / "episodes.csv", t["total_steps"], c["curve_bins"])
    small = {k: v for k, v in summary.items() if k not in ("run_dir", "skipped")}
    tmp = d / "curve.csv.tmp"
    np.savetxt(tmp, np.column_stack([np.arange(1, c["curve_bins"] + 1) * t["total_steps"] // c["curve_bins"], curve]), delimiter=",",
               header="step,return", comments="", fmt=["%d", "%.6g"])
    tmp.replace(d / "curve.csv")
    tmp = d / "summary.json.tmp"
    tmp.write_text(json.dumps(small, indent=2))
    tmp.replace(d / "summary.json")


def train_job(c: dict, tasks: list[dict], runs_dir: Path, out_dir: Path, job: str) -> dict:
    """One job of the training multirun: ours through experiments/train.py's config (in this
    process), or Stable-Baselines3; its console in <run dir>.log; its small results committed
    (``keep``); returns its summary (the multirun report)."""
    every = jobs(c, tasks, runs_dir)
    if job not in every:
        raise ConfigError(f"job: {job!r} is not a run of this validation (e.g. {next(iter(every))!r})")
    algo, t, seed, run_dir = every[job]
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    with open(run_dir.parent / f"{run_dir.name}.log", "a") as log, redirect_stdout(log), redirect_stderr(log):
        if algo == "ours":
            summary = train_with([*our_overrides(t, c), f"seed={seed}", f"env.reset_seed={seed}", f"run_dir={run_dir}", "if_exists=skip", "progress=false"])
        elif (run_dir / "summary.json").is_file():  # SB3 has no resume: a finished run is kept, an unfinished one restarts
            summary = {**json.loads((run_dir / "summary.json").read_text()), "skipped": True}
        else:
            summary = train_sb3(t, c, seed, run_dir)
    keep(summary, t, c, out_dir, job)
    return summary


def _tasks(c: dict) -> list[dict]:
    """The tasks to run: their settings (``base: <task>``: that task's, with these on top)."""
    out = []
    for name in c["tasks"]:
        if name not in c["task_settings"]:
            raise ConfigError(f"tasks: unknown task {name!r} (known: {sorted(c['task_settings'])})")
        t = c["task_settings"][name]
        if t.get("base"):
            if t["base"] not in c["task_settings"] or c["task_settings"][t["base"]].get("base"):
                raise ConfigError(f"task_settings.{name}.base: {t['base']!r} is not a task without a base of its own")
            t = {**c["task_settings"][t["base"]], **t}
        if t.get("sb3_from") and t["sb3_from"] not in c["task_settings"]:
            raise ConfigError(f"task_settings.{name}.sb3_from: unknown task {t['sb3_from']!r}")
        missing = [k for k in TASK_KEYS if k not in t]
        if missing:
            raise ConfigError(f"task_settings.{name}.{missing[0]}: missing")
        out.append({**t, "name": name})
    return out


def _curve(episodes_csv: Path, total: int, bins: int) -> np.ndarray:
    """Mean training return of the episodes that ended in each of ``bins`` equal bins of env steps."""
    with open(episodes_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    step = np.array([int(r["step"]) for r in rows])
    ret = np.array([float(r["return"]) for r in rows])
    edges = np.linspace(0, total, bins + 1)
    idx = np.clip(np.searchsorted(edges, step, side="left") - 1, 0, bins - 1)
    return np.array([ret[idx == b].mean() if np.any(idx == b) else np.nan for b in range(bins)])


def random_score(t: dict, c: dict) -> float:
    """Mean return of uniformly random actions over the evaluation episodes (the normalisation's 0)."""
    import gymnasium as gym

    env = gym.make(t["id"])
    out = []
    for k in range(c["eval_episodes"]):
        env.reset(seed=c["eval_seed"] + k)
        env.action_space.seed(c["eval_seed"] + k)
        ret, done = 0.0, False
        while not done:
            _, r, te, tr, _ = env.step(env.action_space.sample())
            ret, done = ret + float(r), te or tr
        out.append(ret)
    env.close()
    return float(np.mean(out))


def random_scores(c: dict, tasks: list[dict], out_dir: Path) -> dict[str, float]:
    """Each task's random score, measured once and kept in out_dir/random_scores.json (committed)."""
    path = out_dir / "random_scores.json"
    have = json.loads(path.read_text()) if path.is_file() else {}
    missing = [t for t in tasks if t["name"] not in have]
    if missing:
        have.update({t["name"]: random_score(t, c) for t in missing})
        path.write_text(json.dumps(have, indent=2, sort_keys=True) + "\n")
    return have


# ----------------------------------------------------------------------------- the tables
def _read_runs(c: dict, tasks: list[dict], out_dir: Path) -> tuple[list[dict], list[dict]]:
    runs, curves = [], []
    for t in tasks:
        for seed in _seeds(c, t):
            for algo in c["algos"]:
                src = t["sb3_from"] if algo == "sb3" and t.get("sb3_from") else t["name"]  # a diagnostic's SB3 side: the runs it pairs with
                d = kept(out_dir, f"{src}/{algo}_seed{seed}")
                if not (d / "summary.json").is_file():
                    continue
                s = json.loads((d / "summary.json").read_text())
                with open(d / "curve.csv", newline="") as f:
                    cur = [(int(r["step"]), float(r["return"])) for r in csv.DictReader(f)]
                v = s.get("versions", {})
                runs.append({"task": t["name"], "env_id": t["id"], "algo": algo, "seed": seed, "env_steps": s["env_steps"], "episodes": s["episodes"],
                             "final_return": s["eval_deterministic"]["return_mean"], "final_return_std": s["eval_deterministic"]["return_std"],
                             "auc": float(np.nanmean([y for _, y in cur])),
                             "train_time_s": math.nan if "timing_note" in s else s["train_time_s"],  # a paused run: no timing
                             "versions": " ".join(f"{k}={v[k]}" for k in sorted(v) if k != "cpu")})
                curves += [{"task": t["name"], "algo": algo, "seed": seed, "step": x, "return": y} for x, y in cur]
    return runs, curves


def _mean_time(rs: list[dict]) -> str:
    """Mean wall-clock of the runs that were timed (a summary with a timing_note was paused)."""
    timed = [r["train_time_s"] for r in rs if not math.isnan(r["train_time_s"])]
    return "-" if not timed else f"{np.mean(timed):.0f} s" + (f" ({len(timed)} of {len(rs)} timed)" if len(timed) < len(rs) else "")


def _pairs(runs: list[dict], task: str, key: str) -> tuple[np.ndarray, np.ndarray, list[int]]:
    by = {(r["algo"], r["seed"]): r[key] for r in runs if r["task"] == task}
    seeds = sorted(s for a, s in by if a == "ours" and ("sb3", s) in by)
    return np.array([by["ours", s] for s in seeds]), np.array([by["sb3", s] for s in seeds]), seeds


@contextmanager
def _seeded_quiet_rliable(seed: int):
    """rliable, quiet and seeded. It logs a line per estimate (logging.info): not in the tables'
    console. Its bootstraps (rliable 1.2.0, StratifiedBootstrap.update_indices) draw their resamples
    from NumPy's *global* RNG, whatever random_state is passed, so the intervals changed from one
    collect to the next: the global RNG is seeded here and its state restored after."""
    state = np.random.get_state()
    np.random.seed(seed)
    logging.disable(logging.INFO)
    try:
        yield
    finally:
        logging.disable(logging.NOTSET)
        np.random.set_state(state)


def _iqm(scores: dict[str, np.ndarray], c: dict) -> tuple[dict, dict]:
    """rliable: IQM per algorithm of (runs, tasks) scores with stratified bootstrap 95% intervals."""
    from rliable import library as rly
    from rliable import metrics

    b = c["bootstrap"]
    with _seeded_quiet_rliable(b["seed"]):
        return rly.get_interval_estimates(scores, lambda x: np.array([metrics.aggregate_iqm(x)]), reps=b["reps"])


def _poi(ours: np.ndarray, sb3: np.ndarray, c: dict) -> tuple[float, float, float]:
    """rliable: P(ours > SB3) (of a run on a random task) with its stratified bootstrap 95% interval."""
    from rliable import library as rly
    from rliable import metrics

    b = c["bootstrap"]
    with _seeded_quiet_rliable(b["seed"]):
        pt, ci = rly.get_interval_estimates({"p": (ours, sb3)}, metrics.probability_of_improvement, reps=b["reps"])
    return float(np.ravel(pt["p"])[0]), float(np.ravel(ci["p"][0])[0]), float(np.ravel(ci["p"][1])[0])


def _num(x: float) -> str:
    """A return for the table: one decimal, three significant digits below 1 in magnitude."""
    return f"{x:.1f}" if not math.isfinite(x) or abs(x) >= 1 else f"{x:.3g}"


def collect(c: dict, tasks: list[dict], out_dir: Path) -> None:
    runs, curves = _read_runs(c, tasks, out_dir)
    if not runs:
        raise ConfigError(f"out_dir: no committed runs under {out_dir / 'runs'}; run experiments/validate.py (stage=all) first")
    out_dir.mkdir(parents=True, exist_ok=True)
    _write(out_dir / "runs.csv", runs)
    _write(out_dir / "learning_curves.csv", curves)
    done = [t for t in tasks if any(r["task"] == t["name"] for r in runs)]
    e = c["equivalence"]
    lines = ["| task | algorithm | seeds done | steps trained | final return: mean [95% t] | IQM [95% bootstrap] (rliable) | seeds (each) | AUC: mean | training time per run (its own clock, 2 at a time) | published |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    eq = [f"Paired TOST (statsmodels `ttost_paired`) of ours - SB3's, seeds paired by the env's reset seed; margin +-{e['margin']:.0%} of SB3's mean "
          f"of the measure, fixed in conf/validate.yaml before the runs; equivalent when p < {e['alpha']} (the 90% interval of the mean difference "
          "inside the margin). A verdict only with every seed pair of the task done.", "",
          "| task | measure | pairs done / planned | ours mean | SB3 mean | margin | mean difference [90% CI] | TOST p | verdict |",
          "|---|---|---|---|---|---|---|---|---|"]
    notes: list[str] = []
    for t in done:
        p = t["published"]
        note = f"{p['what']}; {p['source']}"
        if note not in notes:
            notes.append(note)
        for algo in c["algos"]:
            rs = [r for r in runs if r["task"] == t["name"] and r["algo"] == algo]
            if not rs:
                continue
            v = np.array([r["final_return"] for r in rs])
            m, lo, hi = t_interval(v) if len(v) > 1 else (v[0], math.nan, math.nan)
            if len(v) > 1:
                pt, ci = _iqm({algo: v[:, None]}, c)
                iqm = f"{_num(float(pt[algo][0]))} [{_num(float(ci[algo][0][0]))}, {_num(float(ci[algo][1][0]))}]"
            else:
                iqm = "-"
            lines.append(f"| {t.get('label', t['id'])} | {LABEL[algo]} | {len(rs)} of {len(_seeds(c, t))} | {rs[0]['env_steps']:,} | {_num(m)} [{_num(lo)}, {_num(hi)}] | "
                         f"{iqm} | {', '.join(_num(x) for x in v)} | {_num(float(np.mean([r['auc'] for r in rs])))} | "
                         f"{_mean_time(rs)} | {p['value']} +- {p['spread']} [{notes.index(note) + 1}] |")
        for key, what in (("final_return", "final return"), ("auc", "AUC")):
            x, y, seeds = _pairs(runs, t["name"], key)
            planned = len(_seeds(c, t))
            if len(seeds) < 2:
                continue
            r = tost_paired(x, y, e["margin"] * abs(float(np.mean(y))), e["alpha"])
            if not t["tost"]:
                verdict = "no test (tost: false, fixed before the runs: conf/validate.yaml)"
            elif len(seeds) < planned:
                verdict = f"partial: {len(seeds)} of {planned} pairs"
            else:
                verdict = "**equivalent**" if r["equivalent"] else "**not shown equivalent**"
            eq.append(f"| {t.get('label', t['id'])} | {what} | {len(seeds)} / {planned} | {_num(float(x.mean()))} | {_num(float(y.mean()))} | +-{_num(r['margin'])} | "
                      f"{_num(r['diff'])} [{_num(r['ci_low'])}, {_num(r['ci_high'])}] | {r['p']:.3g} | {verdict} |")
    lines += [""] + [f"- [{k + 1}] {n}" for k, n in enumerate(notes)]
    (out_dir / "table.md").write_text("\n".join(lines) + "\n")
    (out_dir / "equivalence.md").write_text("\n".join(eq) + "\n")
    # over the tasks fixed before the runs (a diagnostic re-uses its base's SB3 runs: counting it would weigh them twice)
    (out_dir / "aggregate.md").write_text(aggregate(c, [t for t in done if t["tost"] and not t.get("sb3_from")], runs, out_dir))
    figure(done, curves, out_dir / "fig_validation.png")
    print("\n".join(lines + [""] + eq))
    print(f"wrote {out_dir}/runs.csv, table.md, equivalence.md, aggregate.md, learning_curves.csv, fig_validation.png, fig_profiles.png")


def aggregate(c: dict, tasks: list[dict], runs: list[dict], out_dir: Path) -> str:
    """rliable over the tasks with a test (their seeds paired): scores normalised per task to
    (x - random) / (published - random); IQM per side with stratified bootstrap 95% intervals,
    P(ours > SB3), and the performance profiles (fig_profiles.png). Over the seeds every task has."""
    tasks = [t for t in tasks if len(_pairs(runs, t["name"], "final_return")[2]) >= 2]
    head = ["# rliable aggregate (experiments/validate.py)", ""]
    if not tasks:
        return "\n".join(head + ["No task with a test has two seed pairs yet."]) + "\n"
    common = sorted(set.intersection(*(set(_pairs(runs, t["name"], "final_return")[2]) for t in tasks)))
    lo_hi = {t["name"]: (random_scores(c, tasks, out_dir)[t["name"]], float(t["published"]["value"])) for t in tasks}
    mats = {}
    for algo in ("ours", "sb3"):
        cols = []
        for t in tasks:
            by = {r["seed"]: r["final_return"] for r in runs if r["task"] == t["name"] and r["algo"] == algo}
            lo, hi = lo_hi[t["name"]]
            cols.append([(by[s] - lo) / (hi - lo) for s in common])
        mats[algo] = np.array(cols).T  # (runs, tasks)
    pt, ci = _iqm(mats, c)
    p, plo, phi = _poi(mats["ours"], mats["sb3"], c)
    lines = head + [f"Tasks: {', '.join(t['name'] for t in tasks)}; seeds {common} (those every task has, paired); score = (return - random) / "
                    "(published - random), random = uniform actions over the evaluation episodes; stratified bootstrap "
                    f"({c['bootstrap']['reps']} resamples, seed {c['bootstrap']['seed']}), 95% intervals.", "",
                    "| task | random | published |", "|---|---|---|"]
    lines += [f"| {n} | {_num(lo)} | {_num(hi)} |" for n, (lo, hi) in lo_hi.items()]
    lines += ["", "| measure | ours | Stable-Baselines3 |", "|---|---|---|",
              f"| IQM of normalised final return | {pt['ours'][0]:.3f} [{ci['ours'][0][0]:.3f}, {ci['ours'][1][0]:.3f}] | "
              f"{pt['sb3'][0]:.3f} [{ci['sb3'][0][0]:.3f}, {ci['sb3'][1][0]:.3f}] |",
              "", f"P(ours > SB3) = {p:.3f} [{plo:.3f}, {phi:.3f}] (0.5: neither is better)."]
    profiles(mats, out_dir / "fig_profiles.png", c["bootstrap"])
    return "\n".join(lines) + "\n"


def profiles(mats: dict[str, np.ndarray], path: Path, bootstrap: dict) -> None:
    """rliable performance profiles: the share of runs above each normalised score, 95% bands."""
    from rliable import library as rly

    from wsr_ppo.analysis.plots import _pyplot

    plt = _pyplot()
    taus = np.linspace(min(m.min() for m in mats.values()) - 0.05, max(m.max() for m in mats.values()) + 0.05, 101)
    with _seeded_quiet_rliable(bootstrap["seed"]):
        dist, cis = rly.create_performance_profile(mats, taus, reps=bootstrap["reps"])
    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    for algo, color in (("ours", "C0"), ("sb3", "C1")):
        ax.plot(taus, dist[algo], color=color, lw=2, label=LABEL[algo])
        ax.fill_between(taus, cis[algo][0], cis[algo][1], color=color, alpha=0.2)
    ax.set_xlabel("normalised score tau: (return - random) / (published - random)")
    ax.set_ylabel("fraction of runs with score > tau")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("Performance profiles (rliable), 95% bootstrap bands", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _write(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def figure(tasks: list[dict], curves: list[dict], path: Path) -> None:
    from wsr_ppo.analysis.plots import _pyplot

    plt = _pyplot()
    cols = min(2, len(tasks))
    rows_ = -(-len(tasks) // cols)
    fig, axes = plt.subplots(rows_, cols, figsize=(5.2 * cols, 3.8 * rows_), squeeze=False)
    for ax in axes.flat[len(tasks):]:
        ax.set_visible(False)
    for ax, t in zip(axes.flat, tasks):
        for algo, color in (("ours", "C0"), ("sb3", "C1")):
            rows = [r for r in curves if r["task"] == t["name"] and r["algo"] == algo]
            if not rows:
                continue
            steps = sorted({r["step"] for r in rows})
            y = [np.array([r["return"] for r in rows if r["step"] == s]) for s in steps]  # per checkpoint, over seeds
            n = len(y[0])
            if n >= T_BAND_MIN:  # the 95% t-interval of the mean; with fewer seeds (t of 1-3 degrees of freedom: 3-13 x the spread) the range
                band = [t_interval(v[np.isfinite(v)]) if np.isfinite(v).sum() > 1 else (np.nanmean(v), math.nan, math.nan) for v in y]
                what = "95% t band"
            else:
                band = [(np.nanmean(v), np.nanmin(v), np.nanmax(v)) if np.isfinite(v).any() else (math.nan,) * 3 for v in y]
                what = "band: min-max"
            mean, lo, hi = (np.array(z) for z in zip(*band))
            ax.plot(steps, mean, color=color, lw=2, label=f"{LABEL[algo]} (mean of {n} seed{'s' if n != 1 else ''}, {what})")
            ax.fill_between(steps, lo, hi, color=color, alpha=0.2)
        p = t["published"]
        ax.axhline(p["value"], color="k", ls="--", lw=1, label=f"published {p['value']:g}")
        ax.set_title(t.get("label", t["id"]), fontsize=10)
        ax.xaxis.set_major_formatter(lambda x, _: f"{x / 1000:g}k")
        ax.set_xlabel("env step")
        ax.set_ylabel("training episodic return")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(f"PPO validation: training return, mean over the seeds done per checkpoint (95% t band from {T_BAND_MIN} seeds, else min-max); "
                 "published value dashed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def timing(c: dict, tasks: list[dict], out_dir: Path) -> None:
    """stage=timing: each side alone, one training after another in this process, for
    ``timing_steps`` env steps of each task (seed 0, one evaluation episode): the wall-clock of
    the whole training call on both sides (start-up and evaluation included, the same boundary),
    beside each library's own training time. -> out_dir/timing.csv"""
    import tempfile

    rows = []
    for t in tasks:
        tt = {**t, "total_steps": int(c["timing_steps"])}
        for algo in c["algos"]:
            with tempfile.TemporaryDirectory() as d:
                run = Path(d) / "run"
                t0 = time.perf_counter()
                if algo == "ours":
                    s = train_with([*our_overrides(tt, {**c, "eval_episodes": 1}), "seed=0", "env.reset_seed=0", f"run_dir={run}", "progress=false"])
                else:
                    s = train_sb3(tt, {**c, "eval_episodes": 1}, 0, run)
                wall = time.perf_counter() - t0
            rows.append({"task": t["name"], "env_id": t["id"], "algo": algo, "env_steps": s["env_steps"], "wall_clock_s": round(wall, 2),
                         "steps_per_s": round(s["env_steps"] / wall, 1), "own_train_time_s": s["train_time_s"]})
            print(f"{t['name']} {algo}: {s['env_steps']} steps in {wall:.1f} s ({s['env_steps'] / wall:.0f} steps/s) alone", flush=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    _write(out_dir / "timing.csv", rows)
    print(f"wrote {out_dir}/timing.csv")


@hydra.main(version_base="1.3", config_path="../conf", config_name="validate")
@clean_errors
def main(cfg: DictConfig) -> dict | None:
    c = OmegaConf.to_container(cfg, resolve=True)
    require_int(c, "eval_episodes", 1)
    require_int(c, "curve_bins", 1)
    if c["stage"] not in ("all", "collect", "timing"):
        raise ConfigError(f"stage: must be 'all', 'collect' or 'timing', got {c['stage']!r}")
    for a in c["algos"]:
        if a not in ALGOS:
            raise ConfigError(f"algos: unknown algorithm {a!r} (known: {list(ALGOS)})")
    e = c["equivalence"]
    if not (isinstance(e.get("margin"), (int, float)) and e["margin"] > 0 and isinstance(e.get("alpha"), float) and 0 < e["alpha"] < 0.5):
        raise ConfigError(f"equivalence: margin > 0 and alpha in (0, 0.5), got {e}")
    tasks = _tasks(c)
    runs_dir, out_dir = ROOT / c["runs_dir"], ROOT / c["out_dir"]
    hc = HydraConfig.get()
    if hc.mode == RunMode.MULTIRUN:  # a job of the training multirun launched below
        if not c.get("job"):
            raise ConfigError("job: a multirun of validate.py is its training: job=<task>/<algo>_seed<k>,... (launched by validate.py without -m)")
        return train_job(c, tasks, runs_dir, out_dir, c["job"])
    if c.get("job"):
        raise ConfigError("job: set by the training multirun only; validate.py trains every missing run")
    if c["stage"] == "timing":
        require_int(c, "timing_steps", 1)
        return timing(c, tasks, out_dir)
    if c["stage"] == "all":
        every = jobs(c, tasks, runs_dir)
        todo = [n for n in every if not (kept(out_dir, n) / "summary.json").is_file()]
        print(f"{len(every) - len(todo)} of {len(every)} runs already committed under {out_dir / 'runs'}; training {len(todo)}", flush=True)
        for n in todo:
            if every[n][0] == "ours":
                check(compose_training(our_overrides(every[n][1], c)))
        if todo:
            launch(Path(__file__).resolve(), hc, "job", todo)
    collect(c, tasks, out_dir)


if __name__ == "__main__":
    main()
