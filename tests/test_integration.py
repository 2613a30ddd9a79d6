"""The batched simulator's discretisation against a fine-step RK4 reference."""

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset
from envs.reference import simulate

rng = np.random.default_rng(11)
PROFILES = {
    "constant_800N": np.full(1000, 800.0),
    "constant_1800N": np.full(1000, 1800.0),
    "ramp_down": np.concatenate([np.full(300, 900.0), np.linspace(900, 300, 400), np.full(300, 500.0)]),
    "random_2s_holds": np.repeat(rng.uniform(0, 1800, 50), 20),
}


def _env_x(p, forces):
    env = ArrestingGearVectorEnv(1, p, autoreset_mode="disabled")
    env.reset(seed=0)
    xs = []
    for f in forces:
        _, _, _, _, info = env.step(np.array([[2 * f / p.drive.force_max - 1]]))
        xs.append(info["x"][0])
    return np.array(xs)


@pytest.mark.slow
@pytest.mark.parametrize("name", PROFILES)
@pytest.mark.parametrize("preset", ["towing", "literal"])
def test_position_error_under_1cm_over_100s(name, preset):
    p = load_preset(preset)
    forces = PROFILES[name]
    x_ref, _ = simulate(p, forces, h_fine=1e-3)
    assert np.max(np.abs(_env_x(p, forces) - x_ref)) < 0.01  # measured: 0.2-0.3 mm towing, <= 1.0 mm literal


@pytest.mark.slow
def test_reference_is_converged():
    """The 1 ms RK4 reference against a step 4 x finer, over 50 s of 2 s force holds: measured (2026-12-23)
    2.2e-10 m apart (5e-4: 1.9e-10). The 50 us step of the issue is no closer: 3.0e-9 m from 1 ms and from
    0.25 ms, the round-off of 10^6 steps, in 5 x the time of this test."""
    p = load_preset("towing")
    forces = PROFILES["random_2s_holds"][:500]
    x1, _ = simulate(p, forces, h_fine=1e-3)
    x2, _ = simulate(p, forces, h_fine=2.5e-4)
    assert np.max(np.abs(x1 - x2)) < 1e-8
