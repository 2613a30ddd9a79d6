"""What training and evaluation log, checked against episodes stepped by hand, on a scenario whose
episodes end at different steps: some dock (at once or later), some leave the safe range, the rest
are truncated. Scripted actions (one per environment) make the episodes known in advance."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
import torch

from envs import ArrestingGearVectorEnv, load_preset
from envs.closed_loop import recovery_time, run
from test_trainer import _tb_scalars, smoke
from wsr_ppo.analysis.evaluation import episode_metrics, summarize
from wsr_ppo.algos.networks import Actor
from wsr_ppo.run.train import iteration_seed, train

B, T = 8, 60
ACTIONS = np.linspace(-1.0, 1.0, B)  # env b always commands (ACTIONS[b] + 1) / 2 F_max
#: near the dock, wide draws, a large success box and a close safe limit past the dock
ENV = {"episode.max_steps": T, "episode.x0": 0.3, "scenario.x0_range": 0.3, "scenario.v0_range": 0.06,
       "episode.success_x_tol": 0.2, "episode.success_v_tol": 0.03, "episode.safe_x_min": -0.2}
#: (episodes end at success, training seed): seeds searched so that both iterations mix the endings
CASES = [(True, 172), (False, 15)]


def _by_hand(p, seed: int) -> list[dict]:
    """Each environment stepped alone (its global index as offset) to the end of its episode."""
    out = []
    for b in range(B):
        env = ArrestingGearVectorEnv(1, p, autoreset_mode="disabled", env_index_offset=b)
        env.reset(seed=seed)
        ret, first, n = 0.0, 0, 0
        while True:
            _, r, term, trunc, info = env.step(np.array([[ACTIONS[b]]]))
            n += 1
            ret += float(r[0])
            if info["success"][0] and not first:
                first = n
            if term[0] or trunc[0]:
                break
        unsafe = bool(term[0]) and not info["success"][0]
        out.append({"return": ret, "length": n, "success": first > 0, "first": first, "unsafe": unsafe, "truncated": bool(trunc[0])})
    return out


def _scripted_sample(self, obs, generator=None):
    return torch.from_numpy(ACTIONS.astype(np.float32))[:, None]


@pytest.mark.slow
@pytest.mark.parametrize("terminate,seed", CASES)
def test_training_logs_every_count_time_and_return_as_computed_by_hand(tmp_path, monkeypatch, terminate, seed):
    monkeypatch.setattr(Actor, "sample", _scripted_sample)
    env = {**ENV, "episode.terminate_on_success": terminate}
    c = smoke(tmp_path, "run", f"seed={seed}", f"algo.batch_episodes={B}", f"total_episodes={2 * B}", f"eval.episodes={B}",
              *(f"env.{k}={v}" for k, v in env.items()))
    train(c)
    p = load_preset("towing", **env)
    rows = list(csv.DictReader(open(tmp_path / "run" / "episodes.csv", newline="")))
    its = list(csv.DictReader(open(tmp_path / "run" / "iterations.csv", newline="")))
    assert len(rows) == 2 * B and len(its) == 2
    steps = 0
    for it in range(2):
        hand = _by_hand(p, iteration_seed(seed, it))
        kinds = {("success" if h["success"] and terminate else "unsafe" if h["unsafe"] else "truncated") for h in hand}
        assert kinds == {"success", "unsafe", "truncated"} if terminate else kinds == {"unsafe", "truncated"}
        assert len({h["length"] for h in hand}) >= (3 if terminate else 2)  # the batch's episodes end at different steps
        for b, h in enumerate(hand):
            r = rows[it * B + b]
            assert (int(r["episode"]), int(r["iteration"]), int(r["env"])) == (it * B + b, it, b)
            assert int(r["length"]) == h["length"] and (r["success"] == "True") == h["success"]
            assert float(r["return"]) == pytest.approx(h["return"], rel=1e-9, abs=1e-9)
            assert (r["recovery_time"] == "") == (not h["success"])
            if h["success"]:  # the first entry into the box [s]
                assert float(r["recovery_time"]) == pytest.approx(h["first"] * 0.1, rel=1e-12)
        m = its[it]
        steps += sum(h["length"] for h in hand)
        rets = [h["return"] for h in hand]
        rec = [h["first"] * 0.1 for h in hand if h["success"]]
        assert int(m["episodes"]) == (it + 1) * B and int(float(m["charts/env_steps"])) == steps
        assert float(m["charts/episodic_return"]) == pytest.approx(np.mean(rets), rel=1e-9)
        assert float(m["charts/episodic_return_min"]) == pytest.approx(min(rets), rel=1e-9)
        assert float(m["charts/episodic_return_max"]) == pytest.approx(max(rets), rel=1e-9)
        assert float(m["charts/episodic_length"]) == pytest.approx(np.mean([h["length"] for h in hand]))
        assert float(m["charts/success_rate"]) == pytest.approx(np.mean([h["success"] for h in hand]))
        assert float(m["charts/recovery_time"]) == pytest.approx(np.mean(rec)) if rec else math.isnan(float(m["charts/recovery_time"]))
    # TensorBoard holds the same values at the same x (episodes completed)
    for tag in ("charts/episodic_return", "charts/episodic_length", "charts/success_rate", "charts/recovery_time",
                "charts/env_steps", "losses/value_loss", "losses/approx_kl", "losses/explained_variance", "charts/policy_std"):
        tb = _tb_scalars(tmp_path / "run", tag)
        assert [step for step, _ in tb] == [B, 2 * B], tag
        np.testing.assert_allclose([v for _, v in tb], [float(m[tag]) for m in its], rtol=1e-6, err_msg=tag)


@pytest.mark.parametrize("terminate,seed", CASES)
def test_evaluation_statistics_equal_hand_computation(terminate, seed):
    p = load_preset("towing", **{**ENV, "episode.terminate_on_success": terminate})
    forces = (ACTIONS + 1.0) * 0.5 * p.drive.force_max
    out = run(p, lambda x, v: forces, B, seed=seed)
    hand = _by_hand(p, seed)
    assert {h["length"] for h in hand} == set(out["done_step"].tolist()) and len({h["length"] for h in hand}) >= 2
    m, s = episode_metrics(out, p), summarize(out, p)
    ok = np.array([h["success"] for h in hand])
    first_s = np.array([h["first"] * 0.1 if h["success"] else np.inf for h in hand])
    np.testing.assert_array_equal(m["success"], ok)
    np.testing.assert_allclose(m["first_entry_s"], first_s)
    assert s["success_rate"] == pytest.approx(ok.mean()) and 0 < ok.mean() < 1
    assert s["recovery_time_s"] == pytest.approx(first_s[ok].mean())
    assert s["return"] == pytest.approx(np.mean([h["return"] for h in hand]), rel=1e-9)
    if terminate:  # each episode ends at its first success: the time of success is its end
        np.testing.assert_allclose(recovery_time(out, 0.1), first_s)
        np.testing.assert_allclose(m["return"], [h["return"] for h in hand], rtol=1e-9)


# ----------------------------------------------------------------------------- the fast tier
class _ScriptedBackend:
    """A backend whose environments report a made-up script: per step t (1-based) and env b,
    (reward, terminated, truncated, success, cost); after an env's episode ended it keeps writing
    (as an autoreset env would), which the collector must not count."""

    def __init__(self, script):
        from wsr_ppo.rollout.worker import ROWS

        self.script, self.t = script, 0
        self.block = np.zeros((len(ROWS), len(script[0])))

    def reset(self, seed):
        self.t = 0

    def step(self):
        from wsr_ppo.rollout.worker import ROW

        row = self.script[self.t]
        self.t += 1
        for b, (rew, term, trunc, succ, cost) in enumerate(row):
            for name, v in (("reward", rew), ("terminated", term), ("truncated", trunc), ("success", succ), ("cost", cost),
                            ("r_base", rew / 2), ("r_pbrs", rew / 4), ("r_final", rew / 4), ("obs_x", 0.1 * self.t), ("obs_v", 0.0)):
                self.block[ROW[name], b] = v


#: env 0 enters the box at step 2, stays in it (running on) and ends at step 3; what it writes
#: at steps 4-5 is the next episode's. Env 1 leaves the safe range at step 5 (terminated,
#: never in the box); env 2 is truncated at step 4 after passing through the box at step 3.
SCRIPT = [
    [(1.0, 0, 0, 0, 0.5), (10.0, 0, 0, 0, 0.0), (-1.0, 0, 0, 0, 1.0)],
    [(2.0, 0, 0, 1, 0.0), (20.0, 0, 0, 0, 2.0), (-2.0, 0, 0, 0, 0.0)],
    [(3.0, 1, 0, 1, 0.0), (30.0, 0, 0, 0, 0.0), (-3.0, 0, 0, 1, 0.0)],
    [(100.0, 0, 0, 1, 9.0), (40.0, 0, 0, 0, 0.0), (-4.0, 0, 1, 0, 0.0)],
    [(100.0, 0, 0, 1, 9.0), (50.0, 1, 0, 0, 3.0), (9.0, 0, 0, 1, 9.0)],
]


class _ZeroActor:
    def sample(self, obs, generator=None):
        return torch.zeros(obs.shape[0], 1)


def _scripted_rollout():
    from wsr_ppo.rollout.episodes import Collector

    return Collector(_ScriptedBackend(SCRIPT), max_steps=5).collect(_ZeroActor(), 0, torch.Generator())


def test_a_made_up_batch_is_counted_by_hand():
    ro = _scripted_rollout()
    assert ro.lengths.tolist() == [3, 5, 4]
    assert all(t.dtype == torch.float32 for t in (ro.actions, ro.obs, ro.rewards, ro.costs)) and ro.obs.shape == (6, 3, 2)
    assert ro.returns.tolist() == [6.0, 150.0, -10.0]  # env 0's steps 4-5 (100 each) are the next episode's
    assert ro.success.tolist() == [True, False, True]  # success is the box, not `terminated` (env 1 terminated outside it)
    assert ro.first_success.tolist() == [2, 0, 3]  # the step that reached the box, 1-based
    assert ro.cost_returns.tolist() == [0.5, 5.0, 1.0]
    assert ro.parts["r_base"].tolist() == [3.0, 75.0, -5.0]
    assert ro.valid.numpy().astype(int).T.tolist() == [[1, 1, 1, 0, 0], [1, 1, 1, 1, 1], [1, 1, 1, 1, 0]]
    assert ro.rewards[3:, 0].tolist() == [0.0, 0.0] and ro.costs[4, 2].item() == 0.0  # masked past each end
    assert ro.terminated[:, 1].tolist() == [False] * 4 + [True] and ro.truncated[:, 2].tolist() == [False] * 3 + [True, False]


def test_a_batch_whose_episodes_outlast_the_collector_is_refused_naming_them():
    from wsr_ppo.rollout.episodes import Collector

    with pytest.raises(RuntimeError, match=r"^environments \[1, 2\] did not end within 3 steps \(env\.episode\.max_steps\)$"):
        Collector(_ScriptedBackend(SCRIPT), max_steps=3).collect(_ZeroActor(), 0, torch.Generator())  # env 0 ends at step 3, 1 and 2 later


def test_the_logged_charts_and_episode_rows_of_a_made_up_batch_by_hand():
    from wsr_ppo.run.bookkeeping import batch_charts, episode_rows

    ro, dt = _scripted_rollout(), 0.1
    c = batch_charts(ro, dt)
    assert c["charts/episodic_return"] == pytest.approx(146.0 / 3)
    assert (c["charts/episodic_return_min"], c["charts/episodic_return_max"]) == (-10.0, 150.0)
    assert c["charts/episodic_length"] == 4.0 and c["charts/success_rate"] == pytest.approx(2 / 3)
    assert c["charts/recovery_time"] == pytest.approx((0.2 + 0.3) / 2)  # the two that entered the box, at their first entry
    assert c["charts/return_base"] == pytest.approx(73.0 / 3)
    rows = episode_rows(ro, dt, first=30, iteration=10, costs=True)
    assert [(r["episode"], r["iteration"], r["env"], r["length"], r["success"]) for r in rows] == [(30, 10, 0, 3, True), (31, 10, 1, 5, False), (32, 10, 2, 4, True)]
    assert [r["recovery_time"] for r in rows] == [pytest.approx(0.2), "", pytest.approx(0.3)]
    assert [r["cost"] for r in rows] == [0.5, 5.0, 1.0] and "cost" not in episode_rows(ro, dt, 0, 0)[0]
    assert [r["return"] for r in rows] == [6.0, 150.0, -10.0] and [r["r_base"] for r in rows] == [3.0, 75.0, -5.0]
    assert set(rows[0]) == {"episode", "iteration", "env", "return", "length", "success", "recovery_time", "r_base", "r_pbrs", "r_final", "cost"}
    nothing = _scripted_rollout()
    nothing.success[:] = False
    assert math.isnan(batch_charts(nothing, dt)["charts/recovery_time"])


def test_the_annealed_learning_rate_follows_the_linear_schedule_and_continues_after_a_resume():
    from wsr_ppo.algos.ppo import anneal_lr

    algo = {"actor_lr": 3e-4, "critic_lr": 1e-3}
    net = torch.nn.Linear(1, 1)
    opts = torch.optim.Adam(net.parameters(), lr=algo["actor_lr"]), torch.optim.Adam(net.parameters(), lr=algo["critic_lr"])
    for it in (0, 3, 6, 9):  # one run, iteration by iteration
        anneal_lr(*opts, algo, it, 10)
        assert opts[0].param_groups[0]["lr"] == pytest.approx((1 - it / 10) * 3e-4, rel=1e-12)
        assert opts[1].param_groups[0]["lr"] == pytest.approx((1 - it / 10) * 1e-3, rel=1e-12)
    resumed = torch.optim.Adam(net.parameters(), lr=algo["actor_lr"]), torch.optim.Adam(net.parameters(), lr=algo["critic_lr"])
    anneal_lr(*resumed, algo, 6, 10)  # a run resumed at iteration 6 (fresh optimisers at the configured rates)
    assert resumed[0].param_groups[0]["lr"] == pytest.approx(0.4 * 3e-4, rel=1e-12)
