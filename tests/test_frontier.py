"""The robust frontier (wsr_ppo/analysis/frontier.py) and the draws it rests on: the dock-crossing
curves, the feasible-plant switch of the training draws, and the frontier's limits by hand."""

from __future__ import annotations

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset
from envs.params import ConfigError
from envs.scenarios import dockable_in_envelope, draw, draw_plant, env_generators, perturbed_values
from wsr_ppo.analysis.frontier import dock_crossing_curves, frontier
from wsr_ppo.controllers import time_optimal
from wsr_ppo.controllers.model import PlantModel

COMPOUND = {"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "uuv.mass": 0.1, "friction.mu_c": 0.1}}


def test_feasible_all_draws_exactly_what_draw_and_perturbed_values_draw():
    p = load_preset("towing", **COMPOUND)
    a, b = env_generators(5, range(20)), env_generators(5, range(20))
    for ra, rb in zip(a, b):
        x0, v0, vals = draw_plant(p, ra)
        y0, w0, factors = draw(p, rb)
        assert (x0, v0) == (y0, w0) and vals == perturbed_values(p, factors)


def test_feasible_envelope_draws_again_only_the_plants_that_cannot_dock_inside_the_envelope():
    p = load_preset("towing", **COMPOUND)
    q = p.replace(**{"scenario.feasible": "envelope"})
    rngs_all, rngs_feas = env_generators(1, range(300)), env_generators(1, range(300))
    redrawn = 0
    for ra, rf in zip(rngs_all, rngs_feas):
        first = draw_plant(p, ra)[2]
        got = draw_plant(q, rf)[2]
        assert dockable_in_envelope(q, got)
        if dockable_in_envelope(p, first):
            assert got == first  # a plant that can dock is kept as drawn
        else:
            redrawn += 1
    assert 5 <= redrawn <= 60  # measured: 29 of 300 cannot
    # the vector env draws the same way
    env = ArrestingGearVectorEnv(300, q, autoreset_mode="disabled")
    env.reset(seed=1)
    assert (PlantModel.of_env(env).hydro(np.full(300, -q.reward.v_min)) > 0).all()
    with pytest.raises(ConfigError, match=r"scenario\.feasible: must be"):
        p.replace(**{"scenario.feasible": "some"})


def test_dockable_in_envelope_is_the_sign_of_the_water_force_at_the_envelopes_dock_speed():
    p = load_preset("towing")
    c, u_w = p.drag_coeff, p.hydro.rel_water_speed
    vals = {"hydro.thrust": p.hydro.thrust, "hydro.drag_coeff": c, "hydro.rel_water_speed": u_w}
    s = p.reward.v_min  # H(-s) = F_P + b - c (u_w - s)^2: zero at b0
    b0 = c * (u_w - s) ** 2 - p.hydro.thrust
    assert dockable_in_envelope(p, {**vals, "hydro.bias": b0 + 1.0})
    assert not dockable_in_envelope(p, {**vals, "hydro.bias": b0 - 1.0})


@pytest.mark.slow
def test_dockable_in_envelope_agrees_with_the_in_envelope_bound():
    p = load_preset("towing", **{"scenario.perturb": {"hydro.drag_coeff": 0.1, "hydro.thrust": 0.1, "uuv.mass": 0.1}})
    env = ArrestingGearVectorEnv(60, p, autoreset_mode="disabled")
    env.reset(seed=2)
    M = PlantModel.of_env(env)
    possible = np.isfinite(time_optimal.bound(M, env.x, env.v, p, envelope=True))
    dockable = M.hydro(np.full(60, -p.reward.v_min)) > 0
    assert (~dockable).sum() >= 2 and (possible == dockable).all()


def test_frontier_of_one_plant_is_its_own_bound_at_every_share():
    """Without perturbations every draw is the nominal plant: every curve is its own, every share
    keeps every draw, and the cap is one the in-envelope bound already obeys."""
    p = load_preset("towing")
    rows = frontier(p, p, 3, 0, [0.5, 1.0], grid=400)
    for r in rows:
        assert r["kept_in_envelope"] == 1.0
        assert r["nominal_over_bound"] == pytest.approx(1.0, abs=1e-9)
    with pytest.raises(ConfigError, match="shares"):
        frontier(p, p, 3, 0, [0.0], grid=400)
    with pytest.raises(ConfigError, match="scenario"):
        frontier(p, p.replace(**{"scenario.x0_range": 0.2}), 3, 0, [0.5], grid=400)


@pytest.mark.slow
def test_frontier_keeps_more_plants_only_at_more_nominal_time():
    p = load_preset("towing")
    q = load_preset("towing", **COMPOUND)
    rows = frontier(p, q, 200, 3, [0.3, 0.6, 0.8, 0.9], grid=500)
    kept = [r["kept_in_envelope"] for r in rows]
    cost = [r["nominal_over_bound"] for r in rows]
    assert kept == sorted(kept) and cost == sorted(cost)
    assert cost[0] == pytest.approx(1.0, abs=1e-9) and cost[-1] > 1.1  # the nominal plant sits near the middle of the draws
    for r in rows:  # a share q of the plants keep the curve at each x; at every x at once, about as many
        assert r["kept_in_envelope"] == pytest.approx(r["share"], abs=0.08)


def test_dock_crossing_curves_are_the_coast_from_the_dock():
    """Each draw's curve, integrated backwards from (0, v_min) on the grid, meets the coast of that
    plant forwards: from C(x) at x the slack cable brings it to the dock at v_min (a fine RK4 run)."""
    q = load_preset("towing", **COMPOUND)
    x, C = dock_crossing_curves(q, 4, 9, grid=1000)
    env = ArrestingGearVectorEnv(4, q, autoreset_mode="disabled")
    env.reset(seed=9)
    M = PlantModel.of_env(env)
    k = np.searchsorted(-x, -0.5)  # x = 0.5 m
    u = C[k].copy()
    xs = np.full(4, x[k])
    h = 0.01
    while (xs > 0).any():  # forward in time, dv/dt = H(v) / m with a slack cable
        live = xs > 0

        def f(v):
            return M.hydro(v) / M.values["uuv.mass"]

        v = -u
        k1 = f(v); k2 = f(v + 0.5 * h * k1); k3 = f(v + 0.5 * h * k2); k4 = f(v + h * k3)
        v_new = v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        step = np.where(live, -0.5 * h * (v + v_new), 0.0)
        over = live & (xs - step <= 0)
        frac = np.where(over, xs / np.where(step > 0, step, 1.0), 1.0)
        u = np.where(live, -(v + frac * (v_new - v)), u)
        xs = np.where(live, np.maximum(xs - step, 0.0), xs)
    np.testing.assert_allclose(u, q.reward.v_min, atol=2e-5)
