"""Classical controllers, the time-optimal bound, the tuning search and the comparison harness."""

from __future__ import annotations

import csv
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from envs import ArrestingGearVectorEnv, ConfigError, load_preset
from envs.closed_loop import run
from wsr_ppo.analysis import compare
from wsr_ppo import controllers
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.kedt_pid import PID
from wsr_ppo.controllers.model import PlantModel
from wsr_ppo.controllers.tuning import grid_search, rank, robust_score, robust_search
from wsr_ppo.analysis.evaluation import episode_metrics
import forked  # tests/forked.py: an entry point in its own forked process

ROOT = Path(__file__).resolve().parent.parent
COMPARE = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "compare.yaml"))
TUNE = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "tune.yaml"))
COMPOUND = {"scenario.x0_range": 0.2, "scenario.v0_range": 0.02,
            "scenario.perturb": {k: 0.1 for k in ("friction.mu_s", "friction.mu_c", "friction.v_s", "hydro.drag_coeff",
                                                  "hydro.thrust", "uuv.mass", "drive.K_q", "geometry.half_span")}}


def _free_run(p):
    return p.replace(**{"episode.terminate_on_success": False})


# ----------------------------------------------------------------------------- controllers
@pytest.mark.parametrize("scenario", ["nominal", "compound"])
@pytest.mark.parametrize("name", sorted(COMPARE["controllers"]))
def test_controllers_run_full_episodes_within_the_force_limits(name, scenario):
    p = _free_run(load_preset("towing", **(COMPOUND if scenario == "compound" else {})))
    ctrl, raw = controllers.make(COMPARE["controllers"][name], p, name), []

    def recorded(x, v, *pull):  # the controller's own output, before closed_loop's clip
        raw.append(np.array(ctrl(x, v, *pull), dtype=float))
        return raw[-1]

    recorded.reset, recorded.reads_pull = ctrl.reset, getattr(ctrl, "reads_pull", False)  # a load cell: the pull too
    out = run(p, recorded, 8, seed=5)
    for key in ("x", "v", "force_cmd", "drive_force", "exit_tension", "load_pressure"):
        assert np.isfinite(out[key]).all(), key
    assert out["x"].shape[0] == p.episode.max_steps  # nothing ended early (no unsafe state)
    raw = np.array(raw)
    assert raw.shape == (p.episode.max_steps, 8) and np.isfinite(raw).all()
    assert (raw >= 0).all() and (raw <= p.drive.force_max).all()


def test_controller_config_errors_name_the_key(towing):
    with pytest.raises(ConfigError, match=r"controllers\.pid\.kind"):
        controllers.make({"kind": "lqr"}, towing, "controllers.pid")
    with pytest.raises(ConfigError, match=r"controllers\.pid\.kp: must be >= 0"):
        controllers.make({"kind": "kedt_pid", "kp": -1.0}, towing, "controllers.pid")
    with pytest.raises(ConfigError, match=r"controllers\.c\.level: unknown parameter"):
        controllers.make({"kind": "constant", "level": 3.0}, towing, "controllers.c")


def test_the_envelope_trackers_of_one_plant_share_one_read_only_braking_curve(towing):
    """Every tuning of the tracker in a comparison reads the same nominal curve (one solve); another
    start is another curve, and the shared one cannot be written."""
    from wsr_ppo.controllers.envelope import EnvelopeTracking

    a, b = EnvelopeTracking(towing, margin=0.95), EnvelopeTracking(towing, margin=0.6, k=10.0)
    assert a._u is b._u and not a._u.flags.writeable
    other = EnvelopeTracking(towing.replace(**{"episode.x0": 2.0}))
    assert other._u is not a._u and other._x.max() < a._x.max()
    assert a.reference(np.array([1.0]))[0] == pytest.approx(0.95 / 0.6 * b.reference(np.array([1.0]))[0])


def test_pid_anti_windup_holds_the_integrator_under_saturation():
    pid, free = PID(1.0, 10.0, 0.0, 0.1, 0.0, 1.0), PID(1.0, 10.0, 0.0, 0.1, -np.inf, np.inf)
    pid.reset(1)
    free.reset(1)
    for _ in range(3):  # unsaturated: integrates (0.05 per step at error 0.05)
        assert pid(np.array([0.05]), np.array([0.0]))[0] < 1.0
        free(np.array([0.05]), np.array([0.0]))
    held = pid.integral.copy()
    np.testing.assert_allclose(held, [0.15])
    for _ in range(100):  # saturated at u_max with the error pushing further: the integrator is held
        assert pid(np.array([5.0]), np.array([0.0]))[0] == 1.0
        free(np.array([5.0]), np.array([0.0]))
    np.testing.assert_allclose(pid.integral, held)
    assert free.integral[0] > 49.0  # without anti-windup: 0.15 + 100 * 10 * 5 * 0.1
    # the error reverses: the held controller leaves saturation at once
    assert pid(np.array([-0.5]), np.array([0.0]))[0] < 1.0
    # integrating back out of saturation is allowed (error < 0 while saturated high)
    pid.integral[:] = 2.0
    pid(np.array([-0.1]), np.array([0.0]))
    np.testing.assert_allclose(pid.integral, [2.0 - 10.0 * 0.1 * 0.1])


def test_pid_is_a_pid_when_unsaturated():
    pid = PID(2.0, 3.0, 0.5, 0.1, -100.0, 100.0, tf=1e-9)
    pid.reset(1)
    out1 = pid(np.array([1.0]), np.array([0.0]))  # first step: no derivative (no previous sample)
    np.testing.assert_allclose(out1, [2.0 + 3.0 * 0.1])
    out2 = pid(np.array([0.5]), np.array([0.2]))  # d(measurement)/dt = 2
    np.testing.assert_allclose(out2, [2.0 * 0.5 + 3.0 * 0.1 * 1.5 - 0.5 * 2.0], rtol=1e-6)


# ----------------------------------------------------------------------------- the bound
def _constant_accel_plant(**extra):
    """Ideal drive, no friction, no drag, constant outward thrust, a tiny box: constant accelerations."""
    return load_preset("towing", **{"drive.model": "ideal", "friction.mu_s": 0.0, "friction.mu_c": 0.0, "hydro.mode": "literal",
                                    "hydro.drag_coeff": 1e-9, "hydro.thrust": 1000.0, "hydro.bias": 0.0, "geometry.half_span": 1e-4,
                                    "episode.success_x_tol": 1e-3, "episode.success_v_tol": 1e-3, **extra})


@pytest.mark.slow
@pytest.mark.parametrize("envelope", [False, True])
def test_bound_equals_the_analytic_bang_bang_time(envelope):
    """Pull at 2F - F_P, coast against F_P, cross the dock and brake at F_P + 2F to the box's far
    edge; with the envelope a flat v_max (v_min = v_max) caps the speed: a trapezoid."""
    p = _constant_accel_plant(**({"reward.v_min": 0.05} if envelope else {}))
    F, FP, m, x0, xt, vt = 1800.0, 1000.0, 450000.0, 2.5, 1e-3, 1e-3
    a1, a2, a3 = (2 * F - FP) / m, FP / m, (2 * F + FP) / m
    u0 = math.sqrt(vt**2 + 2 * a3 * xt)  # speed at x = 0 that brakes to vt at x = -xt
    if envelope:
        v = 0.05
        t = v / a1 + (v - u0) / a2 + (x0 - v * v / (2 * a1) - (v * v - u0 * u0) / (2 * a2)) / v
    else:
        up = math.sqrt((x0 + u0**2 / (2 * a2)) / (1 / (2 * a1) + 1 / (2 * a2)))
        t = up / a1 + (up - u0) / a2
    t += (u0 - vt) / a3
    T = time_optimal.bound(PlantModel.nominal(p), x0, 0.0, p, envelope=envelope, grid=20000)[0]
    assert T <= t and T == pytest.approx(t, rel=2e-4)


@pytest.mark.slow
def test_a_draw_has_the_same_bound_alone_and_in_a_batch(towing):
    """The backward pass skips its masks on the steps where no column of the batch needs them (by the batch's
    shallowest exit and time limit): a draw's bound and profile may not depend on the draws solved beside it.
    rtol 1e-12, not bits: another CPU's vector kernels may treat a batch's tail elements apart."""
    q = towing.replace(**COMPOUND)
    env = ArrestingGearVectorEnv(3, q, autoreset_mode="disabled")
    env.reset(seed=5)
    model = PlantModel.of_env(env)
    batch = time_optimal.solve(model, env.x, env.v, q)
    for i in range(3):
        alone = time_optimal.solve(model.take(np.array([i])), env.x[i:i + 1], env.v[i:i + 1], q)
        np.testing.assert_allclose(alone.time, batch.time[i:i + 1], rtol=1e-12)
        np.testing.assert_allclose(alone.speed[:, 0], batch.speed[:, i], rtol=1e-12, equal_nan=True)
        assert alone.k_exit[0] == batch.k_exit[i]
    assert len({int(k) for k in batch.k_exit}) > 1  # the draws exit at different grid points: the skips differ by column
    empty = time_optimal.solve(model.take(np.array([], dtype=int)), np.zeros(0), np.zeros(0), q)
    assert empty.time.shape == (0,) and empty.speed.shape == (4001, 0)


@pytest.mark.slow
def test_bound_is_below_every_controller_and_a_brute_force_search():
    """On the nominal scenario and 12 compound draws: the bound (actuator limits alone) <= the
    first entry of every controller that docks; with the envelope, <= every controller that kept
    to it and is at rest (1 mm/s) at the end of the 100 s: the bound includes the coast across the dock,
    which a run still moving at the end has not flown (measured: the load-cell tracker capped at 1.05 x
    enters the box of compound draw 4 at 90.0 s, 3.3 s before its bound, still at 7.4 mm/s at 100 s,
    and leaves the envelope by 1.1 mm/s crossing the dock at ~110 s). A bang-coast family swept in the
    simulator gets close but never below."""
    for over in ({}, COMPOUND):
        p = _free_run(load_preset("towing", **over))
        n = 12 if over else 1
        env = ArrestingGearVectorEnv(n, p, autoreset_mode="disabled")
        env.reset(seed=11)
        model = PlantModel.of_env(env)
        free = time_optimal.bound(model, env.x, env.v, p, envelope=False)
        env_b = time_optimal.bound(model, env.x, env.v, p, envelope=True)
        assert (free <= env_b).all()
        docked_any = 0
        for name, spec in COMPARE["controllers"].items():
            m = episode_metrics(run(p, controllers.make(spec, p, name), n, seed=11), p, rest_v_tol=0.001)
            ok = m["success"]
            docked_any += ok.sum()
            assert (free[ok] <= m["first_entry_s"][ok]).all(), name
            inside = ok & m["at_rest"] & (m["envelope_excess_mps"] <= 0)
            assert (env_b[inside] <= m["first_entry_s"][inside]).all(), name
        assert docked_any > 0
    # brute force on the nominal plant: the bang-hold-coast family of experiments/simulate.py
    # (full pull below v_cap, coast from x_s, creep at v_creep), 1755 members in one batch
    sys.path.insert(0, str(ROOT / "experiments"))
    from simulate import bang_hold_coast

    p = _free_run(load_preset("towing"))
    g = np.array(np.meshgrid(np.linspace(0.03, 0.1, 15), np.linspace(0.1, 2.0, 39), [0.005, 0.007, 0.009], indexing="ij")).reshape(3, -1)
    m = episode_metrics(run(p, bang_hold_coast(g[0], g[1], g[2], p.drive.force_max), g.shape[1]), p)
    model = PlantModel.nominal(p)
    free, env_b = (time_optimal.bound(model, 2.5, 0.0, p, envelope=e)[0] for e in (False, True))
    assert free <= m["first_entry_s"].min()
    inside = np.where(m["envelope_excess_mps"] <= 0, m["first_entry_s"], np.inf).min()
    assert env_b <= inside < env_b + 3.0  # measured: 78.1 s bound, 80.2 s best member


@pytest.mark.slow
def test_bound_says_when_docking_is_impossible(towing):
    # a residual push toward the dock that no slack cable can hold back: it cannot stop in the box
    p = towing.replace(**{"hydro.bias": -400.0})
    assert time_optimal.bound(PlantModel.nominal(p), 2.5, 0.0, p)[0] == math.inf
    # a drive too weak to break the cable away from stiction
    q = towing.replace(**{"drive.force_max": 100.0})
    assert time_optimal.bound(PlantModel.nominal(q), 2.5, 0.0, q)[0] == math.inf



def test_the_envelope_bound_also_crosses_the_dock_inside_the_envelope(towing):
    """After entering the box before the dock the UUV still coasts across it, where the envelope is
    v_min = 6 mm/s and the cable cannot brake. (1) The cap before the dock is the slack-cable coast
    from (0, v_min), against the closed form of envs.braking: d(C(x)) - d(v_min) = x. (2) A plant
    whose water cannot slow it below 8 mm/s (a net inward push at rest) can enter the box at 10 mm/s,
    so it docks without the envelope, but never crosses the dock inside it: no bound there."""
    from envs.braking import CoastModel

    p = towing
    model = PlantModel.nominal(p)
    X = np.linspace(2.5, -0.1, 26001)[:, None]
    dx = np.array([X[0, 0] - X[1, 0]])
    E = time_optimal._dock_crossing(model, X, dx, p.reward.v_min)
    before = X[:, 0] > 0
    assert np.isinf(E[~before]).all()
    coast = CoastModel.nominal(p)
    C = np.sqrt(2.0 * E[before, 0])
    np.testing.assert_allclose(coast.distance(C) - coast.distance(p.reward.v_min), X[before, 0], atol=2e-5)
    c, u_w = p.drag_coeff, p.hydro.rel_water_speed
    s_term = 0.008  # m/s: H(s) = A + 2 c u_w s - c s^2 = 0 there
    bias = -(p.hydro.thrust - c * u_w**2) - 2.0 * c * u_w * s_term + c * s_term**2
    q = p.replace(**{"hydro.bias": bias})
    m = PlantModel.nominal(q)
    assert m.hydro(np.array([-s_term]))[0] == pytest.approx(0.0, abs=1e-6) and m.hydro(np.array([-0.01]))[0] > 0
    assert math.isfinite(time_optimal.bound(m, 2.5, 0.0, q, envelope=False)[0])
    assert time_optimal.bound(m, 2.5, 0.0, q, envelope=True)[0] == math.inf
    # the nominal plant's bound is the one committed (78.07 s): its coast already crosses the dock slowly enough
    assert time_optimal.bound(model, 2.5, 0.0, p)[0] == pytest.approx(78.07, abs=0.01)


# ----------------------------------------------------------------------------- tuning
def test_rank_orders_docked_then_inside_envelope_then_time_or_distance():
    success = np.array([False, True, True, True, False])
    excess = np.array([0.0, 0.01, -0.01, -0.02, -0.1])
    time_s = np.array([np.inf, 50.0, 90.0, 80.0, np.inf])
    final = np.array([0.5, 0.0, 0.0, 0.0, 0.2])
    assert rank(success, excess, time_s, final).tolist() == [3, 2, 1, 4, 0]


def test_robust_score_orders_docked_inside_the_envelope_then_docked_then_speed():
    n = 10
    a = robust_score(3, 9, 1.10, n)   # 3 inside the envelope beats ...
    b = robust_score(2, 10, 1.00, n)  # ... 2 inside with every draw docked at the bound
    c = robust_score(2, 9, 1.00, n)
    d = robust_score(2, 9, 1.25, n)
    e = robust_score(2, 0, float("nan"), n)
    assert a > b > c > d > e
    assert a == 3 * 11 + 9 + 1 / 1.10 and e == 2 * 11  # by hand
    assert robust_score(0, 1, 0.5, n) == 2.0  # 1 / ratio is capped at 1: it never outweighs one more docked draw


def test_robust_search_starts_from_the_nominal_tuning_and_repeats_itself(towing):
    p = towing.replace(**{"episode.terminate_on_success": False, "scenario.x0_range": 0.2, "scenario.perturb": {"uuv.mass": 0.1}})
    space, start = {"margin": [0.6, 1.0], "k": [0.0, 10.0]}, {"margin": 0.9, "k": 2.0}
    rows = robust_search("envelope", space, {}, start, p, draws=3, seed=5, trials=3, sampler_seed=1)
    assert [r["trial"] for r in rows] == [0, 1, 2]
    assert (rows[0]["margin"], rows[0]["k"]) == (0.9, 2.0)
    assert all(0.6 <= r["margin"] <= 1.0 and 0.0 <= r["k"] <= 10.0 for r in rows[1:])
    assert any(r["docked"] > 0 for r in rows)
    assert str(rows) == str(robust_search("envelope", space, {}, start, p, draws=3, seed=5, trials=3, sampler_seed=1))  # nan == nan
    for r in rows:
        assert r["score"] == robust_score(round(3 * r["docked_in_envelope"]), round(3 * r["docked"]), r["recovery_over_bound"], 3)
    with pytest.raises(ConfigError, match="k: expected"):
        robust_search("envelope", {"k": [5.0, 1.0]}, {}, None, p, draws=1, seed=0, trials=1, sampler_seed=0)
    # a parameter the start lacks (the shaped tracker's slew against the plain nominal tuning) is drawn in its range
    shaped = robust_search("envelope", {**space, "slew": [100.0, 740.0]}, {}, start, p, draws=3, seed=5, trials=2, sampler_seed=1)
    assert (shaped[0]["margin"], shaped[0]["k"]) == (0.9, 2.0) and all(100.0 <= r["slew"] <= 740.0 for r in shaped)


def test_a_search_with_nominal_limits_admits_only_what_meets_them_on_the_nominal_plant(towing):
    p = towing.replace(**{"episode.terminate_on_success": False, "scenario.perturb": {"uuv.mass": 0.1}})
    nominal = towing.replace(**{"episode.terminate_on_success": False})
    space, start = {"margin": [0.6, 1.0], "k": [0.0, 10.0]}, {"margin": 0.9, "k": 2.0}
    limits = {"recovery_over_bound": 1.05, "force_tv_N": 9000.0}
    rows = robust_search("envelope", space, {}, start, p, draws=2, seed=5, trials=3, sampler_seed=1, nominal_limits=limits, nominal=nominal)
    bound = compare.bounds(nominal, 1, 0)[0][0]
    for r in rows:  # each trial's nominal flight, by hand
        m = episode_metrics(run(nominal, controllers.make({"kind": "envelope", "margin": r["margin"], "k": r["k"]}, nominal), 1, seed=0), nominal)
        inside = bool((m["docked"] & compare.keeps_envelope(m))[0])
        t, tv = (float(m["recovery_time_s"][0] / bound), float(m["force_tv_N"][0])) if inside else (math.nan, math.nan)
        assert str((r["nominal_recovery_over_bound"], r["nominal_force_tv_N"])) == str((t, tv))  # nan == nan
        assert r["admissible"] == (inside and t <= 1.05 and tv <= 9000.0)
    assert not rows[0]["admissible"] and rows[0]["nominal_recovery_over_bound"] > 1.08  # margin 0.9: 1.087 x (measured)
    uncapped = robust_search("envelope", space, {}, start, p, draws=2, seed=5, trials=1, sampler_seed=1)
    assert {k: v for k, v in rows[0].items() if not k.startswith("nominal_") and k != "admissible"} == uncapped[0]  # the limits add columns, change nothing
    for bad, match in (({"peak_speed": 1.0}, "nominal_limits.peak_speed: not a limitable"), ({"force_tv_N": -1}, "nominal_limits.force_tv_N: a positive"),
                       (limits, "the nominal plant")):
        with pytest.raises(ConfigError, match=match):
            robust_search("envelope", space, {}, None, p, draws=1, seed=0, trials=1, sampler_seed=0, nominal_limits=bad)


#: conf/compare.yaml's robustly tuned controllers: <controller>_robust (every plant drawn),
#: <controller>_robust_feasible (only the plants that can dock inside the envelope), and the latter
#: with the suffix of a search with nominal_limits (<controller>_feasible_<suffix>: its admissible trials).
#: LIMITED: that name of each search with nominal_limits -> (search, its spec)
LIMITED = {f"{v['controller']}_robust_{k.removeprefix(v['controller'] + '_')}": (k, v)
           for k, v in TUNE["robust"]["searches"].items() if v.get("nominal_limits")}
ROBUST = [n for n in COMPARE["controllers"] if re.search(r"_robust(_feasible)?$", n) or n in LIMITED]


def _base_feasible_limits(name: str) -> tuple[str, str, dict | None]:
    if name in LIMITED:
        v = LIMITED[name][1]
        return v["controller"], v.get("feasible", "all"), v["nominal_limits"]
    return name.removesuffix("_feasible").removesuffix("_robust"), "envelope" if name.endswith("_feasible") else "all", None


def _searches_of(name: str) -> dict:
    """The robust searches behind one of ROBUST: its controller's, on its plants (a name of a search with
    nominal_limits: that search alone; two may share limits, as the shaped trackers' and the plain ones')."""
    if name in LIMITED:
        return dict([LIMITED[name]])
    base, feasible, limits = _base_feasible_limits(name)
    return {k: v for k, v in TUNE["robust"]["searches"].items()
            if v["controller"] == base and v.get("feasible", "all") == feasible and v.get("nominal_limits") == limits}


def _admissible(row: dict) -> bool:
    return row.get("admissible", "True") == "True"


@pytest.mark.parametrize("name", ROBUST)
def test_robustly_tuned_controllers_are_the_best_trial_of_their_committed_search(name):
    base = _base_feasible_limits(name)[0]
    searches = _searches_of(name)
    assert searches
    nominal, rows = COMPARE["controllers"][base], []
    for search, spec in searches.items():
        mine = list(csv.DictReader(open(ROOT / "docs" / "results" / "tuning" / f"robust_{search}.csv")))
        assert len(mine) == TUNE["robust"]["trials"], search
        # each search started from the nominal tuning (a parameter it lacks, as the shaped trackers' slew and hold: drawn)
        assert all(float(mine[0][k]) == nominal[k] for k in spec["space"] if k in nominal), search
        rows += mine
    best = max(filter(_admissible, rows), key=lambda r: float(r["score"]))  # over every search of the controller
    for key in list(spec["space"]) + list(spec["fixed"]):
        assert COMPARE["controllers"][name][key] == float(best[key]), key


@pytest.mark.slow
@pytest.mark.parametrize("name", ROBUST)
def test_the_committed_best_trial_is_what_its_controller_does_on_the_tuning_draws(name):
    sys.path.insert(0, str(ROOT / "experiments"))
    from wsr_ppo.analysis.compare import scenario_params

    r = TUNE["robust"]
    rows = [row for search in _searches_of(name) for row in csv.DictReader(open(ROOT / "docs" / "results" / "tuning" / f"robust_{search}.csv"))]
    best = max(filter(_admissible, rows), key=lambda row: float(row["score"]))
    p = compare.horizon_params(scenario_params(load_preset("towing"), r["scenario"]), r["horizon_s"])
    p = p.replace(**{"scenario.feasible": _base_feasible_limits(name)[1]})
    spec = {k: v for k, v in COMPARE["controllers"][name].items()}
    m = episode_metrics(run(p, controllers.make(spec, p), r["draws"], seed=r["seed"]), p, r["rest_v_tol"])
    assert m["docked"].mean() == pytest.approx(float(best["docked"]), abs=1.5 / r["draws"])
    assert (m["docked"] & compare.keeps_envelope(m)).mean() == pytest.approx(float(best["docked_in_envelope"]), abs=1.5 / r["draws"])
    limits = _base_feasible_limits(name)[2]
    if limits:  # and it meets them on the nominal plant, inside the envelope (0.5% for another CPU's floats)
        nom = compare.horizon_params(load_preset("towing"), r["horizon_s"])
        row = compare.compare(nom, {name: controllers.make(spec, nom)}, 1, 0, None, r["rest_v_tol"])[0][0]
        assert row["docked_in_envelope"] == 1.0 and all(row[k] <= v * 1.005 for k, v in limits.items()), row


def test_every_search_with_nominal_limits_is_a_controller_unless_no_trial_met_them():
    for name, (k, v) in LIMITED.items():
        rows = list(csv.DictReader(open(ROOT / "docs" / "results" / "tuning" / f"robust_{k}.csv")))
        assert len(rows) == TUNE["robust"]["trials"] and all(f"nominal_{m}" in rows[0] for m in v["nominal_limits"]), k
        assert (name in COMPARE["controllers"]) == any(r["admissible"] == "True" for r in rows), name


@pytest.mark.slow
def test_configured_controllers_are_the_best_of_the_documented_search(towing):
    for name, spec in COMPARE["controllers"].items():
        if name in ROBUST:
            continue  # the robust search's: test_robustly_tuned_controllers_are_the_best_trial_of_their_committed_search
        kind = spec["kind"]
        best = grid_search(kind, TUNE["grids"][kind], towing)[0]
        for key, val in spec.items():
            if key != "kind":
                assert best[key] == pytest.approx(val), f"{name}.{key}: search says {best[key]}"


# ----------------------------------------------------------------------------- harness
def test_bounds_solve_draws_with_the_same_plant_and_start_once_and_equal_the_full_solve(towing):
    p = towing.replace(**{"scenario.x_noise": 0.002, "scenario.x0_range": 0.0})  # draws differ only in their noise
    b, free, sol = compare.bounds(p, 4, seed=3)
    one = time_optimal.solve(PlantModel.nominal(p), 2.5, 0.0, p)
    assert np.array_equal(b, np.full(4, one.time[0])) and np.array_equal(sol.speed[:, 3], one.speed[:, 0], equal_nan=True)
    q = towing.replace(**COMPOUND)  # every draw distinct: the same numbers as solving the batch as it is
    b, free, sol = compare.bounds(q, 5, seed=3)
    env = ArrestingGearVectorEnv(5, q, autoreset_mode="disabled")
    env.reset(seed=3)
    full = time_optimal.solve(PlantModel.of_env(env), env.x, env.v, q)
    assert np.array_equal(b, full.time) and np.array_equal(sol.x, full.x, equal_nan=True)
    assert np.array_equal(free, time_optimal.bound(PlantModel.of_env(env), env.x, env.v, q, envelope=False))


@pytest.mark.slow
def test_compare_cli_writes_one_deterministic_table_with_every_metric(tmp_path):
    from tests.test_trainer import compose_cfg
    from wsr_ppo.run.train import train

    policy = train(OmegaConf.to_container(compose_cfg("experiment=smoke", "progress=false", f"run_dir={tmp_path / 'ppo'}"), resolve=True))
    cmd = ["episodes=3", "env.scenario.x0_range=0.2", f"+policies.ppo={policy['run_dir']}"]
    # b: the same command with two of the classical controllers only. Each row is the same number in both (a
    # controller's row depends on its draws, never on which others ran), so b repeats a in a third of its time.
    keep = ("kedt_pid", "envelope_tracking_load_cell_robust_feasible")
    for out, extra in (("a", []), ("b", [f"~controllers.{n}" for n in COMPARE["controllers"] if n not in keep])):
        p = forked.run("compare", *cmd, *extra, f"out_dir={tmp_path / out}", timeout=300)
        assert p.returncode == 0, p.stderr
    a, b = ((tmp_path / d / "compare.csv").read_text() for d in ("a", "b"))
    rows, rows_b = list(csv.DictReader(a.splitlines())), list(csv.DictReader(b.splitlines()))
    assert rows_b == [r for r in rows if r["controller"] in (*keep, "ppo")]
    assert [r["controller"] for r in rows] == [*COMPARE["controllers"], "ppo"]
    assert set(compare.COLUMNS) == set(rows[0])
    env_track = rows[list(COMPARE["controllers"]).index("envelope_tracking")]
    assert float(env_track["docked"]) == 1.0 and 1.0 <= float(env_track["recovery_over_bound"]) < 1.1
    for name in ("compare.md", "trajectories.csv", "trajectories.png"):
        assert (tmp_path / "a" / name).stat().st_size > 0
    bad = forked.run("compare", "+controllers.x.kind=lqr", f"out_dir={tmp_path / 'c'}", timeout=120)
    assert bad.returncode != 0 and "controllers.x.kind" in bad.stderr


def test_episode_metrics_by_hand():
    p = _free_run(load_preset("towing"))
    T = 5
    out = {"x": np.array([[1.0], [0.5], [0.05], [-0.02], [0.03]]), "v": np.array([[-0.04], [-0.03], [-0.005], [-0.002], [0.001]]),
           "force_cmd": np.array([[100.0], [300.0], [200.0], [200.0], [0.0]]), "load_pressure": np.zeros((T, 1)),
           "reward": np.array([[-1.0], [-1.0], [150.0], [150.0], [150.0]])}
    m = episode_metrics(out, p)
    assert m["success"][0] and m["docked"][0]
    assert m["first_entry_s"][0] == pytest.approx(0.3) and m["recovery_time_s"][0] == pytest.approx(0.3)
    assert m["overshoot_m"][0] == pytest.approx(0.02)
    assert m["force_tv_N"][0] == pytest.approx(200 + 100 + 0 + 200) and m["force_max_step_N"][0] == pytest.approx(200)
    assert m["return"][0] == pytest.approx(148.0)  # up to the first entry, as a training episode
    assert m["hydraulic_energy_J"][0] == 0.0
