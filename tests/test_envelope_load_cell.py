"""The envelope tracker with a load cell (wsr_ppo/controllers/envelope_load_cell.py): its estimate of
the plant's net force at rest, its family of braking curves, and what it changes on plants with
another push than the nominal one."""

from __future__ import annotations

import numpy as np
import pytest

from envs import ConfigError, load_preset
from envs.closed_loop import run
from wsr_ppo import controllers
from wsr_ppo.analysis.evaluation import episode_metrics
from wsr_ppo.controllers.envelope import _braking_curve
from wsr_ppo.controllers.envelope_load_cell import A_GRID, braking_curves
from wsr_ppo.controllers.model import PlantModel

P = load_preset("towing").replace(**{"episode.max_steps": 2000, "episode.terminate_on_success": False})  # 200 s, as every comparison
NOMINAL = {"kind": "envelope", "margin": 1.0, "k": 2.0}
LOAD_CELL = {"kind": "envelope_load_cell", "margin": 1.0, "k": 2.0, "window": 40}


def _run(plant, spec, record=False):
    ctl = controllers.make(spec, P)  # the controller knows the nominal plant only
    seen = []
    if record:
        est = ctl.estimate
        ctl.estimate = lambda x, v, pull: seen.append(est(x, v, pull)) or seen[-1]
    out = run(plant, ctl, 1)
    return {k: float(np.asarray(v, dtype=float)[0]) for k, v in episode_metrics(out, plant, 0.001).items()}, np.array(seen)[:, 0] if record else None


def test_the_curve_family_holds_the_nominal_trackers_curve_at_the_nominal_push():
    x, U, dU = braking_curves(P)
    xn, un, _ = _braking_curve(P, PlantModel.nominal(P, 1))
    j = int(np.flatnonzero(A_GRID == 100.0)[0])  # the nominal b = 100 N
    np.testing.assert_allclose(U[:, j], np.interp(x, xn, un, left=0.0, right=un[-1]), rtol=0, atol=1e-12)
    assert (np.diff(U[np.searchsorted(x, 0.3)]) > 0).all()  # near the dock: the more outward push, the faster it may come
    assert not U.flags.writeable and braking_curves(P)[1] is U  # one solve, shared


@pytest.mark.parametrize("bias", [20.0, 60.0, 200.0])  # N: the plant's net force at rest (nominal 100)
def test_it_reads_the_plants_push_and_keeps_the_envelope_where_the_nominal_tracker_leaves_it(bias):
    plant = P.replace(**{"hydro.bias": bias})
    nominal, _ = _run(plant, NOMINAL)
    load_cell, A = _run(plant, LOAD_CELL, record=True)
    np.testing.assert_array_equal(A[:40], 100.0)  # the nominal tracker until the window has filled
    np.testing.assert_allclose(A[100:], bias, atol=1.0)  # the disturbance observer: within 1 N from 10 s on
    assert load_cell["docked"] == 1.0
    assert load_cell["envelope_time_share"] <= 0.005 and load_cell["envelope_excess_mps"] <= 0.0005  # issue 19's tolerance
    if bias < 100.0:  # less push: the nominal curve carries it across the dock too fast
        assert nominal["envelope_time_share"] > 0.05 and nominal["envelope_excess_mps"] > 0.005
    else:  # more push: it may come faster
        assert load_cell["recovery_time_s"] < nominal["recovery_time_s"] - 4.0


def test_on_the_nominal_plant_it_is_the_nominal_tracker():
    nominal, _ = _run(P, NOMINAL)
    load_cell, A = _run(P, LOAD_CELL, record=True)
    np.testing.assert_allclose(A[40:], 100.0, atol=0.5)
    assert load_cell["docked"] == nominal["docked"] == 1.0
    assert abs(load_cell["recovery_time_s"] - nominal["recovery_time_s"]) <= 0.2 and load_cell["envelope_time_share"] == 0.0


def test_its_parameters_are_checked_by_name():
    for bad, key in (({"window": 0}, "window"), ({"window": 2.5}, "window"), ({"margin": 1.5}, "margin"), ({"k": -1.0}, "k")):
        with pytest.raises(ConfigError, match=rf"^x\.{key}: must be"):
            controllers.make({"kind": "envelope_load_cell", **bad}, P, "x")
    assert controllers.make({"kind": "envelope_load_cell", "window": 10}, P).window == 10
