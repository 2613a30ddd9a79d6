"""The trackers' command shaping (wsr_ppo.controllers.envelope.CommandShaper): full drive within ``hold``
of the dock and a ramp of at most ``slew`` on the set-point, both off by default."""

from __future__ import annotations

import numpy as np
import pytest

from envs import ConfigError, load_preset
from envs.closed_loop import run
from wsr_ppo import controllers
from wsr_ppo.analysis.evaluation import episode_metrics
from wsr_ppo.controllers.envelope import CommandShaper

P = load_preset("towing").replace(**{"episode.max_steps": 2000, "episode.terminate_on_success": False})  # 200 s
FMAX = P.drive.force_max  # 1800 N
DT = P.episode.dt         # 0.1 s


def test_the_slew_limits_each_step_to_slew_times_dt_and_the_first_step_is_free():
    shape = CommandShaper(P, slew=500.0)  # 50 N per step
    x = np.array([1.0, 1.0])
    got = [shape(np.array(f, dtype=float), x) for f in ([1800.0, 0.0], [0.0, 0.0], [0.0, 120.0], [1780.0, 20.0])]
    np.testing.assert_allclose(got, [[1800.0, 0.0], [1750.0, 0.0], [1700.0, 50.0], [1750.0, 20.0]], rtol=0, atol=1e-9)
    shape.reset()  # a new episode: its first command is free again
    np.testing.assert_array_equal(shape(np.array([0.0, 900.0]), x), [0.0, 900.0])


def test_within_hold_of_the_dock_the_command_is_the_full_drive_ramped_by_the_slew():
    shape = CommandShaper(P, slew=1000.0, hold=0.1)  # 100 N per step
    f = np.array([300.0, 300.0, 300.0])
    np.testing.assert_array_equal(shape(f, np.array([0.5, 0.1, 0.05])), [300.0, 300.0, FMAX])  # x < hold only
    np.testing.assert_allclose(shape(np.zeros(3), np.array([0.5, 0.09, -0.01])), [200.0, 400.0, FMAX], rtol=0, atol=1e-9)


def test_off_by_default_the_command_passes_unchanged():
    shape = CommandShaper(P)
    f = np.array([0.0, 1800.0, 37.5])
    assert not shape.on and shape(f, np.zeros(3)) is f
    assert CommandShaper(P, hold=0.2).on and CommandShaper(P, slew=np.array([np.inf, 100.0])).on


@pytest.mark.parametrize("kind", ["envelope", "envelope_load_cell"])
def test_a_shaped_tracker_never_steps_more_than_slew_times_dt_and_unshaped_it_is_as_before(kind):
    plain = {"kind": kind, "margin": 0.9, "k": 0.1}
    a = run(P, controllers.make(plain, P), 1)
    b = run(P, controllers.make({**plain, "slew": np.inf, "hold": 0.0}, P), 1)
    for key in ("force_cmd", "x", "v"):
        np.testing.assert_array_equal(a[key], b[key])  # the defaults: bitwise the tracker without the switches
    c = run(P, controllers.make({**plain, "slew": 500.0, "hold": 0.1}, P), 1)
    step = np.abs(np.diff(c["force_cmd"][:, 0]))
    assert step.max() <= 50.0 + 1e-6 < np.abs(np.diff(a["force_cmd"][:, 0])).max()
    m_a, m_c = (episode_metrics(o, P, 0.001) for o in (a, c))
    assert m_c["docked"][0] and m_c["force_tv_N"][0] < 0.8 * m_a["force_tv_N"][0]  # the drive cut and slam near the dock gone
    near = (c["x"][:, 0] < 0.1) & (np.arange(len(step) + 1) > np.argmax(c["x"][:, 0] < 0.1) + FMAX / 50.0)
    assert near.any() and np.all(c["force_cmd"][near, 0] == FMAX)  # within hold, once ramped: full drive


def test_slew_and_hold_are_checked_by_name():
    for bad, key in (({"slew": 0.0}, "slew"), ({"slew": -5.0}, "slew"), ({"hold": -0.1}, "hold")):
        for kind in ("envelope", "envelope_load_cell"):
            with pytest.raises(ConfigError, match=rf"^x\.{key}: must be"):
                controllers.make({"kind": kind, **bad}, P, "x")
