"""The push at the dock speed fitted from the load cell (wsr_ppo/controllers/push_fit.py) and the
load-cell tracker that reads it: the nominal terms by hand, exact recovery of a known force balance,
the prior alone at reset, convergence on drawn plants in the simulator."""

from __future__ import annotations

import numpy as np
import pytest

from envs import ConfigError, load_preset
from envs.closed_loop import run
from envs.scenarios import nominal_dock_push
from wsr_ppo import controllers
from wsr_ppo.analysis.lost_plants import push_of_draws
from wsr_ppo.controllers.envelope_load_cell import EnvelopeLoadCell, EnvelopeLoadCellFit
from wsr_ppo.controllers.push_fit import PushFit, nominal_terms

COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "hydro.rel_water_speed": 0.1, "hydro.bias": 0.1,
                                 "uuv.mass": 0.1, "drive.K_q": 0.1}}


def test_nominal_terms_by_hand():
    # H(v) = F_P + b - c (u_w + v)^2 = (1450 + 100 - 23200 x 0.25^2) - 2 x 23200 x 0.25 v - 23200 v^2
    np.testing.assert_allclose(nominal_terms(load_preset("towing")), [100.0, -11600.0, -23200.0, 450000.0], rtol=1e-9)


def test_the_prior_alone_gives_the_nominal_push():
    p = load_preset("towing")
    fit = PushFit(p)
    fit.reset(np.zeros(3))
    np.testing.assert_allclose(fit.push(), nominal_dock_push(p), rtol=1e-12)
    np.testing.assert_allclose(fit.terms(), np.tile(nominal_terms(p), (3, 1)), rtol=1e-12)


def _fed(p, fit, true, v):
    """``fit`` fed the pulls of the plants ``true`` (n, 4) along velocities v (steps, n):
    F = H(v_bar) - m (v_k - v_{k-1}) / dt."""
    dt = p.episode.dt
    fit.reset(v[0])
    for k in range(1, v.shape[0]):
        vb, a = 0.5 * (v[k] + v[k - 1]), (v[k] - v[k - 1]) / dt
        fit.step(v[k], true[:, 0] + true[:, 1] * vb + true[:, 2] * vb ** 2 - true[:, 3] * a)
    return fit


def test_recovers_a_known_force_balance_exactly():
    """Plants far from the nominal one; with the prior made weak the fit is the least-squares solution."""
    p = load_preset("towing")
    true = np.array([[-40.0, -9000.0, -30000.0, 400000.0], [260.0, -14000.0, -18000.0, 500000.0]])
    t = np.arange(1500) * p.episode.dt
    v = np.stack([-0.04 * np.sin(np.pi * t / 150.0), -0.03 * (1 - np.exp(-t / 20.0)) + 0.005 * np.sin(t / 3.0)], axis=1)
    s = p.reward.v_min
    push = true[:, 0] - true[:, 1] * s + true[:, 2] * s * s
    np.testing.assert_allclose(_fed(p, PushFit(p, prior_rel=1e4), true, v).terms(), true, rtol=1e-6)
    # the default prior pulls the poorly excited v^2 term towards the nominal one (-23200), not the push
    fit = _fed(p, PushFit(p), true, v)
    np.testing.assert_allclose(fit.push(), push, atol=0.5)
    np.testing.assert_allclose(fit.terms()[:, 3], true[:, 3], rtol=1e-3)


def test_converges_to_each_drawn_plants_push_in_the_simulator():
    p = load_preset("towing", **{**COMPOUND, "episode.max_steps": 600})
    pushes = []

    class Logged(EnvelopeLoadCellFit):
        def estimate(self, x, v, pull):
            A = super().estimate(x, v, pull)
            pushes.append(self.fit.push())
            return A

    pol = Logged(p, margin=0.95, k=2.0)
    run(p, pol, 24, seed=5)
    true = push_of_draws(p, 24, 5)
    assert true.std() > 50.0  # the draws differ
    assert np.abs(pushes[0] - nominal_dock_push(p)).max() < 1e-9  # the first step: the prior alone
    assert np.abs(pushes[-1] - true).max() < 2.0  # N, after 60 s
    assert np.abs(pushes[-1] - true).mean() < np.abs(pushes[0] - true).mean() / 50


def test_flies_the_nominal_plant_as_the_load_cell_tracker():
    p = load_preset("towing", **{"episode.max_steps": 1000})
    a = run(p, EnvelopeLoadCell(p, margin=0.95, k=2.0), 1)
    b = run(p, EnvelopeLoadCellFit(p, margin=0.95, k=2.0), 1)
    assert a["success"].all() and b["success"].all()
    assert abs(int(a["done_step"][0]) - int(b["done_step"][0])) <= 2
    np.testing.assert_allclose(a["x"], b["x"], atol=2e-3)


def test_is_a_controller_kind_with_the_load_cell_trackers_parameters():
    p = load_preset("towing")
    c = controllers.make({"kind": "envelope_load_cell_fit", "margin": 0.9, "k": 3.0, "window": 40}, p)
    assert isinstance(c, EnvelopeLoadCellFit) and c.reads_pull
    with pytest.raises(ConfigError, match="controllers.x.gain: unknown parameter of envelope_load_cell_fit"):
        controllers.check({"kind": "envelope_load_cell_fit", "gain": 1.0}, "controllers.x")
    for bad in ({"prior_rel": 0.0}, {"sd": -1.0}):
        with pytest.raises(ValueError, match="prior_rel and sd"):
            PushFit(p, **bad)


def test_the_fit_reads_the_batch_in_order():
    """Two batches in a row: the second starts from the prior again (reset), not from the first's sums."""
    p = load_preset("towing", **{**COMPOUND, "episode.max_steps": 300})
    pol = EnvelopeLoadCellFit(p, margin=0.95, k=2.0)
    run(p, pol, 4, seed=1)
    first = pol.fit.push()
    run(p, pol, 4, seed=1)
    np.testing.assert_array_equal(pol.fit.push(), first)
