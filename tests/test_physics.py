"""The simulator against analytic limits of its own model (paper sections 3.1-3.2)."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from envs import friction, hydraulics, load_preset
from envs.geometry import direction_cosine

PHI = 2.0  # wrap angle of the presets [rad]


# ------------------------------------------------------------------ friction laws
def test_stribeck_curve_at_given_speeds():
    mu_s, mu_c, v_s = 0.37, 0.30, 0.1
    mu = lambda w, delta=1.0, visc=0.0: float(friction.stribeck_mu(w, mu_s, mu_c, v_s, delta, visc))
    assert mu(0.0) == pytest.approx(0.37, abs=1e-15)
    assert mu(0.1) == pytest.approx(0.30 + 0.07 / math.e, rel=1e-13)
    assert mu(-0.1) == mu(0.1)  # a magnitude law
    assert mu(0.05) == pytest.approx(0.30 + 0.07 * math.exp(-0.5), rel=1e-13)
    assert mu(2.0) == pytest.approx(0.30, abs=1e-9)
    assert mu(0.2, delta=2.0) == pytest.approx(0.30 + 0.07 * math.exp(-4.0), rel=1e-13)
    assert mu(0.2, visc=0.5) == pytest.approx(0.30 + 0.07 * math.exp(-2.0) + 0.1, rel=1e-13)
    w = np.linspace(0.0, 1.0, 101)
    assert np.all(np.diff(friction.stribeck_mu(w, mu_s, mu_c, v_s, 1.0)) < 0)  # monotone fall


def test_capstan_ratio_formula_both_ways():
    assert float(friction.capstan_ratio(0.02, 0.3, PHI)) == pytest.approx(math.exp(-0.6))
    assert float(friction.capstan_ratio(-0.02, 0.3, PHI)) == pytest.approx(math.exp(0.6))
    lo, hi = friction.stiction_band(1000.0, 0.37, PHI)
    assert lo == pytest.approx(1000 * math.exp(-0.74)) and hi == pytest.approx(1000 * math.exp(0.74))


@pytest.mark.parametrize("v0,sign,viscous,delta", [(-0.03, -1.0, 0.0, 1.0), (0.03, +1.0, 0.0, 1.0), (0.03, +1.0, 2.0, 1.0), (0.03, +1.0, 0.0, 2.0)])
def test_capstan_ratio_in_the_simulator(run, v0, sign, viscous, delta):
    """Reeling in (v < 0 at x > 0) the exit tension is F_d e^{-mu phi}, paying out F_d e^{+mu phi};
    mu is Stribeck's, with its shape factor delta, plus the viscous term viscous |w| [s/m]."""
    # a vehicle so heavy that v stays v0 over the step: the slip speed is known exactly
    p = load_preset("towing", **{"drive.model": "ideal", "uuv.mass": 1e15, "friction.viscous": viscous, "friction.delta": delta})
    out = run(p, [700.0], x0=2.0, v0=v0)
    w = -direction_cosine(2.0, 1.0) * v0
    mu = 0.30 + 0.07 * math.exp(-((abs(w) / 0.1) ** delta)) + viscous * abs(w)
    ratio = out["exit_tension"][0, 0] / out["drive_force"][0, 0]
    # (the slip speed still drifts by g'(x) v dt within the step: 1e-5 relative, ~1e-5 more through the
    # viscous term; the viscous term itself is 2 x 0.028 = 0.056 of mu, 12% of the ratio)
    assert ratio == pytest.approx(math.exp(sign * mu * PHI), rel=1e-5 if viscous == 0.0 else 5e-5)


# ------------------------------------------------------------------ hydraulics
def test_zoh_is_the_exact_matrix_exponential():
    tau, Kq, Kce, Vt, be, Dm, r = 0.01, 5e-5, 3e-12, 1e-4, 1.4e9, 5e-5, 0.5
    h, i, w, xv0, P0 = 0.1, 0.7, 0.03, 0.2, 3e6
    z = hydraulics.HydraulicZOH.build(h, tau, Kq, Kce, Vt, be, Dm, r)
    a = 4 * be / Vt
    # augmented system [x_v, P, int P, 1]: exact by expm
    A = np.array([[-1 / tau, 0, 0, i / tau], [a * Kq, -a * Kce, 0, -a * Dm * w / r], [0, 1, 0, 0], [0, 0, 0, 0]])
    s = expm(A * h) @ np.array([xv0, P0, 0.0, 1.0])
    xv, P, Pm = z.step(np.array([xv0]), np.array([P0]), i, w, 1e12)
    assert xv[0] == pytest.approx(s[0], rel=1e-12)
    assert P[0] == pytest.approx(s[1], rel=1e-10)
    assert Pm[0] == pytest.approx(s[2] / h, rel=1e-10)


def test_steady_pressure_for_a_current():
    """Held current and cable speed: P_L -> (K_q i - D_m w / r_d) / K_ce."""
    z = hydraulics.HydraulicZOH.build(0.1, 0.01, 5e-5, 3e-12, 1e-4, 1.4e9, 5e-5, 0.5)
    xv, P = np.zeros(1), np.zeros(1)
    for _ in range(20):
        xv, P, _ = z.step(xv, P, 0.5, 0.02, 1e12)
    expected = (5e-5 * 0.5 - 5e-5 * 0.02 / 0.5) / 3e-12
    assert P[0] == pytest.approx(expected, rel=1e-9)
    assert float(hydraulics.steady_pressure(0.5, 0.0, 5e-5, 3e-12, 5e-5, 0.5)) == pytest.approx(8.333e6, rel=1e-3)
    # Table 3's literal K_q = 0.05 m^3/(s A) would hold 8333 MPa at 0.5 A (the documented deviation)
    assert float(hydraulics.steady_pressure(0.5, 0.0, 0.05, 3e-12, 5e-5, 0.5)) == pytest.approx(8.333e9, rel=1e-3)


@pytest.mark.parametrize("K_c,C_tm", [(3e-12, 0.0), (2e-12, 1e-12)])
def test_inner_loop_delivers_the_commanded_force_at_rest(run, K_c, C_tm):
    """Stuck UUV (literal preset, 1200 N holds it): drive force -> command, P -> F r_d / (eta D_m);
    the leakage K_ce = K_c + C_tm, whether lumped into K_c (the presets) or split."""
    p = load_preset("literal", **{"drive.K_c": K_c, "drive.C_tm": C_tm})
    out = run(p, np.full(30, 1200.0))
    assert np.all(out["v"] == 0.0)
    P_ref = 1200.0 * 0.5 / (0.92 * 5e-5)
    assert out["load_pressure"][-1, 0] == pytest.approx(P_ref, rel=1e-9)
    assert out["drive_force"][-1, 0] == pytest.approx(1200.0, rel=1e-9)
    assert out["valve_current"][-1, 0] == pytest.approx(3e-12 * P_ref / 5e-5, rel=1e-12)


def test_relief_valve_caps_pressure(run):
    p = load_preset("literal", **{"drive.force_max": 5000.0})
    out = run(p, np.full(20, 5000.0))
    assert np.all(out["load_pressure"] <= 21e6 + 1e-6)


# ------------------------------------------------------------------ free drift
def _tanh_drift(t, x0, u0, u_inf, m, c, u_w):
    """Exact x(t) of m du/dt = c (u_inf^2 - u^2), u = u_w + v, from u(0) = u0."""
    k = c * u_inf / m
    p0 = math.atanh(u0 / u_inf)
    return x0 + (m / c) * (np.log(np.cosh(k * t + p0)) - math.log(math.cosh(p0))) - u_w * t


@pytest.mark.parametrize("model,tol", [("ideal", 2e-4), ("hydraulic", 2e-3)])
def test_free_drift_towing_matches_ode(run, model, tol):
    p = load_preset("towing", **{"drive.model": model})
    out = run(p, np.zeros(1000))
    c, u_w, m = p.drag_coeff, 0.25, 450000.0
    t = 0.1 * np.arange(1, 1001)
    x = _tanh_drift(t, 2.5, u_w, math.sqrt((1450.0 + 100.0) / c), m, c, u_w)
    assert np.max(np.abs(out["x"][:, 0] - x)) < tol
    assert out["x"][-1, 0] > 2.5  # drifts away from the dock


def test_free_drift_literal_matches_ode(run):
    p = load_preset("literal", **{"drive.model": "ideal"})
    out = run(p, np.zeros(300))
    c, m = p.drag_coeff, 450000.0
    t = 0.1 * np.arange(1, 301)
    x = _tanh_drift(t, 2.5, 0.0, math.sqrt(1450.0 / c), m, c, 0.0)
    assert np.max(np.abs(out["x"][:, 0] - x)) < 1e-3


# ------------------------------------------------------------------ equilibria and stiction
@pytest.mark.slow
def test_equilibrium_under_constant_tension_without_friction(run):
    """mu = 0: the UUV settles where 2 F g(x) = b, x* = L b / sqrt(4 F^2 - b^2)."""
    F, b, L = 300.0, 100.0, 1.0
    p = load_preset("towing", **{"drive.model": "ideal", "friction.mu_s": 0.0, "friction.mu_c": 0.0,
                                  "episode.max_steps": 40000})
    out = run(p, np.full(30000, F))
    x_star = L * b / math.sqrt(4 * F * F - b * b)
    assert out["x"][-1, 0] == pytest.approx(x_star, abs=1e-4)
    assert abs(out["v"][-1, 0]) < 1e-6


def test_constant_tension_rests_inside_the_stiction_band(run):
    """With friction the UUV comes to rest (v exactly 0) somewhere the band holds it:
    2 F e^{-mu_s phi} g(x) <= b <= 2 F e^{+mu_s phi} g(x)."""
    F, b, L = 600.0, 100.0, 1.0
    p = load_preset("towing", **{"drive.model": "ideal", "episode.max_steps": 5000})
    out = run(p, np.full(3000, F))
    assert np.all(out["v"][-100:, 0] == 0.0)
    x = out["x"][-1, 0]
    k = math.exp(0.37 * PHI)
    g = direction_cosine(x, L)
    assert 2 * F / k * g <= b + 1e-9 <= 2 * F * k * g + 2e-9


@pytest.mark.parametrize("F,expect", [(500.0, "hold"), (1000.0, "hold"), (1600.0, "hold"), (300.0, "out"), (1700.0, "in")])
def test_stiction_holds_inside_band_and_slips_outside(run, F, expect):
    """Literal preset at x = 2.5 m needs T = 1450 / (2 g) = 781 N at the hook; a stuck cable
    holds it for any drive force in [781 e^{-mu_s phi}, 781 e^{+mu_s phi}] = [372, 1638] N."""
    p = load_preset("literal", **{"drive.model": "ideal"})
    out = run(p, np.full(50, F))
    v = out["v"][:, 0]
    if expect == "hold":
        assert np.all(v == 0.0) and np.all(out["x"][:, 0] == 2.5)
        T_req = 1450.0 / (2 * direction_cosine(2.5, 1.0))
        assert out["exit_tension"][-1, 0] == pytest.approx(T_req, rel=1e-12)
    elif expect == "out":
        assert np.all(v > 0.0)
    else:
        assert np.all(v < 0.0)


def test_dissipation_is_non_negative(run):
    rng = np.random.default_rng(3)
    for preset in ("towing", "literal"):
        forces = np.repeat(rng.uniform(0, 1800, (50, 8)), 20, axis=0)
        out = run(load_preset(preset), forces, n=8)
        assert np.all(out["friction_power"] >= -1e-9)
        assert np.all(out["exit_tension"] >= 0.0)


def test_literal_reading_cannot_dock_with_paper_sized_forces(run):
    """Under the literal reading the paper's force profile (peak 800 N) never moves the UUV in."""
    out = run(load_preset("literal"), np.concatenate([np.full(300, 800.0), np.full(700, 200.0)]))
    assert out["x"][:, 0].min() >= 2.5


# ------------------------------------------------------------------ reported force
def test_reported_arresting_force_is_the_force_the_integrator_applied(run):
    """With the water force switched off (literal reading, no thrust, negligible drag) the only
    force on the UUV is the cable's: m dv/dt over each step must equal -info["arresting_force"].
    (The end-of-step direction cosine times the step-mean tension is off by up to ~10% near the dock.)"""
    p = load_preset("literal", **{"drive.model": "ideal", "hydro.thrust": 0.0, "hydro.drag_coeff": 1e-12,
                                   "episode.terminate_on_success": False})
    out = run(p, np.concatenate([np.full(300, 1800.0), np.full(300, 600.0)]), x0=np.array([0.6]))
    m, dt = p.uuv.mass, p.episode.dt
    v = np.concatenate([[0.0], out["v"][:, 0]])
    sliding = (v[:-1] != 0.0) & (v[1:] != 0.0) & (np.sign(v[:-1]) == np.sign(v[1:]))
    implied = -m * np.diff(v) / dt
    assert sliding.sum() > 400 and np.abs(out["x"][:, 0]).min() < 0.05  # the run crosses the dock region
    np.testing.assert_allclose(out["arresting_force"][sliding, 0], implied[sliding], rtol=1e-9, atol=1e-6)


def test_geometry_by_hand():
    from envs.geometry import arresting_force, cable_speed

    # L = 3 m, x = 4 m: each leg 5 m long, g = 0.8; x = -4 m past the dock: g = -0.8
    assert direction_cosine(4.0, 3.0) == pytest.approx(0.8) and direction_cosine(-4.0, 3.0) == pytest.approx(-0.8)
    assert arresting_force(1000.0, 4.0, 3.0) == pytest.approx(1600.0)  # 2 F_L g, toward the dock
    assert arresting_force(1000.0, -4.0, 3.0) == pytest.approx(-1600.0)  # reversed past it
    assert cable_speed(4.0, -0.05, 3.0) == pytest.approx(0.04)  # moving in: the cable is reeled in at g |v|
    assert cable_speed(4.0, 0.05, 3.0) == pytest.approx(-0.04)
    np.testing.assert_allclose(arresting_force(np.array([10.0, 20.0]), np.array([0.0, 3.0]), 3.0), [0.0, 40.0 / np.sqrt(2.0)])


def test_hydraulic_statics_by_hand():
    # eta_m 0.9, D_m 2e-5 m^3/rad, r_d 0.25 m: F_d = 0.9 * 2e-5 / 0.25 * P = 7.2e-5 P
    assert hydraulics.drive_force(1e7, 2e-5, 0.9, 0.25) == pytest.approx(720.0)
    # K_q 0.5, K_ce 1e-11, D_m w / r_d = 2e-5 * 0.1 / 0.25 = 8e-6: P = (0.5 * 2e-5 - 8e-6) / 1e-11 = 2e5
    assert hydraulics.steady_pressure(2e-5, 0.1, 0.5, 1e-11, 2e-5, 0.25) == pytest.approx(2e5)
    assert hydraulics.steady_pressure(2e-5, -0.1, 0.5, 1e-11, 2e-5, 0.25) == pytest.approx(1.8e6)
    # the inverse: the current that holds the pressure of 720 N at w = 0.1 m/s, and its clip both ways
    i = hydraulics.valve_current(720.0, 0.1, 0.5, 1e-11, 2e-5, 0.9, 0.25, 10.0)
    assert hydraulics.steady_pressure(i, 0.1, 0.5, 1e-11, 2e-5, 0.25) == pytest.approx(1e7)
    np.testing.assert_allclose(hydraulics.valve_current(np.array([1e9, -1e9]), 0.0, 0.5, 1e-11, 2e-5, 0.9, 0.25, 0.2), [0.2, -0.2])


def test_hydraulic_step_clips_both_pressures_at_the_relief_valve_both_ways():
    z = hydraulics.HydraulicZOH.build(0.1, 0.02, 1e-3, 1e-11, 1e-3, 7e8, 2e-5, 0.25)
    for sign in (1.0, -1.0):
        x_v, P, P_mean = z.step(0.0, 0.0, sign * 1e3, 0.0, 1e6)  # a huge held current
        assert P == sign * 1e6 and P_mean == sign * 1e6


@pytest.mark.filterwarnings("error")  # the limit branch divides by nothing that is zero
@pytest.mark.parametrize("detune", [0.0, 1e-10])  # the poles equal, and 1e-10 apart (relative)
def test_hydraulic_zoh_with_a_double_pole_equals_the_matrix_exponential(detune):
    # tau_v chosen so that the spool pole equals the pressure pole: the closed form's limit branch
    h, K_q, K_ce, V_t, beta_e = 0.1, 2e-4, 1e-11, 1e-3, 7e8
    a2 = 4.0 * beta_e * K_ce / V_t
    a = a2 * (1.0 + detune)  # the spool pole
    z = hydraulics.HydraulicZOH.build(h, 1.0 / a, K_q, K_ce, V_t, beta_e, 2e-5, 0.25)
    c = 4.0 * beta_e * K_q / V_t
    A = np.array([[-a, 0.0], [c, -a2]])  # d/dt [e_x, dP] for the error states
    Phi = expm(A * h)
    # the limit formula is exact at equal poles; 1e-10 apart it is 1e-7 off (measured: 8.7e-8)
    assert z.E1 == pytest.approx(Phi[0, 0], rel=1e-12) and z.G == pytest.approx(Phi[1, 0], rel=1e-9 if detune == 0 else 1e-6)
    mean = sum(expm(A * h * (k + 0.5) / 2000) for k in range(2000)) / 2000  # midpoint rule of the average
    assert z.Gm == pytest.approx(mean[1, 0], rel=2e-6) and np.isfinite(z.Gm)


def test_net_hydro_force_per_environment_modes_equal_the_single_mode_formulas():
    from envs.hydrodynamics import net_hydro_force

    v = np.array([-0.04, 0.03, -0.04, 0.03])
    modes = np.array([True, True, False, False])
    thrust, c, u_w, b = 5000.0, 2e5, 0.15, 120.0
    mixed = net_hydro_force(v, thrust, c, u_w, b, modes)
    towing = net_hydro_force(v, thrust, c, u_w, b, True)
    literal = net_hydro_force(v, thrust, c, u_w, b, False)
    np.testing.assert_allclose(mixed, np.where(modes, towing, literal), rtol=1e-12)
    # by hand: towing H = F_P + b - c (u_w + v)|u_w + v|, literal H = F_P - c v|v|
    np.testing.assert_allclose(towing, thrust + b - c * (u_w + v) * np.abs(u_w + v), rtol=1e-12)
    np.testing.assert_allclose(literal, thrust - c * v * np.abs(v), rtol=1e-12)
    assert literal[0] == pytest.approx(5000.0 + 2e5 * 0.0016) and towing[1] == pytest.approx(5120.0 - 2e5 * 0.0324)


def test_stribeck_shape_factor_other_than_one_is_a_power():
    # delta = 2: mu = mu_c + (mu_s - mu_c) exp(-(s / v_s)^2); at s = 2 v_s: exp(-4)
    mu = friction.stribeck_mu(np.array([0.02, -0.02]), 0.3, 0.1, 0.01, 2.0)
    np.testing.assert_allclose(mu, 0.1 + 0.2 * math.exp(-4.0), rtol=1e-12)
    assert friction.stribeck_mu(0.005, 0.3, 0.1, 0.01, 3.0, viscous=2.0) == pytest.approx(0.1 + 0.2 * math.exp(-0.125) + 0.01)


# ------------------------------------------------------------------ the integrator itself
def test_frictionless_towing_conserves_the_energy_of_a_constant_tension(run):
    """mu = 0 and no water force: m dv/dt = -2 g(x) F with g = x / sqrt(x^2 + L^2) = d/dx sqrt(x^2 + L^2),
    so E = m v^2 / 2 + 2 F sqrt(x^2 + L^2) stays constant (the tension's work in both legs); Heun's
    error per step is O(h^3). A predictor with the wrong force would not conserve it."""
    F, L = 300.0, 1.0
    p = load_preset("literal", **{"drive.model": "ideal", "hydro.thrust": 0.0, "hydro.drag_coeff": 1e-12, "hydro.bias": 0.0,
                                   "friction.mu_s": 0.0, "friction.mu_c": 0.0, "friction.viscous": 0.0})
    out = run(p, np.full(300, F))
    x, v, m = out["x"][:, 0], out["v"][:, 0], p.uuv.mass
    energy = 0.5 * m * v**2 + 2.0 * F * np.sqrt(x**2 + L**2)
    kinetic = 0.5 * m * v[-1] ** 2
    assert kinetic > 100.0 and x[-1] < 2.2  # it has moved: ~0.4 m, ~300 J of kinetic energy
    assert np.max(np.abs(energy - 2.0 * F * math.sqrt(2.5**2 + L**2))) < 1e-4 * kinetic


def test_substeps_are_steps_of_dt_over_n(run):
    """n mechanical substeps of one control step (ideal drive: the command is held either way)
    are n steps of dt / n, with friction on: the state after each control step equals the fine
    run's every n-th state, and the reported arresting force is the mean of the fine steps'."""
    n, forces = 4, np.repeat([1800.0, 900.0, 1200.0], [40, 40, 40])
    coarse = run(load_preset("towing", **{"drive.model": "ideal", "episode.substeps": n}), forces)
    fine = run(load_preset("towing", **{"drive.model": "ideal", "episode.dt": 0.1 / n, "episode.max_steps": 4000}), np.repeat(forces, n))
    assert np.ptp(coarse["v"]) > 0.01  # it moves, through the friction band's changes of the slip speed
    np.testing.assert_allclose(coarse["x"], fine["x"][n - 1 :: n], rtol=0, atol=1e-12)
    np.testing.assert_allclose(coarse["v"], fine["v"][n - 1 :: n], rtol=0, atol=1e-12)
    np.testing.assert_allclose(coarse["arresting_force"], fine["arresting_force"].reshape(-1, n, 1).mean(1), rtol=1e-12)


def test_friction_power_is_the_friction_force_times_the_mean_slip_speed_of_the_step(run):
    """friction_power = (drive force - exit tension) x the slip speed the friction law used: the
    mean of |w| at the step's start (g(x) v) and at Heun's predictor (g(x + v h) v_new), signed as w."""
    p = load_preset("towing", **{"drive.model": "ideal"})
    out = run(p, np.full(200, 1500.0))
    L, h = p.geometry.half_span, p.episode.dt
    x = np.concatenate([[2.5], out["x"][:-1, 0]])  # each step's start
    v = np.concatenate([[0.0], out["v"][:-1, 0]])
    v1 = out["v"][:, 0]
    sliding = (v != 0.0) & (v1 != 0.0) & (np.sign(v) == np.sign(v1))
    w0 = -direction_cosine(x, L) * v
    slip = np.copysign(0.5 * (np.abs(w0) + np.abs(direction_cosine(x + v * h, L) * v1)), w0)
    assert sliding.sum() > 150 and np.all(out["friction_force"][sliding, 0] > 0)
    np.testing.assert_allclose(out["friction_power"][sliding, 0], out["friction_force"][sliding, 0] * slip[sliding], rtol=1e-12)


@pytest.mark.parametrize("model", ["ideal", "hydraulic"])
def test_reported_valve_current_and_load_pressure_of_each_drive_model(model):
    """Ideal drive: no valve (current 0 A) and the pressure that would give the drive force,
    P_L = F_drive r / (eta_m D_m); hydraulic: the load pressure the step ended with [Pa] (the
    drive force is the step's mean)."""
    from envs import ArrestingGearVectorEnv

    p = load_preset("towing", **{"drive.model": model})
    env = ArrestingGearVectorEnv(2, p, autoreset_mode="disabled")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([[0.2], [-0.5]]))  # one step from rest: the pressure still rising
    d = p.drive
    if model == "ideal":
        assert info["valve_current"].dtype == np.float64 and np.array_equal(info["valve_current"], np.zeros(2))
        np.testing.assert_allclose(info["load_pressure"], info["drive_force"] * d.drum_radius / (d.eta_m * d.D_m), rtol=1e-12)
    else:
        assert np.all(info["valve_current"] != 0.0)
        np.testing.assert_array_equal(info["load_pressure"], env.P)
        # the end of the step's rise, not the step's mean (which the drive force is)
        assert np.all(info["load_pressure"] > 1.01 * info["drive_force"] * d.drum_radius / (d.eta_m * d.D_m))


@pytest.mark.parametrize("F, way, x0", [(300.0, "out", 2.5), (1700.0, "in", 2.5), (None, "edge", 2.5), (500.0, "out", 0.0005)])
def test_breaking_away_from_rest_accelerates_by_the_net_force_at_the_bands_edge(run, F, way, x0):
    """From rest (literal preset, H0 = 1450 N out), outside the stiction band the cable slips with
    the exit tension at the band's edge nearest to holding: below it (F e^{mu_s phi} too weak)
    T = F e^{mu_s phi} and the UUV moves out, above it T = F e^{-mu_s phi} and it moves in; after
    the first step v = (H0 - 2 g T) h / m exactly. ``edge``: 0.1 mN short of the lower edge still
    slips; at x = 0.5 mm (g = 5e-4) the legs are nearly square to the motion and hold nothing."""
    p = load_preset("literal", **{"drive.model": "ideal"})
    k, g, H0, m, h = math.exp(0.37 * PHI), direction_cosine(x0, 1.0), 1450.0, p.uuv.mass, p.episode.dt
    if F is None:
        F = (H0 - 1e-4) / (2.0 * g * k)
    out = run(p, np.full(1, F), x0=np.array([x0]))
    T = F * k if way in ("out", "edge") else F / k
    assert out["v"][0, 0] == pytest.approx((H0 - 2.0 * g * T) * h / m, rel=1e-9)
    assert (out["v"][0, 0] > 0) if way != "in" else (out["v"][0, 0] < 0)
    assert out["exit_tension"][0, 0] == pytest.approx(T, rel=1e-12)


def test_coming_to_rest_inside_a_step_keeps_the_travel_before_it_stopped(run):
    """Moving out at 0.5 mm/s against a cable held inside the stiction band (F = 1000 N at x = 2.5 m):
    the UUV stops inside the first step and is held; it travelled v0 tau h / 2 with 0 < tau < 1
    (the part of the step until it stopped, decelerating linearly), and stays there."""
    p = load_preset("literal", **{"drive.model": "ideal"})
    v0, h = 5e-4, p.episode.dt
    out = run(p, np.full(20, 1000.0), x0=np.array([2.5]), v0=np.array([v0]))
    dx = out["x"][0, 0] - 2.5
    assert np.all(out["v"][:, 0] == 0.0) and np.all(out["x"][:, 0] == out["x"][0, 0])
    assert 0.0 < dx < 0.5 * v0 * h


def test_a_uuv_at_rest_with_no_force_on_it_stays_exactly_where_it_is(run):
    """No water force (literal preset, no thrust, no drag) and no drive force: v stays 0 and x
    does not move by a bit, through the at-rest branch of the integrator."""
    p = load_preset("literal", **{"drive.model": "ideal", "hydro.thrust": 0.0, "hydro.drag_coeff": 1e-12})
    out = run(p, np.zeros(20), x0=np.array([1.3]))
    assert np.all(out["v"][:, 0] == 0.0) and np.all(out["x"][:, 0] == 1.3)
    assert np.all(out["arresting_force"][:, 0] == 0.0) and np.all(out["exit_tension"][:, 0] == 0.0)  # a slack cable


def test_a_held_uuv_hangs_on_the_cable_by_exactly_its_water_force(run):
    """Held inside the stiction band (literal preset, F = 1000 N at x = 2.5 m, H(0) = 1450 N out) the
    cable carries the water force: 2 g T = H(0). Coming to rest inside the first step (v0 = 0.5 mm/s
    out) the step's mean arresting force also took out the momentum: H(0) + m v0 / h (the drag over
    the part of the step before it stopped moves it by 7e-7 of that)."""
    p = load_preset("literal", **{"drive.model": "ideal"})
    held = run(p, np.full(5, 1000.0))
    np.testing.assert_allclose(held["arresting_force"][:, 0], 1450.0, rtol=1e-12)
    v0 = 5e-4
    stop = run(p, np.full(5, 1000.0), x0=np.array([2.5]), v0=np.array([v0]))
    assert np.all(stop["v"][:, 0] == 0.0)
    assert stop["arresting_force"][0, 0] == pytest.approx(1450.0 + p.uuv.mass * v0 / p.episode.dt, rel=1e-6)
    np.testing.assert_allclose(stop["arresting_force"][1:, 0], 1450.0, rtol=1e-12)


def test_at_rest_on_the_dock_with_no_water_force_the_cable_holds_at_the_bands_lower_edge(run):
    """At x = 0 exactly (g = 0) with H(0) = 0 the hook needs no tension at all: the held exit
    tension is the band's lower edge F e^{-mu_s phi}, finite, and the cable applies no force."""
    p = load_preset("literal", **{"drive.model": "ideal", "hydro.thrust": 0.0, "hydro.drag_coeff": 1e-12,
                                   "episode.terminate_on_success": False})
    F = 600.0
    out = run(p, np.full(5, F), x0=np.array([0.0]))
    assert np.all(out["x"][:, 0] == 0.0) and np.all(out["v"][:, 0] == 0.0)
    lo, _ = friction.stiction_band(F, p.friction.mu_s, PHI)
    np.testing.assert_allclose(out["exit_tension"][:, 0], lo, rtol=1e-12)
    assert np.all(out["arresting_force"][:, 0] == 0.0)


@pytest.mark.parametrize("F", [1000.0, 1750.0])
def test_coming_to_rest_inside_a_step_matches_a_hundred_times_finer_run(run, F):
    """Moving out at 0.5 mm/s at x = 2.5 m (literal preset) against a cable inside the stiction band
    (1000 N: it stops and is held) or above it (1750 N: it stops and reels in within the same step).
    The step splits at the fraction tau of h where the speed crosses zero; after one 0.1 s step the
    state agrees with 100 steps of 1 ms to 1% of what the step changed."""
    kw = {"drive.model": "ideal"}
    coarse = run(load_preset("literal", **kw), np.full(1, F), x0=np.array([2.5]), v0=np.array([5e-4]))
    fine = run(load_preset("literal", **kw, **{"episode.dt": 0.001, "episode.max_steps": 2000}), np.full(100, F),
               x0=np.array([2.5]), v0=np.array([5e-4]))
    dx_c, dx_f = coarse["x"][0, 0] - 2.5, fine["x"][-1, 0] - 2.5
    assert dx_f != 0.0 and abs(dx_c - dx_f) < 0.01 * abs(dx_f)
    assert coarse["v"][0, 0] == pytest.approx(fine["v"][-1, 0], rel=0.01, abs=1e-12)
    assert (coarse["v"][0, 0] == 0.0) if F == 1000.0 else (coarse["v"][0, 0] < 0.0)
