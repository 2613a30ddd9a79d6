"""Evaluation statistics count each episode up to its own end (closed_loop.run repeats an ended
episode's last values until the whole batch has ended)."""

from __future__ import annotations

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset
from envs.closed_loop import episode_returns, in_episode, run
from wsr_ppo.evaluation import episode_metrics, summarize

P = load_preset("towing")


def _true_returns(params, policy, state):
    """Step each episode alone to its end, summing its rewards."""
    out = []
    for x0, v0 in zip(state["x"], state["v"]):
        env = ArrestingGearVectorEnv(1, params, autoreset_mode="disabled")
        env.reset(seed=0, options={"state": {"x": np.array([x0]), "v": np.array([v0])}})
        total = 0.0
        for _ in range(params.episode.max_steps):
            f = policy(env.x, env.v)
            _, r, term, trunc, _ = env.step((2 * f / params.drive.force_max - 1)[:, None])
            total += float(r[0])
            if term[0] or trunc[0]:
                break
        out.append(total)
    return np.array(out)


def test_returns_of_episodes_of_different_lengths_are_summed_to_each_end():
    policy = lambda x, v: np.full(x.shape, 900.0)  # noqa: E731
    state = {"x": np.array([0.05, 2.5, 0.07]), "v": np.array([0.0, 0.0, 0.0])}  # docks at once, runs 100 s, docks at once
    out = run(P, policy, 3, state=state)
    assert out["done_step"][0] == 1 and out["done_step"][1] == 1000
    true = _true_returns(P, policy, state)
    np.testing.assert_allclose(episode_returns(out), true, rtol=1e-12)
    assert summarize(out, P)["return"] == pytest.approx(true.mean(), rel=1e-12)
    assert in_episode(out).sum(0).tolist() == out["done_step"].tolist()
    # the old sum over the whole (frozen) series was off by ~1000x the docked episodes' return
    assert abs(out["reward"].sum(0)[0] - true[0]) > 100 * abs(true[0])


def test_summary_counts_first_entry_when_episodes_run_on_after_docking():
    p = P.replace(**{"episode.terminate_on_success": False})
    out = run(p, lambda x, v: np.full(x.shape, 900.0), 1, state={"x": np.array([0.05]), "v": np.array([0.0])})
    s = summarize(out, p)
    assert s["success_rate"] == 1.0 and s["recovery_time_s"] == pytest.approx(0.1)  # in the box from the first step
    assert s["docked_rate"] == float(episode_metrics(out, p)["docked"][0])


def test_episode_metrics_stop_at_an_unsafe_exit():
    """An episode that leaves the safe range is frozen after its end while the other runs on; its
    return, energy and envelope share count only the steps it took."""
    p = P.replace(**{"episode.terminate_on_success": False, "episode.safe_x_min": -0.05})
    policy = lambda x, v: np.where(x < 2.0, 1800.0, 0.0)  # noqa: E731  env 0 pulls through the dock, env 1 drifts out slack
    out = run(p, policy, 2, state={"x": np.array([0.5, 2.5]), "v": np.array([0.0, 0.0])})
    assert 0 < out["done_step"][0] < 1000 and out["done_step"][1] == 1000
    m = episode_metrics(out, p)
    true = _true_returns(p, policy, {"x": [0.5, 2.5], "v": [0.0, 0.0]})
    np.testing.assert_allclose(m["return"], true, rtol=1e-12)
    from envs.reward import velocity_limit

    k = out["done_step"][0]
    x, v = out["x"][:k, 0], out["v"][:k, 0]
    assert m["envelope_time_share"][0] == pytest.approx(float((np.abs(v) > velocity_limit(x, p.reward)).mean()))
    frozen_share = float((np.abs(out["v"][:, 0]) > velocity_limit(out["x"][:, 0], p.reward)).mean())
    assert abs(m["envelope_time_share"][0] - frozen_share) > 0.01  # the frozen steps would change it
    energy_own = episode_metrics({k_: (a[:k] if isinstance(a, np.ndarray) and a.ndim == 2 else a) for k_, a in out.items()}, p)
    assert m["hydraulic_energy_J"][0] == pytest.approx(energy_own["hydraulic_energy_J"][0], rel=1e-12) and m["hydraulic_energy_J"][0] > 0
