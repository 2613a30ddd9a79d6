"""Evaluation statistics count each episode up to its own end (closed_loop.run repeats an ended
episode's last values until the whole batch has ended)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from envs import ArrestingGearVectorEnv, load_preset
from envs.closed_loop import episode_returns, in_episode, run
from wsr_ppo.analysis.evaluation import METRICS, episode_metrics, summarize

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


class _Recorder:
    """An actor that records the observations it is given and returns fixed actions."""

    def __init__(self, action: float):
        self.seen, self.action = [], action

    def act(self, obs, deterministic=False, generator=None):
        import torch

        self.seen.append(obs.clone())
        return torch.full((obs.shape[0], 1), self.action), None

    def mu(self, obs):  # the deterministic policy reads the mean alone
        return self.act(obs, True)[0]


def test_the_evaluation_policy_sees_exactly_the_environments_observation():
    # x_max = 2.5 m and v_max = 0.05 m/s differ by 50x: a swapped scaling shows at once
    from wsr_ppo.analysis.evaluation import force_policy

    env = ArrestingGearVectorEnv(3, P, autoreset_mode="disabled")
    obs, _ = env.reset(seed=0, options={"state": {"x": np.array([2.5, 0.4, -0.1]), "v": np.array([0.0, -0.03, 0.02])}})
    actor = _Recorder(0.5)
    force = force_policy(actor, P)(env.x, env.v)
    np.testing.assert_array_equal(actor.seen[0].numpy(), obs)
    np.testing.assert_allclose(force, 1.5 * 900.0)  # (a + 1) / 2 F_max
    for _ in range(5):  # and along a trajectory
        obs, *_ = env.step(np.full((3, 1), 0.5))
        force_policy(actor, P)(env.x, env.v)
        np.testing.assert_array_equal(actor.seen[-1].numpy(), obs)
    assert force_policy(_Recorder(4.0), P)(env.x, env.v).tolist() == [1800.0] * 3  # clipped like the env's action


def test_the_summary_of_a_batch_equals_hand_computation():
    # env 0 docks at once, env 1 drifts 100 s at a constant force, env 2 pulls hard through the envelope and docks late
    from envs.reward import velocity_limit

    state = {"x": np.array([0.05, 2.5, 1.5]), "v": np.array([0.0, 0.0, -0.04])}
    force = np.array([900.0, 300.0, 1800.0])
    out = run(P, lambda x, v: force, 3, state=state)
    s = summarize(out, P)
    T = out["x"].shape[0]
    box = (np.abs(out["x"]) < 0.1) & (np.abs(out["v"]) < 0.01)
    ok = box.any(0)
    first = [(int(np.argmax(box[:, i])) + 1) * 0.1 for i in range(3) if ok[i]]
    assert ok.tolist()[:2] == [True, False] and T == 1000
    expect = {
        "episodes": 3, "success_rate": float(ok.mean()), "recovery_time_s": float(np.mean(first)), "docked_rate": float(episode_metrics(out, P)["docked"].mean()),
        "return": float(np.mean([_true_returns(P, lambda x, v, f=f: np.full(x.shape, f), {"x": [x0], "v": [v0]})[0]
                                 for f, x0, v0 in zip(force, state["x"], state["v"])])),
        "peak_speed_mps": float(np.abs(out["v"]).max()), "peak_force_N": 1800.0,
        "envelope_excess_mps": float(max(0.0, (np.abs(out["v"]) - velocity_limit(out["x"], P.reward)).max())),
        "final_abs_x_m": float(np.abs(out["x"][-1]).mean()),
    }
    assert list(s) == list(expect)
    for k, v in expect.items():
        assert s[k] == pytest.approx(v, rel=1e-12), k
    assert s["recovery_time_s"] > 0.1 and s["envelope_excess_mps"] > 0.0
    none = summarize(run(P, lambda x, v: np.full(x.shape, 300.0), 2), P)  # nobody docks: no recovery time
    assert none["success_rate"] == 0.0 and math.isnan(none["recovery_time_s"])


def test_the_stochastic_force_policy_samples_from_the_given_generator_and_the_default_is_deterministic():
    import torch

    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.algos.networks import Actor

    torch.manual_seed(0)
    actor = Actor(log_std_init=0.5)
    x, v = np.array([2.5, 0.3, 0.05]), np.array([0.0, -0.03, 0.004])
    obs = torch.tensor(np.stack((x / 2.5, v / 0.05), axis=1), dtype=torch.float32)
    with torch.no_grad():
        mu = actor.mu(obs)[:, 0]
        u = mu + np.exp(0.5) * torch.randn((3, 1), generator=torch.Generator().manual_seed(3))[:, 0]
    sto = force_policy(actor, P, False, torch.Generator().manual_seed(3))(x, v)
    np.testing.assert_allclose(sto, (np.clip(u.numpy(), -1, 1) + 1) * 900.0, rtol=1e-6)
    np.testing.assert_allclose(force_policy(actor, P)(x, v), (np.clip(mu.numpy(), -1, 1) + 1) * 900.0, rtol=1e-6)
    assert force_policy(_Recorder(-4.0), P)(x, v).tolist() == [0.0] * 3  # clipped below too


def test_evaluate_runs_the_deterministic_and_the_stochastic_policy_on_the_seeded_draws():
    import torch

    from wsr_ppo.analysis.evaluation import evaluate, force_policy
    from wsr_ppo.algos.networks import Actor

    p = load_preset("towing", **{"episode.max_steps": 30, "scenario.x0_range": 0.5})
    torch.manual_seed(0)
    actor = Actor(log_std_init=0.5)
    det, sto, traj = evaluate(actor, p, 3, seed=9)
    ref = run(p, force_policy(actor, p, True), 3, seed=9)
    np.testing.assert_array_equal(traj["x"], ref["x"])
    same = lambda a, b: json.dumps(a) == json.dumps(b)  # noqa: E731  nan-safe
    assert same(det, summarize(ref, p))
    ref_sto = run(p, force_policy(actor, p, False, torch.Generator().manual_seed(9)), 3, seed=9)
    assert same(sto, summarize(ref_sto, p)) and not same(sto, det)
    assert traj["x"][0].tolist() != [traj["x"][0, 0]] * 3  # the draws of seed 9, not the nominal start


def test_fmt_time_says_none_where_an_episode_never_docked():
    from wsr_ppo.analysis.evaluation import NO_RECOVERY, fmt_time

    assert fmt_time(81.44) == "81.4 s" and fmt_time(float("nan")) == NO_RECOVERY == "none"
    assert fmt_time(float("inf")) == "none" and fmt_time(None) == "none"


def _synthetic():
    """Five episodes of four steps, made up so that every metric has a hand value; x = 0.1 m and
    v = 0.01 m/s exactly are outside the (open) box, |v| = 0.05 m/s at x = 2 m is on the envelope."""
    x = np.array([[2.0, 0.1, 0.05, 0.0, 0.5],
                  [0.05, 0.05, -0.2, 0.0, 0.4],
                  [0.2, 0.05, -0.3, 0.0, 0.3],
                  [0.05, 0.05, -0.3, 0.0, 0.05]])
    v = np.array([[-0.05, 0.0, -0.005, 0.0, -0.2],
                  [-0.005, 0.01, -0.02, 0.0, -0.01],
                  [0.01, 0.0, 0.0, 0.0, -0.01],
                  [0.0, 0.0, 0.0, 0.0, 0.0]])
    force = np.array([[100.0, 200.0, 300.0, 0.0, 1800.0], [400.0, 200.0, 0.0, 0.0, 900.0],
                      [0.0, 250.0, 0.0, 0.0, 900.0], [50.0, 250.0, 0.0, 0.0, 0.0]])
    pressure = np.array([[1e6, 2e6, -1e6, 0.0, 3e6], [2e6, 1e6, 1e6, 0.0, 1e6],
                         [1e6, 1e6, 1e6, 0.0, 1e6], [1e6, 1e6, 1e6, 0.0, 1e6]])
    reward = np.arange(20.0).reshape(4, 5)
    done = np.array([-1, -1, 2, -1, -1])  # episode 2 left the safe range at step 2 (frozen after)
    return {"x": x, "v": v, "force_cmd": force, "load_pressure": pressure, "reward": reward, "done_step": done}


@pytest.mark.parametrize("half_span", [1.0, 3.0])  # the towing preset's L, and one where L^2 != L
def test_episode_metrics_of_a_made_up_batch_equal_hand_computation(half_span):
    from envs.reward import velocity_limit

    out = _synthetic()
    p = P.replace(**{"geometry.half_span": half_span})
    m = episode_metrics(out, p)
    assert list(m) == list(METRICS)
    x, v = out["x"], out["v"]
    inf = np.inf
    # box per step: ep0 steps 1, 3; ep1 steps 2, 3 (x = 0.1, then v = 0.01 are outside); ep2 step 0;
    # ep3 always; ep4 only the last step
    np.testing.assert_array_equal(m["success"], [True, True, True, True, True])
    np.testing.assert_array_equal(m["docked"], [True, True, False, True, True])
    np.testing.assert_allclose(m["first_entry_s"], [0.2, 0.3, 0.1, 0.1, 0.4])
    np.testing.assert_allclose(m["recovery_time_s"], [0.4, 0.3, inf, 0.1, 0.4])
    np.testing.assert_allclose(m["overshoot_m"], [0.0, 0.0, 0.3, 0.0, 0.0])
    np.testing.assert_allclose(m["peak_speed_mps"], [0.05, 0.01, 0.02, 0.0, 0.2])
    lim = velocity_limit(x, p.reward)
    own = np.array([[1, 1, 1, 1, 1], [1, 1, 1, 1, 1], [1, 1, 0, 1, 1], [1, 1, 0, 1, 1]], dtype=bool)
    share = [sum(abs(v[t, i]) > lim[t, i] for t in range(4) if own[t, i]) / own[:, i].sum() for i in range(5)]
    np.testing.assert_allclose(m["envelope_time_share"], share)
    assert share[0] == 0.0 and abs(v[0, 0]) == lim[0, 0]  # on the envelope is not above it
    assert share[4] == 0.25  # ep4 starts at 0.2 m/s, above the 0.1 m/s envelope at 0.5 m
    np.testing.assert_allclose(m["envelope_excess_mps"], [max(abs(v[t, i]) - lim[t, i] for t in range(4)) for i in range(5)])
    np.testing.assert_allclose(m["peak_force_N"], [400.0, 250.0, 300.0, 0.0, 1800.0])
    np.testing.assert_allclose(m["force_tv_N"], [300 + 400 + 50, 0 + 50 + 0, 300, 0, 900 + 0 + 900])
    np.testing.assert_allclose(m["force_max_step_N"], [400.0, 50.0, 300.0, 0.0, 900.0])
    L, d = p.geometry.half_span, p.drive
    energy = []
    for i in range(5):
        e = 0.0
        for t in range(4):
            if own[t, i]:
                w = -x[t, i] / math.sqrt(L * L + x[t, i] ** 2) * v[t, i]  # reel-in speed [m/s]
                e += 2.0 * max(out["load_pressure"][t, i] * d.D_m * w / d.drum_radius, 0.0) * 0.1
        energy.append(e)
    np.testing.assert_allclose(m["hydraulic_energy_J"], energy, rtol=1e-12)
    assert energy[0] > 0 and energy[2] == 0.0  # ep2 pays out against a negative pressure: no work counted
    np.testing.assert_allclose(m["final_abs_x_m"], [0.05, 0.05, 0.3, 0.0, 0.05])
    np.testing.assert_allclose(m["final_abs_v_mps"], [0.0, 0.0, 0.0, 0.0, 0.0])
    r = out["reward"]  # summed up to the first entry (inclusive), own steps only
    np.testing.assert_allclose(m["return"], [r[0, 0] + r[1, 0], r[0, 1] + r[1, 1] + r[2, 1], r[0, 2], r[0, 3], r[:, 4].sum()])


def test_docked_with_a_rest_tolerance_needs_the_speed_strictly_below_it_at_the_end():
    out = _synthetic()
    out["v"] = out["v"].copy()
    out["v"][-1] = [0.0005, 0.001, 0.0, 0.0, -0.002]  # ep1 exactly at the tolerance; ep4 in the box but still moving
    np.testing.assert_array_equal(episode_metrics(out, P)["docked"], [True, True, False, True, True])  # the box alone
    np.testing.assert_array_equal(episode_metrics(out, P, rest_v_tol=0.001)["docked"], [True, False, False, True, False])


def test_episode_metrics_of_one_and_two_steps():
    out = {k: a[:1] if isinstance(a, np.ndarray) and a.ndim == 2 else a for k, a in _synthetic().items()}
    m = episode_metrics(out, P)
    np.testing.assert_allclose(m["force_tv_N"], 0.0)
    np.testing.assert_allclose(m["force_max_step_N"], 0.0)
    out2 = {k: a[:2] if isinstance(a, np.ndarray) and a.ndim == 2 else a for k, a in _synthetic().items()}
    np.testing.assert_allclose(episode_metrics(out2, P)["force_tv_N"], [300.0, 0.0, 300.0, 0.0, 900.0])


@pytest.mark.filterwarnings("error")
def test_a_summary_without_a_success_has_no_recovery_time_and_warns_nothing():
    none = summarize(run(P, lambda x, v: np.full(x.shape, 300.0), 2, steps=20), P)
    assert none["success_rate"] == 0.0 and math.isnan(none["recovery_time_s"])


def test_episode_rows_name_where_each_episode_left_the_envelope_and_its_drawn_constants():
    """Three starts, a constant 900 N: at 0.06 m/s from x = 0.1 m the UUV is above the envelope
    (sqrt(2 a_p 0.1) = 0.0447 m/s) from the first step, so its largest excess is near its start."""
    from wsr_ppo.analysis.compare import breach_correlations, episode_rows
    from envs.reward import velocity_limit

    p = P.replace(**{"episode.max_steps": 30, "episode.terminate_on_success": False, "scenario.perturb": {"uuv.mass": 0.1}})
    state = {"x": np.array([2.5, 0.1, 1.0]), "v": np.array([0.0, -0.06, 0.0])}
    out = run(p, lambda x, v: np.full(x.shape, 900.0), 3, seed=7, state=state)
    rows = episode_rows(out, p, seed=7)
    assert [r["kept_envelope"] for r in rows] == [True, False, True]
    excess = np.abs(out["v"][:, 1]) - velocity_limit(out["x"][:, 1], p.reward)
    t = int(np.argmax(excess))
    assert rows[1]["worst_excess_x_m"] == out["x"][t, 1] and rows[1]["worst_excess_t_s"] == pytest.approx((t + 1) * 0.1)
    assert rows[1]["envelope_excess_mps"] == pytest.approx(excess.max())
    env = ArrestingGearVectorEnv(3, p, autoreset_mode="disabled")
    env.reset(seed=7)
    assert [r["uuv.mass"] for r in rows] == env.values["uuv.mass"].tolist() and "hydro.thrust" not in rows[0]  # drawn, and only those
    # the correlation by hand: "left" = (0, 1, 0) against the masses
    m = env.values["uuv.mass"]
    left = np.array([0.0, 1.0, 0.0])
    want = ((m - m.mean()) * (left - left.mean())).sum() / np.sqrt(((m - m.mean()) ** 2).sum() * ((left - left.mean()) ** 2).sum())
    assert breach_correlations(rows)["uuv.mass"] == pytest.approx(want)
    assert breach_correlations([{**r, "kept_envelope": True} for r in rows]) == {}  # none left it: nothing to correlate
