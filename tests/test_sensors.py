"""The sensor and actuator switches (envs/sensors.py, env.scenario): each one against a hand
computation, off by default, and only what it says."""

import numpy as np
import pytest

from envs import ConfigError, load_preset
from envs.arresting_gear import ArrestingGearVectorEnv
from envs.closed_loop import run
from envs.scenarios import env_generators

SEED = 7


def _env(n=2, **scenario):
    p = load_preset("towing", **{f"scenario.{k}": v for k, v in scenario.items()})
    env = ArrestingGearVectorEnv(n, p, autoreset_mode="disabled")
    return env, p


def _steps(env, forces):
    """Step with the command forces [N] (one per step, the same for every env); yields each
    step's info (the env is then at that step)."""
    fmax = env.params.drive.force_max
    for f in forces:
        yield env.step(np.full((env.num_envs, 1), 2.0 * f / fmax - 1.0))[4]


def test_sensors_are_off_by_default_and_the_controller_sees_the_true_state():
    env, p = _env()
    s = p.scenario
    assert (s.x_noise, s.v_noise, s.x_drift, s.sensor_latency, s.command_delay) == (0.0, 0.0, 0.0, 0, 0)
    env.reset(seed=SEED)
    for f, info in zip([400.0, 900.0], _steps(env, [400.0, 900.0])):
        assert env.x_meas is env.x and env.v_meas is env.v
        np.testing.assert_allclose(info["force_cmd"], [f, f], rtol=1e-12)


def test_the_noise_is_the_stream_drawn_at_reset_from_the_env_generator_in_physical_units():
    sx, sv = 0.002, 0.001
    env, p = _env(2, x_noise=sx, v_noise=sv)
    obs, _ = env.reset(seed=SEED)
    # by hand: each env's generator draws the scenario's 2 uniforms (x0, v0), then (max_steps + 1, 2) normals
    noise = []
    for rng in env_generators(SEED, [0, 1]):
        rng.random(2)
        noise.append(rng.standard_normal((p.episode.max_steps + 1, 2)))
    noise = np.array(noise)
    r = p.reward
    np.testing.assert_allclose(obs[:, 0] * r.x_max, 2.5 + sx * noise[:, 0, 0], rtol=1e-6)
    np.testing.assert_allclose(obs[:, 1] * r.v_max, 0.0 + sv * noise[:, 0, 1], atol=1e-8)
    for k, info in enumerate(_steps(env, [800.0] * 5), start=1):
        np.testing.assert_array_equal(env.x_meas, info["x"] + sx * noise[:, k, 0])
        np.testing.assert_array_equal(env.v_meas, info["v"] + sv * noise[:, k, 1])


def test_the_latency_shows_the_true_state_of_l_steps_ago_and_the_start_before_that():
    L = 3
    env, _ = _env(1, sensor_latency=L)
    ref, _ = _env(1)
    env.reset(seed=SEED), ref.reset(seed=SEED)
    forces = [0.0, 1800.0, 1800.0, 300.0, 1200.0, 1500.0, 900.0]
    infos = list(_steps(env, forces))
    true = [(2.5, 0.0)] + [(i["x"][0], i["v"][0]) for i in _steps(ref, forces)]
    assert [(i["x"][0], i["v"][0]) for i in infos] == true[1:]  # the plant is the same
    for k in range(1, len(forces) + 1):
        env2, _ = _env(1, sensor_latency=L)
        env2.reset(seed=SEED)
        list(_steps(env2, forces[:k]))
        assert (env2.x_meas[0], env2.v_meas[0]) == true[max(k - L, 0)]


def test_the_valve_receives_the_command_of_d_steps_earlier_and_nothing_before():
    D = 2
    env, _ = _env(1, command_delay=D)
    ref, _ = _env(1)
    env.reset(seed=SEED), ref.reset(seed=SEED)
    forces = [1800.0, 300.0, 1200.0, 1500.0, 900.0, 600.0]
    infos = list(_steps(env, forces))
    np.testing.assert_allclose([i["force_cmd"][0] for i in infos], [0.0, 0.0] + forces[:-D], rtol=1e-12)
    # the delayed plant is the undelayed plant driven by the shifted commands, bitwise
    refs = _steps(ref, [0.0, 0.0] + forces[:-D])
    assert [(i["x"][0], i["v"][0], i["load_pressure"][0]) for i in infos] == [(i["x"][0], i["v"][0], i["load_pressure"][0]) for i in refs]


def test_the_drift_grows_linearly_at_a_rate_drawn_per_episode():
    r = 2.5e-4
    env, p = _env(3, x_drift=r)
    env.reset(seed=SEED)
    rates = []
    for rng in env_generators(SEED, [0, 1, 2]):
        rng.random(2)
        rates.append(r * (2.0 * rng.random() - 1.0))
    rates = np.array(rates)
    assert np.all((np.abs(rates) <= r) & (rates != 0.0))
    dt = p.episode.dt
    for k, info in enumerate(_steps(env, [700.0] * 40), start=1):
        np.testing.assert_allclose(env.x_meas - info["x"], rates * k * dt, rtol=0, atol=1e-15)
        assert np.array_equal(env.v_meas, info["v"])


def test_the_sensor_streams_do_not_depend_on_how_the_envs_are_split():
    over = dict(x_noise=0.002, v_noise=0.001, x_drift=2.5e-4, sensor_latency=1, command_delay=1)
    whole, _ = _env(4, **over)
    whole.reset(seed=SEED)
    parts = []
    for off in (0, 2):
        e = ArrestingGearVectorEnv(2, whole.params, autoreset_mode="disabled", env_index_offset=off)
        e.reset(seed=SEED)
        parts.append(e)
    for f in (1800.0, 500.0, 1100.0):
        a = np.full((4, 1), 2.0 * f / 1800.0 - 1.0)
        obs = whole.step(a)[0]
        split = np.concatenate([e.step(a[:2])[0] for e in parts])
        assert np.array_equal(obs, split)


def test_autoreset_restarts_the_buffers_of_the_envs_that_ended():
    p = load_preset("towing", **{"scenario.sensor_latency": 2, "scenario.command_delay": 2, "episode.max_steps": 3})
    env = ArrestingGearVectorEnv(1, p)  # same-step autoreset
    env.reset(seed=SEED)
    fmax = p.drive.force_max
    for _ in range(3):
        _, _, _, trunc, info = env.step(np.full((1, 1), 1.0))
    assert trunc[0]
    assert (env.x_meas[0], env.v_meas[0]) == (2.5, 0.0)  # the new episode's start, not the old readings
    info = env.step(np.full((1, 1), 1.0))[4]
    assert info["force_cmd"][0] == 0.0  # the commands of the last episode do not carry over
    assert fmax == 1800.0


def test_closed_loop_hands_the_policy_what_the_sensors_read():
    seen = []

    def policy(x, v):
        seen.append((x.copy(), v.copy()))
        return np.full_like(x, 900.0)

    p = load_preset("towing", **{"scenario.x_noise": 0.01, "episode.max_steps": 4})
    out = run(p, policy, 2, seed=SEED)
    assert not np.array_equal(seen[1][0], out["x"][0])  # the reading, not the true x
    np.testing.assert_allclose(seen[1][0], out["x"][0], atol=0.06)  # within 6 sigma of it
    assert np.array_equal(seen[1][1], out["v"][0])  # no noise on v


@pytest.mark.parametrize("key,value,msg", [
    ("x_noise", -0.001, "must be >= 0"),
    ("v_noise", -1e-3, "must be >= 0"),
    ("x_drift", -1e-4, "must be >= 0"),
    ("sensor_latency", -1, "must be >= 0"),
    ("command_delay", 1.5, "expected an integer"),
])
def test_bad_sensor_values_are_refused_naming_the_key(key, value, msg):
    with pytest.raises(ConfigError, match=rf"env\.scenario\.{key}: {msg}"):
        load_preset("towing", **{f"scenario.{key}": value})


def test_a_late_reading_carries_the_noise_and_drift_of_the_step_it_was_taken_at_up_to_the_last_step():
    L, r, sx = 2, 2.5e-4, 0.002
    p = load_preset("towing", **{"scenario.sensor_latency": L, "scenario.x_drift": r, "scenario.x_noise": sx, "episode.max_steps": 6})
    env = ArrestingGearVectorEnv(1, p, autoreset_mode="disabled")
    env.reset(seed=SEED)
    rng = env_generators(SEED, [0])[0]
    rng.random(2)
    rate = r * (2.0 * rng.random() - 1.0)
    noise = rng.standard_normal((7, 2))
    xs = [2.5]
    for info in _steps(env, [1800.0] * 6):
        xs.append(info["x"][0])
        k = max(len(xs) - 1 - L, 0)
        assert env.x_meas[0] == pytest.approx(xs[k] + rate * k * 0.1 + sx * noise[k, 0], abs=1e-15)
    assert env.steps[0] == 6  # the last step of the episode reads its own sample, not a held one


def test_the_last_step_of_an_episode_reads_its_own_noise_sample():
    p = load_preset("towing", **{"scenario.x_noise": 0.002, "episode.max_steps": 4})
    env = ArrestingGearVectorEnv(1, p, autoreset_mode="disabled")
    env.reset(seed=SEED)
    rng = env_generators(SEED, [0])[0]
    rng.random(2)
    noise = rng.standard_normal((5, 2))
    for k, info in enumerate(_steps(env, [900.0] * 4), start=1):
        assert env.x_meas[0] == info["x"][0] + 0.002 * noise[k, 0]
