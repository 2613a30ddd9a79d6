"""Gymnasium API, batching, seeding and robustness of the environment."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import envs
from envs import INFO_KEYS, ArrestingGearEnv, ArrestingGearVectorEnv, load_preset

PERTURB_ALL = {name: 0.1 for name in envs.params.PERTURBABLE if name not in ("hydro.drag_coeff",)}


def test_check_env_passes():
    env = gym.make(envs.ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    check_env(ArrestingGearEnv("literal"), skip_render_check=True)


def test_make_vec_returns_the_batched_env():
    venv = gym.make_vec(envs.ENV_ID, num_envs=7, vectorization_mode="vector_entry_point")
    # the env itself, no wrapper: the Gymnasium path steps at the batched physics' speed (make bench)
    assert type(venv) is ArrestingGearVectorEnv
    assert venv.num_envs == 7
    assert venv.single_observation_space.shape == (2,) and venv.single_action_space.shape == (1,)
    obs, _ = venv.reset(seed=1)
    assert obs.shape == (7, 2) and obs.dtype == np.float32
    obs, r, te, tr, info = venv.step(np.zeros((7, 1), dtype=np.float32))
    assert r.shape == (7,) and te.dtype == bool and set(INFO_KEYS) <= set(info)


def test_observation_is_normalised():
    env = ArrestingGearVectorEnv(1)
    obs, _ = env.reset(seed=0, options={"state": {"x": 1.25, "v": -0.025}})
    np.testing.assert_allclose(obs, [[0.5, -0.5]])


def test_action_maps_to_force_and_is_clipped():
    env = ArrestingGearVectorEnv(4, "towing")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([[-1.0], [0.0], [1.0], [3.0]]))
    np.testing.assert_allclose(info["force_cmd"], [0.0, 900.0, 1800.0, 1800.0])
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([[-1.5], [-3.0], [-1e9], [-0.999]]))  # a cable cannot push: never below 0 N
    np.testing.assert_allclose(info["force_cmd"], [0.0, 0.0, 0.0, 0.9], rtol=1e-9)


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError, match=r"^call reset\(\) before step\(\)$"):
        ArrestingGearVectorEnv(2).step(np.zeros((2, 1)))


def test_a_float32_action_is_read_in_float64():
    """The policy's float32 action becomes float64 before the force map: the force command and
    the step are those of the same value given in float64."""
    a32 = np.array([[0.1], [-0.3]], dtype=np.float32)
    steps = []
    for a in (a32, a32.astype(np.float64)):
        env = ArrestingGearVectorEnv(2, "towing")
        env.reset(seed=0)
        steps.append(env.step(a))
    assert steps[0][4]["force_cmd"].dtype == np.float64
    np.testing.assert_array_equal(steps[0][4]["force_cmd"], steps[1][4]["force_cmd"])
    np.testing.assert_array_equal(steps[0][4]["force_cmd"], (a32[:, 0].astype(np.float64) + 1.0) * 900.0)


def test_non_finite_action_raises():
    env = ArrestingGearVectorEnv(3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^non-finite action in environments \[1\]: \[nan\]$"):
        env.step(np.array([[0.0], [np.nan], [0.0]]))
    many = ArrestingGearVectorEnv(13)
    many.reset(seed=0)
    a = np.zeros((13, 1))
    a[1:] = np.inf
    a[2] = -np.inf
    with pytest.raises(ValueError) as e:  # the first 10, with their values
        many.step(a)
    assert str(e.value) == "non-finite action in environments [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]: [inf, -inf, inf, inf, inf, inf, inf, inf, inf, inf]"


def _rollout(env, actions):
    obs, _ = env.reset(seed=123)
    traj = [obs]
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        traj.append(np.column_stack([obs, r, te, tr, info["x"], info["load_pressure"]]))
    return traj


def test_n_envs_together_equal_each_alone():
    p = load_preset("towing", **{"scenario.perturb": PERTURB_ALL, "scenario.x0_range": 0.2, "scenario.v0_range": 0.02})
    N, T = 5, 400
    acts = np.random.default_rng(0).uniform(-1, 1, (T, N, 1))
    together = _rollout(ArrestingGearVectorEnv(N, p), acts)
    for i in range(N):
        alone = _rollout(ArrestingGearVectorEnv(1, p, env_index_offset=i), acts[:, i : i + 1])
        for a, b in zip(together, alone):
            np.testing.assert_array_equal(a[i : i + 1], b)


def test_same_seed_same_trajectory_different_seed_differs():
    p = load_preset("towing", **{"scenario.perturb": {"friction.mu_s": 0.1}, "scenario.x0_range": 0.2})
    acts = np.random.default_rng(0).uniform(-1, 1, (300, 4, 1))
    a = _rollout(ArrestingGearVectorEnv(4, p), acts)
    b = _rollout(ArrestingGearVectorEnv(4, p), acts)
    for u, w in zip(a, b):
        np.testing.assert_array_equal(u, w)
    env = ArrestingGearVectorEnv(4, p)
    obs_other, _ = env.reset(seed=124)
    assert not np.array_equal(obs_other, a[0])


def test_scenario_draws_are_within_ranges():
    p = load_preset("towing", **{"scenario.perturb": {"friction.mu_c": 0.1, "uuv.mass": 0.05}, "scenario.x0_range": 0.2, "scenario.v0_range": 0.02})
    env = ArrestingGearVectorEnv(2000, p)
    env.reset(seed=0)
    assert np.all(np.abs(env.x - 2.5) <= 0.2) and np.all(np.abs(env.v) <= 0.02)
    mu_c = env.values["friction.mu_c"] / 0.30
    assert 0.9 <= mu_c.min() < 0.91 and 1.09 < mu_c.max() <= 1.1
    assert np.all(env.values["friction.mu_s"] == 0.37)  # untouched


def test_thrust_tied_to_drag_keeps_the_bias():
    p = load_preset("towing", **{"scenario.perturb": {"hydro.drag_coeff": 0.1}, "scenario.thrust": "tied"})
    env = ArrestingGearVectorEnv(50, p)
    env.reset(seed=0)
    np.testing.assert_allclose(env._H0, 100.0, atol=1e-9)  # thrust follows drag: H(0) = b
    p = p.replace(**{"scenario.thrust": "independent"})
    env = ArrestingGearVectorEnv(50, p)
    env.reset(seed=0)
    assert np.ptp(env._H0) > 100.0  # 10% of c u_w^2 = 145 N either way


def test_thrust_tied_to_drag_without_perturbation_follows_the_given_drag():
    """thrust: tied on the nominal plant with a drag coefficient of its own (2 x the one that
    balances 1450 N): the thrust is c u_w^2 all the same, so H(0) = b."""
    p = load_preset("towing", **{"hydro.drag_coeff": 46400.0, "scenario.thrust": "tied"})
    env = ArrestingGearVectorEnv(2, p)
    env.reset(seed=0)
    np.testing.assert_allclose(env.values["hydro.thrust"], 46400.0 * 0.25**2)
    np.testing.assert_allclose(env._H0, 100.0, atol=1e-9)


def test_a_reset_mask_of_integers_is_read_as_booleans_and_a_wrong_shape_is_refused():
    p = load_preset("towing", **{"scenario.perturb": PERTURB_ALL})
    envs_ = [ArrestingGearVectorEnv(3, p, autoreset_mode="disabled") for _ in range(2)]
    for env, mask in zip(envs_, ([0, 1, 1], np.array([False, True, True]))):
        env.reset(seed=0)
        env.step(np.ones((3, 1)))
        env.reset(options={"reset_mask": mask})
    a, b = envs_
    assert a.steps.tolist() == [1, 0, 0]
    for name in ("x", "v", "P", "_mu_s", "_k_s", "_H0", "_F_gain"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a._zoh.E1, b._zoh.E1)
    with pytest.raises(ValueError, match=r"^reset_mask must have shape \(3,\), got \(2,\)$"):
        a.reset(options={"reset_mask": [True, False]})


@pytest.mark.parametrize("preset", ["towing", "literal"])
def test_no_nan_over_full_episodes_random_and_extreme(preset):
    p = load_preset(preset, **{"scenario.perturb": PERTURB_ALL, "scenario.x0_range": 0.2, "scenario.v0_range": 0.02})
    N, T = 64, 1000
    env = ArrestingGearVectorEnv(N, p)
    env.reset(seed=7)
    rng = np.random.default_rng(7)
    for t in range(T):
        a = np.where(np.arange(N)[:, None] < N // 2, rng.uniform(-1, 1, (N, 1)), np.where((t // 7) % 2, 1.0, -1.0))
        obs, r, te, tr, info = env.step(a)
        for val in (obs, r, info["load_pressure"], info["exit_tension"]):
            assert np.all(np.isfinite(val))


def test_same_step_autoreset():
    p = load_preset("towing", **{"episode.max_steps": 5})
    env = ArrestingGearVectorEnv(3, p)
    env.reset(seed=0)
    for t in range(5):
        obs, r, te, tr, info = env.step(np.ones((3, 1)))
    assert tr.all() and info["_final_obs"].all()
    # the step's info still describes the state reached, not the reset one
    np.testing.assert_array_equal(info["x"], info["final_info"]["x"])
    assert np.all(info["x"] != 2.5) and np.all(info["load_pressure"] > 0)
    assert info["final_obs"].shape == (3, 2)
    np.testing.assert_array_equal(obs, np.tile([[1.0, 0.0]], (3, 1)))  # already reset
    assert np.all(env.steps == 0)


def test_disabled_autoreset_and_masked_reset():
    p = load_preset("towing", **{"episode.max_steps": 5})
    env = ArrestingGearVectorEnv(3, p, autoreset_mode="disabled")
    env.reset(seed=0)
    for _ in range(5):
        obs, r, te, tr, info = env.step(np.ones((3, 1)))
    assert tr.all() and "final_obs" not in info and np.all(env.steps == 5)
    env.reset(options={"reset_mask": np.array([True, False, False])})
    assert env.steps.tolist() == [0, 5, 5]


def test_success_terminates():
    env = ArrestingGearVectorEnv(1, "towing", autoreset_mode="disabled")
    env.reset(seed=0, options={"state": {"x": 0.12, "v": -0.004}})
    for _ in range(100):
        obs, r, te, tr, info = env.step(np.array([[-0.2]]))
        if te[0]:
            break
    assert te[0] and info["success"][0] and info["r_final"][0] == 150.0


def test_success_needs_both_the_position_and_the_speed_inside_the_box():
    # env 0: inside 0.1 m but moving at 0.05 m/s; env 1: inside both; env 2: at rest but 0.15 m out
    p = load_preset("towing")
    env = ArrestingGearVectorEnv(3, p, autoreset_mode="disabled")
    env.reset(seed=0, options={"state": {"x": np.array([0.05, 0.05, 0.15]), "v": np.array([-0.05, -0.004, 0.0])}})
    _, r, te, tr, info = env.step(np.zeros((3, 1)))
    x, v = info["x"], info["v"]
    assert abs(x[0]) < 0.1 <= abs(v[0]) * 10 and abs(x[1]) < 0.1 and abs(v[1]) < 0.01 and abs(x[2]) >= 0.1 > abs(v[2]) * 10
    assert info["success"].tolist() == [False, True, False]
    assert te.tolist() == [False, True, False] and not tr.any()
    assert info["r_final"].tolist() == [0.0, 150.0, 0.0]


def test_leaving_the_safe_range_terminates():
    env = ArrestingGearVectorEnv(1, "literal", autoreset_mode="disabled")
    env.reset(seed=0)
    for t in range(1000):
        _, _, te, tr, info = env.step(np.array([[-1.0]]))  # zero force: the thrust pushes it out
        if te[0]:
            break
    assert te[0] and not info["success"][0] and info["x"][0] > 8.0


def test_the_step_that_leaves_the_safe_range_is_inside_the_observation_space():
    """Literal preset at 0 N: the UUV drifts out past safe_x_max; the terminating step reports the
    state past it (3.2045 > 8 / 2.5), which the space must contain."""
    env = ArrestingGearEnv(load_preset("literal"))
    obs, _ = env.reset(seed=0)
    for _ in range(1000):
        obs, _, term, trunc, info = env.step(np.array([-1.0], dtype=np.float32))
        assert env.observation_space.contains(obs), obs
        if term or trunc:
            break
    assert term and info["x"] > load_preset("literal").episode.safe_x_max


def test_the_single_env_is_the_batched_one_at_n_1_with_its_seed_options_and_python_scalars():
    p = load_preset("towing", **{"scenario.x0_range": 0.2, "episode.max_steps": 3})
    env = ArrestingGearEnv(p, render_mode="rgb_array")
    assert env.params is p and env.render_mode == "rgb_array" == ArrestingGearVectorEnv(2, p, render_mode="rgb_array").render_mode
    first = env.reset(seed=5)[0]
    again = env.reset(seed=5)[0]
    assert first[0] == again[0] != env.reset(seed=6)[0][0]  # the seed reaches the draws
    obs, _ = env.reset(seed=5, options={"state": {"x": 1.25, "v": -0.025}})  # and the options reach the state
    np.testing.assert_array_equal(obs, np.array([0.5, -0.5], np.float32))
    for t in range(3):
        obs, r, term, trunc, info = env.step(np.array([0.0], dtype=np.float32))
    assert (term, trunc) == (False, True) and type(trunc) is bool and type(term) is bool and type(r) is float
    assert set(info) == set(INFO_KEYS) and all(type(info[k]) is (bool if k == "success" else float) for k in INFO_KEYS)
    vec = ArrestingGearVectorEnv(1, p, autoreset_mode="disabled")  # the same arithmetic
    vec.reset(seed=5, options={"state": {"x": 1.25, "v": -0.025}})
    for t in range(3):
        v_obs, v_r, *_ = vec.step(np.zeros((1, 1)))
    np.testing.assert_array_equal(obs, v_obs[0])
    assert r == v_r[0]


def test_the_single_env_does_not_reset_itself_when_an_episode_ends():
    """Gymnasium's single-env contract: the terminating step returns the state it reached (the
    batched env's SAME_STEP autoreset would return the next episode's first observation)."""
    env = ArrestingGearEnv("towing")
    env.reset(seed=0, options={"state": {"x": 0.05, "v": 0.0}})
    obs, _, term, _, info = env.step(np.array([-1.0]))
    assert term and info["success"]
    assert obs[0] == np.float32(info["x"] / 2.5) and abs(obs[0]) < 0.04  # not the reset state x0 / x_max = 1


def test_a_non_finite_state_names_the_first_bad_environment_its_state_and_parameters():
    """Which environments (the first 10), and for the first: the step, x, v, P_L, where it came
    from and the action, and its plant constants. Any one non-finite component counts."""
    env = ArrestingGearVectorEnv(16, "towing")
    env.reset(seed=0)
    env.steps[:] = np.arange(16)
    env.P[3] = np.nan  # only the pressure of env 3
    env.v[5:] = np.inf  # only the speed of envs 5-15
    x_prev, a = np.linspace(0.0, 1.5, 16), np.linspace(-1.0, 1.0, 16)
    with pytest.raises(FloatingPointError) as e:
        env._check_finite(x_prev, a)
    params = {k: float(v[3]) for k, v in env.values.items()}
    assert str(e.value) == (f"non-finite simulator state in environments [3, 5, 6, 7, 8, 9, 10, 11, 12, 13] at step 3: "
                            f"x={env.x[3]}, v={env.v[3]}, P_L=nan (from x={x_prev[3]}, action={a[3]}); parameters of env 3: {params}")
    env.x[:] = np.nan  # x alone
    env.P[3], env.v[5:] = 0.0, 0.0
    with pytest.raises(FloatingPointError, match=r"^non-finite simulator state in environments \[0, 1, 2, 3, 4, 5, 6, 7, 8, 9\] at step 0: x=nan"):
        env._check_finite(x_prev, a)
    env.x[:] = 1.0
    env._check_finite(x_prev, a)  # all finite: nothing raised
    env.reset(seed=0)  # through step: where the state came from and the action
    env.values["uuv.mass"][2] = np.nan
    with pytest.raises(FloatingPointError, match=r"environments \[2\] at step 1: x=nan, v=nan, P_L=[0-9.e+]+ \(from x=2\.5, action=0\.25\)"):
        env.step(np.full((16, 1), 0.25))


def test_the_box_and_the_safe_range_are_open_at_their_bounds():
    """Docked: |x| < success_x_tol and |v| < success_v_tol; unsafe: x < safe_x_min, x > safe_x_max
    or |v| > safe_v_max (all strict). A UUV of 1e300 kg keeps its speed to the last bit (its
    acceleration is ~1e-298 m/s^2) and at rest its position, so a state can sit exactly on each bound."""
    p = load_preset("towing", **{"uuv.mass": 1e300})
    e, h = p.episode, p.episode.dt
    x = np.array([e.success_x_tol, 0.05, 0.05, e.safe_x_min, e.safe_x_max, 1.0, 1.0, 0.05])
    v = np.array([0.0, -e.success_v_tol, -0.0099, 0.0, 0.0, e.safe_v_max, 0.5001, 0.0])
    env = ArrestingGearVectorEnv(len(x), p, autoreset_mode="disabled")
    env.reset(seed=0, options={"state": {"x": x, "v": v}})
    _, _, term, _, info = env.step(np.zeros((len(x), 1)))
    np.testing.assert_allclose(info["v"], v, rtol=0, atol=1e-250)
    np.testing.assert_array_equal(info["v"][v != 0], v[v != 0])
    np.testing.assert_array_equal(info["x"][[0, 3, 4, 7]], x[[0, 3, 4, 7]])
    assert info["success"].tolist() == [False, False, True, False, False, False, False, True]
    assert term.tolist() == [False, False, True, False, False, False, True, True]  # success or unsafe


@pytest.mark.parametrize("name", ["same_step", "SAME_STEP", "SameStep", AutoresetMode.SAME_STEP])
def test_the_autoreset_mode_is_read_from_its_name_any_case_or_its_gymnasium_value(name):
    assert ArrestingGearVectorEnv(1, "towing", autoreset_mode=name).autoreset_mode is AutoresetMode.SAME_STEP


def test_a_reset_env_is_bitwise_a_fresh_one():
    """After 40 steps under full force (spool, pressure and step count all moved), reset(seed)
    leaves nothing behind: the next 20 steps equal those of a new env reset with the same seed,
    bit for bit, and the valve, pressure and step count restart from 0."""
    p = load_preset("towing", **{"scenario.perturb": PERTURB_ALL, "scenario.x0_range": 0.2, "scenario.v0_range": 0.02})
    used, fresh = (ArrestingGearVectorEnv(2, p, autoreset_mode="disabled") for _ in range(2))
    used.reset(seed=5)
    for _ in range(40):
        used.step(np.ones((2, 1)))
    assert np.all(used.P != 0.0) and np.all(used.x_v != 0.0)
    a, b = used.reset(seed=9)[0], fresh.reset(seed=9)[0]
    np.testing.assert_array_equal(a, b)
    assert np.all(used.P == 0.0) and np.all(used.x_v == 0.0) and np.all(used.steps == 0)
    for t in range(20):
        act = np.full((2, 1), 0.3 - 0.05 * t)
        for key, (u, f) in zip(("obs", "reward"), zip(used.step(act)[:2], fresh.step(act)[:2])):
            np.testing.assert_array_equal(u, f, err_msg=f"{key} at step {t}")


def test_the_constructors_defaults_and_spaces():
    """One towing env, same-step autoreset, global index 0, no rendering; observation (x / x_max,
    v / v_max) unbounded float32, action in [-1, 1] float32, both batched over num_envs."""
    env = ArrestingGearVectorEnv()
    assert env.num_envs == 1 and env.params == load_preset("towing") and env.env_index_offset == 0 and env.render_mode is None
    assert env.autoreset_mode is AutoresetMode.SAME_STEP and env.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    env = ArrestingGearVectorEnv(3, "literal", autoreset_mode="disabled", env_index_offset=7)
    assert env.params == load_preset("literal") and env.metadata["autoreset_mode"] is AutoresetMode.DISABLED
    assert ArrestingGearVectorEnv.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP  # the class's is left alone
    assert env._indices().tolist() == [7, 8, 9]
    obs, act = env.single_observation_space, env.single_action_space
    assert obs.shape == (2,) and obs.dtype == np.float32 and np.all(obs.low == -np.inf) and np.all(obs.high == np.inf)
    assert act.shape == (1,) and act.dtype == np.float32 and np.all(act.low == -1.0) and np.all(act.high == 1.0)
    assert env.observation_space.shape == (3, 2) and env.action_space.shape == (3, 1)


@pytest.mark.parametrize("kwargs,error,message", [
    ({"num_envs": 0}, ValueError, r"^num_envs must be >= 1, got 0$"),
    ({"params": 3.5}, TypeError, r"^params must be EnvParams, a preset name or None, got float$"),
    ({"autoreset_mode": "next_step"}, ValueError, r"'next_step' is not a valid AutoresetMode"),
    ({"autoreset_mode": AutoresetMode.NEXT_STEP}, ValueError, r"^autoreset_mode AutoresetMode.NEXT_STEP is not supported; use SAME_STEP or DISABLED$"),
])
def test_the_constructor_refuses_bad_arguments_with_a_message_naming_them(kwargs, error, message):
    with pytest.raises(error, match=message):
        ArrestingGearVectorEnv(**kwargs)
