"""The hybrid reward of paper 4.2 against hand-computed values."""

import math

import numpy as np
import pytest

from envs import load_preset
from envs import reward as R


@pytest.fixture
def rp():
    return load_preset("towing").reward


def test_velocity_envelope(rp):
    assert float(R.velocity_limit(2.5, rp)) == 0.05  # sqrt(0.05) = 0.22 clipped to v_max
    assert float(R.velocity_limit(0.05, rp)) == pytest.approx(math.sqrt(2 * 0.01 * 0.05))
    assert float(R.velocity_limit(0.0, rp)) == 0.006  # v_min floor
    assert float(R.velocity_limit(-0.05, rp)) == float(R.velocity_limit(0.05, rp))


def test_potential(rp):
    assert float(R.potential(0.0, rp)) == 200.0
    assert float(R.potential(1.25, rp)) == 100.0
    assert float(R.potential(-1.25, rp)) == 100.0
    assert float(R.potential(3.0, rp)) == 0.0


def test_terms_hand_computed(rp):
    # a step from x = 1.0 to x = 0.9 at v = -0.06 (0.01 above the 0.05 envelope)
    phi_prev = 200 * (1 - 1.0 / 2.5)
    base, pbrs, final, total, phi = R.reward_terms(np.array(phi_prev), np.array(0.9), np.array(-0.06),
                                                   np.array(False), np.array(False), rp)
    assert float(base) == pytest.approx(-5.0 * 0.9 - 100.0 * 0.01)
    assert float(pbrs) == pytest.approx(0.98 * 200 * (1 - 0.9 / 2.5) - 120.0)
    assert float(final) == 0.0
    assert float(total) == pytest.approx(float(base + pbrs))
    # success: |x| < 0.1 and |v| < 0.01 adds k4 = 150
    _, _, final, _, _ = R.reward_terms(np.array(195.0), np.array(0.05), np.array(-0.005), np.array(True), np.array(True), rp)
    assert float(final) == 150.0


def test_switches_remove_exactly_their_term():
    base_p = load_preset("towing").reward
    args = (np.array([120.0, 50.0]), np.array([0.9, 0.05]), np.array([-0.06, -0.005]), np.array([False, True]), np.array([False, True]))
    full = R.reward_terms(*args, base_p)
    for flag, k in (("use_base", 0), ("use_pbrs", 1), ("use_terminal", 2)):
        p = load_preset("towing", **{f"reward.{flag}": False}).reward
        off = R.reward_terms(*args, p)
        assert np.all(off[k] == 0.0)
        np.testing.assert_allclose(off[3], full[3] - full[k], rtol=0, atol=1e-12)


def test_pbrs_terminal_zero_option():
    # "zero": Phi = 0 at a terminal state only; "state" (the paper, default): Phi of the terminal state
    args = (np.array([190.0, 190.0]), np.array([0.05, 0.05]), np.array([0.0, 0.0]), np.array([True, False]), np.array([True, False]))
    phi = 200.0 * (1 - 0.05 / 2.5)
    p = load_preset("towing", **{"reward.pbrs_terminal": "zero"}).reward
    _, pbrs, _, _, phi_new = R.reward_terms(*args, p)
    np.testing.assert_allclose(pbrs, [-190.0, 0.98 * phi - 190.0])
    np.testing.assert_allclose(phi_new, [phi, phi])  # what the next step starts from is still Phi(x)
    _, pbrs, _, _, _ = R.reward_terms(*args, load_preset("towing").reward)
    np.testing.assert_allclose(pbrs, [0.98 * phi - 190.0] * 2)


def test_base_penalty_reads_x_unless_given_another_position_and_the_overshoot_term():
    rp = load_preset("towing").reward
    x, v = np.array([0.9, -0.3]), np.array([-0.06, 0.0])
    np.testing.assert_allclose(R.base_penalty(x, v, rp), R.base_penalty(x, v, rp, x))
    np.testing.assert_allclose(R.base_penalty(x, v, rp), [-5.0 * 0.9 - 100.0 * 0.01, -5.0 * 0.3])
    np.testing.assert_allclose(R.base_penalty(x, v, rp, np.array([0.4, 0.2])), [-5.0 * 0.4 - 100.0 * 0.01, -5.0 * 0.2])
    over = load_preset("towing", **{"reward.k_overshoot": 20.0}).reward  # 20 per m of the read position past the dock
    np.testing.assert_allclose(R.base_penalty(x, v, over), [-5.0 * 0.9 - 100.0 * 0.01, -5.0 * 0.3 - 20.0 * 0.3])


def test_env_reward_is_the_sum_of_its_terms(run):
    out = run(load_preset("towing"), np.full(200, 900.0))
    np.testing.assert_allclose(out["reward"], out["r_base"] + out["r_pbrs"] + out["r_final"], atol=1e-12)
    # PBRS telescopes: sum_t gamma Phi(x_t) - Phi(x_{t-1}) over the episode so far
    phi = R.potential(np.concatenate([[2.5], out["x"][:, 0]]), load_preset("towing").reward)
    np.testing.assert_allclose(out["r_pbrs"][:, 0], 0.98 * phi[1:] - phi[:-1], atol=1e-12)


def test_run_on_episodes_pay_k4_on_every_step_in_the_box_not_only_at_the_end():
    """experiment=docking (episodes run on after docking, k4 = 3): the in-box reward is paid per step,
    also when the UUV leaves the box and comes back; `terminated` plays no part in it."""
    p = load_preset("towing", **{"reward.k4": 3.0, "episode.terminate_on_success": False}).reward
    success = np.array([False, True, True, False, True, True])
    x = np.where(success, 0.05, 0.2)
    _, _, final, total, _ = R.reward_terms(np.zeros(6), x, np.zeros(6), success, np.zeros(6, dtype=bool), p)
    assert final.tolist() == [0.0, 3.0, 3.0, 0.0, 3.0, 3.0]
    base, pbrs, _, _, _ = R.reward_terms(np.zeros(6), x, np.zeros(6), success, np.zeros(6, dtype=bool), p)
    np.testing.assert_array_equal(total, base + pbrs + final)

    # in the env: a UUV put at rest inside the box drifts out under its 100 N thrust margin with no
    # tension (about 21 s), then is pulled back in; every step in the box pays k4, none outside
    from envs import ArrestingGearVectorEnv

    q = load_preset("towing", **{"reward.k4": 3.0, "episode.terminate_on_success": False, "drive.model": "ideal"})
    env = ArrestingGearVectorEnv(1, q, autoreset_mode="disabled")
    env.reset(seed=0, options={"state": {"x": 0.06, "v": 0.0}})
    inside, finals, entries = [], [], 0
    for t in range(900):
        a = -1.0 if (t < 250 or env.x[0] < 0.07) else 1.0  # slack until it has left the box, then 1800 N while beyond 0.07 m
        _, _, term, _, info = env.step(np.array([[a]]))
        assert not term[0]
        inside.append(bool(info["success"][0]))
        finals.append(float(info["r_final"][0]))
        entries += int(len(inside) > 1 and inside[-1] and not inside[-2])
    assert entries >= 1 and not all(inside) and sum(inside) > 10  # in, out and back in again
    assert finals == [3.0 if s else 0.0 for s in inside]
