"""Which compound plants a controller loses (wsr_ppo/analysis/lost_plants.py): the water's push at
the dock speed by hand, the bin table by hand, and the told tracker against the load-cell tracker."""

from __future__ import annotations

import math

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset
from envs.closed_loop import run
from envs.scenarios import dockable_in_envelope, nominal_dock_push as nominal_push
from wsr_ppo.analysis.lost_plants import ToldPushTracker, by_push, push_of_draws
from wsr_ppo.controllers.envelope_load_cell import A_GRID, EnvelopeLoadCell

COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "uuv.mass": 0.1, "drive.K_q": 0.1}}


def test_nominal_push_by_hand():
    p = load_preset("towing")
    # F_P + b - c (u_w - v_min)^2 = 1450 + 100 - 23200 x (0.25 - 0.006)^2 N
    assert nominal_push(p) == pytest.approx(1450.0 + 100.0 - 23200.0 * 0.244**2, rel=1e-12)
    assert nominal_push(p) == pytest.approx(168.7648, abs=1e-9)


def test_dock_push_is_each_draws_own_and_decides_whether_it_can_dock_inside_the_envelope():
    p = load_preset("towing", **COMPOUND)
    push = push_of_draws(p, 300, 7)
    env = ArrestingGearVectorEnv(300, p, autoreset_mode="disabled")
    env.reset(seed=7)
    V = env.values
    u = V["hydro.rel_water_speed"] - p.reward.v_min
    np.testing.assert_allclose(push, V["hydro.thrust"] + V["hydro.bias"] - V["hydro.drag_coeff"] * u * np.abs(u), rtol=1e-12)
    assert push.std() > 50.0  # the draws differ (+-10% of thrust and drag: +-290 N)
    vals = [{k: float(v[i]) for k, v in V.items()} for i in range(300)]
    assert [dockable_in_envelope(p, v) for v in vals] == list(push > 0.0)
    assert (push <= 0).any() and (push > 0).any()


def test_by_push_counts_and_shares_by_hand():
    push = np.array([-10.0, 20.0, 60.0, 60.0, 250.0])
    possible = np.array([False, True, True, True, True])
    kept = {"one": np.array([False, True, True, False, True]),
            "two seeds": np.array([[False, True, True, True, False], [False, False, True, False, True]])}
    rows = by_push(push, possible, kept, [-math.inf, 0.0, 50.0, 100.0, 200.0, math.inf])
    assert [(r["push_lo_N"], r["push_hi_N"], r["draws"], r["possible"]) for r in rows] == [
        (-math.inf, 0.0, 1, 0), (0.0, 50.0, 1, 1), (50.0, 100.0, 2, 2), (100.0, 200.0, 0, 0), (200.0, math.inf, 1, 1)]
    assert [r["one"] for r in rows[:3]] == [0.0, 1.0, 0.5] and rows[4]["one"] == 1.0
    assert [r["two seeds"] for r in rows[:3]] == [0.0, 0.5, 0.75] and rows[4]["two seeds"] == 0.5
    assert math.isnan(rows[3]["one"]) and math.isnan(rows[3]["two seeds"])  # an empty bin
    # a push on an edge falls in the bin it closes: (lo, hi]
    assert by_push(np.array([50.0]), np.array([True]), {}, [0.0, 50.0, 100.0])[0]["draws"] == 1
    for bad in ([0.0], [0.0, 0.0], [50.0, 0.0]):
        with pytest.raises(ValueError, match="edges"):
            by_push(push, possible, kept, bad)


def test_told_tracker_flies_the_nominal_plant_as_the_load_cell_tracker_up_to_the_observers_error():
    p = load_preset("towing", **{"episode.max_steps": 400})
    kw = dict(margin=0.94, k=2.0, window=40)
    a = run(p, EnvelopeLoadCell(p, **kw), 2, seed=0)
    b = run(p, ToldPushTracker(p, np.full(2, nominal_push(p)), **kw), 2, seed=0)
    np.testing.assert_array_equal(a["x"][:41], b["x"][:41])  # the first window: both use the nominal value
    np.testing.assert_allclose(a["x"], b["x"], rtol=0, atol=1e-4)  # m: the load cell's estimate of the nominal plant is near-exact
    assert 0 < np.abs(a["x"] - b["x"]).max()


def test_told_tracker_reads_the_told_push_from_the_first_step_and_the_load_cell_does_not():
    p = load_preset("towing", **COMPOUND)
    push = push_of_draws(p, 50, 3)
    told = ToldPushTracker(p, push, margin=0.94, k=2.0, window=40)
    lc = EnvelopeLoadCell(p, margin=0.94, k=2.0, window=40)
    told.reset(50), lc.reset(50)
    x, v = np.full(50, 2.5), np.zeros(50)
    A = told.estimate(x, v, None)
    np.testing.assert_allclose(A, np.clip(lc.A_nom + push - nominal_push(p), A_GRID[0], A_GRID[-1]), rtol=1e-12)
    assert np.ptp(A) > 50.0 and np.all(lc.estimate(x, v, None) == lc.A_nom)  # the load cell has no reading yet
    assert np.array_equal(told.estimate(x, v, np.zeros(50)), A)  # and keeps it
    with pytest.raises(ValueError, match="push: 50 values for a batch of 3"):
        told.reset(3)
        told.estimate(x[:3], v[:3], None)
    with pytest.raises(ValueError, match="push: one value"):
        ToldPushTracker(p, push[:, None], margin=0.94)


def test_told_tracker_keeps_plants_the_load_cell_tracker_loses():
    """The reason the instrument exists: with a small push the load cell's estimate (H extrapolated from the
    current speed with the nominal drag's shape) lets the fast tracker cross the dock too fast; told, it does not."""
    from wsr_ppo.analysis import compare

    p = compare.horizon_params(load_preset("towing", **COMPOUND), 200.0)
    n, seed = 120, 11
    push = push_of_draws(p, n, seed)
    kw = dict(margin=0.944, k=2.0, window=40)
    pe: dict = {}
    compare.compare(p, {"lc": EnvelopeLoadCell(p, **kw), "told": ToldPushTracker(p, push, **kw)}, n, seed, None, 0.001, per_episode=pe, keep_runs=False)
    low = (push > 0.0) & (push <= 100.0)
    kept = {k: pe[k]["docked"] & compare.keeps_envelope(pe[k]) for k in ("lc", "told")}
    assert low.sum() >= 10
    assert kept["told"][low].mean() >= kept["lc"][low].mean() + 0.3, (kept["told"][low].mean(), kept["lc"][low].mean())


def test_the_entry_point_reads_outcomes_of_its_own_draws_only(tmp_path):
    import gzip
    import sys
    from pathlib import Path

    from envs.params import ConfigError

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "experiments"))
    from lost_plants import kept_by_group, read_outcomes

    path = tmp_path / "outcomes.csv.gz"
    with gzip.open(path, "wt") as f:
        f.write("scenario,draw,possible,a,s0,s1\ncompound,0,1,7,4,0\ncompound,1,0,3,7,6\ncompound_tied,0,1,0,0,0\n")
    codes = read_outcomes(path, "compound", 2)
    assert {k: v.tolist() for k, v in codes.items()} == {"possible": [1, 0], "a": [7, 3], "s0": [4, 7], "s1": [0, 6]}
    kept = kept_by_group(codes, {"a": [("a", "nominal")], "s": [("s0", "learned"), ("s1", "learned")]})
    assert kept["a"].tolist() == [[True, False]] and kept["s"].tolist() == [[True, True], [False, True]]  # bit 4: inside the envelope
    with pytest.raises(ConfigError, match="holds 2 draws of compound, not draws 0-2"):
        read_outcomes(path, "compound", 3)
    with pytest.raises(ConfigError, match="no column 'b'"):
        kept_by_group(codes, {"b": [("b", "nominal")]})
