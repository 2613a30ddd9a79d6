"""Tuning of the classical controllers: a grid search on one scenario (the whole grid as one
batch), and a robust search by Optuna over a fixed set of scenario draws.

Grid: each candidate runs the whole episode (``episode.terminate_on_success`` off), measured as in the
comparison (wsr_ppo.analysis.evaluation.episode_metrics). Ranking (best first): docked for good by the
time limit; inside the velocity envelope (largest excess <= 0); then the shortest recovery time
(first entry into the box for good), or, for those that never dock, the smallest final distance. Used by experiments/tune.py; the chosen values are written into
conf/compare.yaml with a pointer to the search's CSV.

Robust (``robust_search``): Optuna's TPE sampler proposes parameter sets; each is run on the same
``draws`` episodes of the scenario (the learned controller's training distribution, a seed of
its own) to the comparison's horizon, and scored lexicographically: the number of draws docked
inside the velocity envelope, then the number docked, then the mean recovery / time-optimal
bound of the docked draws (``robust_score``). With ``nominal_limits`` the search is constrained by
what the learned controller must meet on the nominal plant (issue 19): each parameter set also flies
the nominal plant from the nominal start, and it is admissible only if it docks there inside the
envelope with every named metric at most its limit (the recovery / in-envelope bound, the force's
total variation, its largest step). Optuna's ``Trial.set_constraint``, which its TPE sampler reads;
the best trial is then the best admissible one.
"""

from __future__ import annotations

import itertools

import numpy as np

from envs.closed_loop import run
from envs.params import ConfigError, EnvParams
from wsr_ppo.controllers import KINDS
from wsr_ppo.analysis.evaluation import episode_metrics


def rank(success, excess, time_s, final_abs_x) -> np.ndarray:
    """Indices of the candidates, best first (see the module docstring)."""
    key = np.where(success, time_s, 1e6 + final_abs_x)
    return np.lexsort((key, excess > 0.0, ~success))


def grid_search(kind: str, grid: dict[str, list[float]], params: EnvParams, seed: int = 0) -> list[dict]:
    """Every combination of ``grid`` (name -> values) run for one episode of the scenario of
    ``params``; returns one row per combination, best first."""
    names = sorted(grid)
    combos = np.array(list(itertools.product(*(grid[k] for k in names))), dtype=float).reshape(-1, len(names))
    n = combos.shape[0]
    ctrl = KINDS[kind](params, **{k: combos[:, j] for j, k in enumerate(names)})
    params = params.replace(**{"episode.terminate_on_success": False})
    m = episode_metrics(run(params, ctrl, n, seed=seed), params)
    order = rank(m["docked"], m["envelope_excess_mps"], m["recovery_time_s"], m["final_abs_x_m"])
    keep = ("docked", "recovery_time_s", "first_entry_s", "envelope_excess_mps", "final_abs_x_m", "final_abs_v_mps",
            "peak_force_N", "force_tv_N")
    return [{**{k: float(combos[i, j]) for j, k in enumerate(names)}, **{k: m[k][i].item() for k in keep}} for i in order]


def robust_score(in_envelope: int, docked: int, mean_ratio: float, n: int) -> float:
    """Lexicographic score of one candidate on n draws (larger is better): the draws docked
    inside the envelope first, then the draws docked, then 1 / (mean recovery / bound) in
    (0, 1] (0 if none docked). in_envelope (n + 1) + docked + 1 / ratio keeps the order exact."""
    q = 1.0 / mean_ratio if docked and np.isfinite(mean_ratio) and mean_ratio > 0 else 0.0
    return in_envelope * (n + 1.0) + docked + min(q, 1.0)


def _suggest(trial, name: str, spec: list) -> float:
    """One parameter from ``[low, high]`` (uniform) or ``[low, high, log]`` (log-uniform)."""
    if not (isinstance(spec, (list, tuple)) and len(spec) in (2, 3) and all(isinstance(v, (int, float)) for v in spec[:2])
            and spec[0] < spec[1] and (len(spec) == 2 or spec[2] == "log")):
        raise ConfigError(f"{name}: expected [low, high] or [low, high, log] with low < high, got {spec!r}")
    return trial.suggest_float(name, float(spec[0]), float(spec[1]), log=len(spec) == 3)


#: what ``nominal_limits`` may bound: the comparison's nominal metrics (wsr_ppo.analysis.compare)
NOMINAL_LIMITS = ("recovery_over_bound", "force_tv_N", "force_max_step_N", "overshoot_m")


def check_nominal_limits(limits, key: str) -> dict[str, float]:
    """``limits`` (metric -> max, or None) validated; ConfigError naming ``key`` otherwise."""
    limits = limits or {}
    if not isinstance(limits, dict):
        raise ConfigError(f"{key}: a mapping of metric -> largest value allowed, got {limits!r}")
    for name, v in limits.items():
        if name not in NOMINAL_LIMITS:
            raise ConfigError(f"{key}.{name}: not a limitable nominal metric (known: {', '.join(NOMINAL_LIMITS)})")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise ConfigError(f"{key}.{name}: a positive number, got {v!r}")
    return {k: float(v) for k, v in limits.items()}


def robust_search(kind: str, space: dict, fixed: dict, start: dict | None, params: EnvParams, draws: int, seed: int,
                  trials: int, sampler_seed: int, rest_v_tol: float | None = None, nominal_limits: dict | None = None,
                  nominal: EnvParams | None = None) -> list[dict]:
    """Optuna's TPE search of ``kind``'s parameters in ``space`` (name -> [low, high(, log)]),
    with ``fixed`` (name -> value) held, over ``draws`` episodes of the scenario of ``params``
    (seeded by ``seed``; the same draws for every trial) run for the whole episode. ``start``,
    if given, is the first trial (the nominal tuning; a parameter of ``space`` it lacks is drawn).
    Returns one row per trial in trial order: the parameters, the rates, the mean recovery / bound,
    the score; deterministic for a given
    ``sampler_seed`` (trials run one after another). ``nominal_limits`` (metric of NOMINAL_LIMITS ->
    largest value): the constraint of the module docstring, flown on ``nominal`` (the nominal plant
    and start, the same horizon); each row then also has ``nominal_<metric>`` (nan where it did not
    dock there) and ``admissible``."""
    import optuna

    from wsr_ppo.analysis.compare import bounds, compare, keeps_envelope

    limits = check_nominal_limits(nominal_limits, "nominal_limits")
    if limits and nominal is None:
        raise ConfigError("nominal_limits: the nominal plant to fly them on is missing")
    bound = bounds(params, draws, seed)[0]
    nominal_solved = bounds(nominal, 1, 0) if limits else None
    rows: list[dict] = []

    def objective(trial) -> float:
        values = {**{k: _suggest(trial, k, v) for k, v in space.items()}, **fixed}
        m = episode_metrics(run(params, KINDS[kind](params, **values), draws, seed=seed), params, rest_v_tol)
        docked, inside = m["docked"], m["docked"] & keeps_envelope(m)
        ok = docked & np.isfinite(bound)
        ratio = float((m["recovery_time_s"][ok] / bound[ok]).mean()) if ok.any() else float("nan")
        score = robust_score(int(inside.sum()), int(docked.sum()), ratio, draws)
        row = {"trial": trial.number, **values, "docked_in_envelope": float(inside.mean()), "docked": float(docked.mean()),
               "recovery_over_bound": ratio, "envelope_time_share": float(m["envelope_time_share"].mean()), "score": score}
        if limits:
            nom = compare(nominal, {kind: KINDS[kind](nominal, **values)}, 1, 0, None, rest_v_tol, solved=nominal_solved, keep_runs=False)[0][0]
            inside_nominal = nom["docked_in_envelope"] == 1.0
            trial.set_constraint("nominal_docked_in_envelope", 0.0 if inside_nominal else 1.0)  # <= 0: admissible (Optuna's convention)
            for name, limit in limits.items():
                row[f"nominal_{name}"] = nom[name] if inside_nominal else float("nan")
                trial.set_constraint(name, nom[name] / limit - 1.0 if inside_nominal else 1.0)
            row["admissible"] = inside_nominal and all(row[f"nominal_{n}"] <= v for n, v in limits.items())
        rows.append(row)
        return score

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=sampler_seed, multivariate=True))
    if start:
        study.enqueue_trial({k: float(start[k]) for k in space if k in start})  # a parameter start lacks: drawn by the sampler
    study.optimize(objective, n_trials=trials)
    return rows
