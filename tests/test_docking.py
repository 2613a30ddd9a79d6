"""The docking variant (experiment=docking, conf/ladder.yaml): the stop point, the reward switches,
the network feature, the learning-rate schedule, and that each switch changes only what it says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from scipy.integrate import quad

from envs import ArrestingGearVectorEnv, ConfigError, load_preset
from envs.braking import CoastModel
from envs.reward import reward_terms
from wsr_ppo.run.config import settings
from wsr_ppo.algos.features import StopPointFeature

ROOT = Path(__file__).resolve().parent.parent
P = load_preset("towing")


# ----------------------------------------------------------------------------- the stop point
def test_coast_distance_closed_form_equals_the_integral_of_the_water_brake():
    """d(s) = m int_0^s sigma / H(-sigma) dsigma with H the towing reading's net water force."""
    c, u, m = P.drag_coeff, P.hydro.rel_water_speed, P.uuv.mass
    H = lambda s: P.hydro.thrust + P.hydro.bias - c * (u - s) ** 2  # noqa: E731  outward force at speed s toward the dock [N]
    model = CoastModel.nominal(P)
    for s in (0.001, 0.01, 0.02, 0.05, 0.1, 0.3):
        ref = m * quad(lambda q: q / H(q), 0.0, s, epsabs=1e-12, epsrel=1e-12)[0]
        assert model.distance(np.array(s)) == pytest.approx(ref, rel=1e-9)
    # hand check at 0.05 m/s: 1.3605 m (the ~76 s coast of docs/reproduction.md)
    assert float(model.distance(np.array(0.05))) == pytest.approx(1.3605, abs=1e-4)


def coast_to_rest(p, x0: float, v0: np.ndarray, steps: int) -> np.ndarray:
    """Where the simulator's UUVs (plant ``p``, from x0 [m] at speeds v0 [m/s]) come to rest under a
    zero command (the cable goes slack): the position of each at its first step with v >= 0."""
    env = ArrestingGearVectorEnv(v0.size, p, autoreset_mode="disabled")
    env.reset(options={"state": {"x": np.full(v0.size, x0), "v": v0}})
    rest = np.full(v0.size, np.nan)
    for _ in range(steps):
        env.step(np.full((v0.size, 1), -1.0))
        stopped = np.isnan(rest) & (env.v >= 0.0)
        rest[stopped] = env.x[stopped]
    return rest


def test_stop_point_is_where_the_simulator_comes_to_rest_with_a_slack_cable():
    p = P.replace(**{"episode.terminate_on_success": False, "episode.max_steps": 100000, "episode.safe_x_min": -5.0})
    v0 = np.array([-0.05, -0.03, -0.01])
    predicted = CoastModel.nominal(p).stop_point(np.full(3, 3.0), v0)
    np.testing.assert_allclose(coast_to_rest(p, 3.0, v0, 2000), predicted, atol=5e-4)  # within one step's travel at the end


def test_an_unknown_feature_is_refused_by_name():
    from wsr_ppo.algos.features import feature_layer
    from wsr_ppo.algos.hyperparams import FEATURES

    assert feature_layer(None, P) == (None, 0)
    with pytest.raises(ValueError, match=rf"^unknown feature 'stop_pont' \(known: {__import__('re').escape(str(FEATURES))}\)$"):
        feature_layer("stop_pont", P)
    with pytest.raises(ValueError, match=r"^stop_point_drift reads the drift estimate: give its pull_scale$"):
        feature_layer("stop_point_drift", P)


def test_stop_point_computes_in_float64_from_float32_states():
    model = CoastModel.nominal(P)
    x, v = np.array([2.0, 1.0]), np.array([-0.0437, -0.011], np.float32)  # a float32 reading (observations are float32)
    np.testing.assert_array_equal(model.stop_point(x, v), model.stop_point(x, v.astype(np.float64)))
    assert model.stop_point(x, v).dtype == np.float64


def test_stop_point_is_x_itself_when_moving_away_or_at_rest():
    model = CoastModel.nominal(P)
    np.testing.assert_array_equal(model.stop_point(np.array([1.0, 2.0, -0.3]), np.array([0.0, 0.02, 0.01])), [1.0, 2.0, -0.3])
    assert model.stop_point(np.array(1.0), np.array(-0.02)) < 1.0


def test_stop_point_needs_the_towing_reading():
    with pytest.raises(ConfigError, match=r"env\.reward\.penalty_position"):
        load_preset("literal", **{"reward.penalty_position": "stop_point"})


def test_the_network_feature_is_the_stop_point_scaled_like_the_observation():
    f = StopPointFeature(P)
    x, v = np.array([2.5, 1.0, 0.1, -0.2]), np.array([0.0, -0.05, -0.01, 0.004])
    obs = torch.tensor(np.stack((x / 2.5, v / 0.05), 1), dtype=torch.float32)
    out = f(obs)
    assert out.shape == (4, 3)
    torch.testing.assert_close(out[:, :2], obs)
    np.testing.assert_allclose(out[:, 2].numpy(), CoastModel.nominal(P).stop_point(x, v) / 2.5, atol=2e-6)


def test_stop_point_refuses_a_plant_without_an_outward_net_force_at_rest_naming_the_key():
    # A = F_P + b - c u_w^2 exactly 0 (c u_w^2 = 1000 x 0.5^2 = 250 N = F_P): no water brake to coast on
    flat = {"hydro.drag_coeff": 1000.0, "hydro.rel_water_speed": 0.5, "hydro.thrust": 250.0}
    with pytest.raises(ConfigError, match=r"^env\.hydro\.bias: the stop point needs an outward net force at rest \(F_P \+ b - c u_w\^2 = 0 N\)$"):
        CoastModel.nominal(P.replace(**flat, **{"hydro.bias": 0.0}))
    small = CoastModel.nominal(P.replace(**flat, **{"hydro.bias": 0.5}))  # A = 0.5 N > 0: a (weak) brake
    assert small.r1 < 0.0 < small.r2
    with pytest.raises(ConfigError, match=r"^env\.hydro\.mode: the stop-point reading needs the towing model \(the literal thrust never lets the UUV coast to rest\)$"):
        CoastModel.nominal(load_preset("literal"))


def test_coast_distance_holds_the_speed_inside_the_formulas_range():
    model = CoastModel.nominal(P)
    assert model.distance(np.array(-0.02)) == 0.0  # moving away: no coast toward the dock
    top = model.distance(np.array(0.99 * model.r2))
    assert np.isfinite(top) and top > model.distance(np.array(0.9 * model.r2))
    np.testing.assert_array_equal(model.distance(np.array([model.r2, 5.0 * model.r2])), [top, top])  # held at 0.99 r2


def test_the_network_feature_holds_the_speed_where_the_numpy_model_does_and_takes_one_observation():
    f = StopPointFeature(P)
    model = CoastModel.nominal(P)
    x, v = np.array([1.0, 1.0]), np.array([-2.0 * model.r2, -0.99 * model.r2])  # beyond the formula's range, and at its edge
    out = f(torch.tensor(np.stack((x / 2.5, v / 0.05), 1), dtype=torch.float32))
    assert torch.isfinite(out).all() and out[0, 2] == out[1, 2]
    np.testing.assert_allclose(out[:, 2].numpy(), model.stop_point(x, v) / 2.5, rtol=1e-5)
    single = f(torch.tensor([0.4, -0.2]))  # one observation, as policy.ts takes it
    assert single.shape == (3,)
    torch.testing.assert_close(single, f(torch.tensor([[0.4, -0.2]]))[0])


# ----------------------------------------------------------------------------- reward switches
def _terms(p, x, v, phi_prev=10.0):
    x, v = np.atleast_1d(x), np.atleast_1d(v)
    xs = CoastModel.nominal(p).stop_point(x, v)
    return reward_terms(np.full_like(x, phi_prev), x, v, np.zeros_like(x, bool), np.zeros_like(x, bool), p.reward, xs)


def test_stop_point_penalty_changes_only_the_base_term_by_hand():
    x, v = 1.0, -0.05  # x_s = 1 - 1.36054 = -0.36054; inside the envelope (v_limit = 0.05)
    paper, new = _terms(P, x, v), _terms(P.replace(**{"reward.penalty_position": "stop_point"}), x, v)
    xs = 1.0 - 1.3605427
    assert new[0][0] == pytest.approx(-5.0 * abs(xs), abs=1e-5)
    assert paper[0][0] == pytest.approx(-5.0 * 1.0)
    for k in (1, 2, 4):  # pbrs, final and the potential are the paper's
        np.testing.assert_array_equal(new[k], paper[k])


def test_stop_point_potential_changes_only_the_shaping_term_by_hand():
    x, v = 2.0, -0.02  # d(0.02) = 0.38016 m -> x_s = 1.61984
    p = P.replace(**{"reward.pbrs_position": "stop_point"})
    base, pbrs, final, total, phi = _terms(p, x, v, phi_prev=40.0)
    phi_hand = 200.0 * (1.0 - 1.6198367 / 2.5)
    assert phi[0] == pytest.approx(phi_hand, abs=1e-4)
    assert pbrs[0] == pytest.approx(0.98 * phi_hand - 40.0, abs=1e-4)
    np.testing.assert_array_equal(base, _terms(P, x, v)[0])


def test_overshoot_penalty_reads_the_position_the_penalty_reads():
    p = P.replace(**{"reward.penalty_position": "stop_point", "reward.k_overshoot": 20.0})
    # predicted overshoot: x = 0.5 m at 0.03 m/s -> x_s < 0, charged 5 |x_s| + 20 |x_s|
    xs = float(CoastModel.nominal(p).stop_point(np.array(0.5), np.array(-0.03)))
    assert xs < 0
    assert _terms(p, 0.5, -0.03)[0][0] == pytest.approx(-25.0 * abs(xs))
    # short of the dock: no extra charge
    assert _terms(p, 2.0, -0.01)[0][0] == pytest.approx(_terms(p.replace(**{"reward.k_overshoot": 0.0}), 2.0, -0.01)[0][0])
    # the paper's reading with k_overshoot: the true overshoot
    q = P.replace(**{"reward.k_overshoot": 20.0})
    assert _terms(q, -0.2, 0.0)[0][0] == pytest.approx(-5.0 * 0.2 - 20.0 * 0.2)


def test_default_reward_is_the_paper_reward_in_the_environment():
    """The new keys at their defaults leave every reward term of a rollout bitwise unchanged."""
    explicit = P.replace(**{"reward.penalty_position": "x", "reward.pbrs_position": "x", "reward.k_overshoot": 0.0})
    outs = []
    for p in (P, explicit):
        env = ArrestingGearVectorEnv(4, p.replace(**{"scenario.x0_range": 0.3}))
        env.reset(seed=3)
        rng = np.random.default_rng(0)
        outs.append([env.step(rng.uniform(-1, 1, (4, 1)))[1] for _ in range(300)])
    np.testing.assert_array_equal(np.array(outs[0]), np.array(outs[1]))


def test_the_env_pays_the_stop_point_reward_of_the_state_it_reached_and_a_zero_terminal_potential():
    """Stepped through the env (not reward_terms alone): with both terms on the stop point and
    the speed capped at the envelope, the base term and the potential are those of the state each
    step reached (CoastModel.nominal by hand), and under pbrs_terminal=zero the terminating step's
    shaping is gamma * 0 - Phi_prev."""
    from envs import reward as R

    p = P.replace(**{"reward.penalty_position": "stop_point", "reward.pbrs_position": "stop_point",
                     "reward.stop_speed_cap": "envelope", "reward.pbrs_terminal": "zero", "episode.terminate_on_success": True})
    env = ArrestingGearVectorEnv(2, p, autoreset_mode="disabled")
    env.reset(seed=0, options={"state": {"x": np.array([1.2, 0.06]), "v": np.array([-0.045, -0.002])}})
    coast, r = CoastModel.nominal(p), p.reward
    phi_prev = R.potential(coast.stop_point(np.array([1.2, 0.06]), np.array([-0.045, -0.002]), R.velocity_limit(np.array([1.2, 0.06]), r)), r)
    for t in range(3):
        _, _, term, _, info = env.step(np.array([[0.0], [-1.0]]))
        if t == 0:
            assert term.tolist() == [False, True]  # env 1 docks on the first step
        x, v = info["x"], info["v"]
        xs = coast.stop_point(x, v, R.velocity_limit(x, r))
        assert not np.allclose(xs, x, atol=0.01)  # the stop point is not the position: the test can tell them apart
        phi = R.potential(xs, r)
        np.testing.assert_allclose(info["r_base"][0], R.base_penalty(x, v, r, xs)[0], rtol=1e-12)
        np.testing.assert_allclose(info["r_pbrs"][0], r.gamma * phi[0] - phi_prev[0], rtol=1e-12)
        if t == 0:
            np.testing.assert_allclose(info["r_pbrs"][1], -phi_prev[1], rtol=1e-12)  # Phi(terminal) = 0
        phi_prev = phi


# ----------------------------------------------------------------------------- configs and switches
def _compose(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return OmegaConf.to_container(compose(config_name="config", overrides=list(overrides)), resolve=False)


def test_the_ladder_ends_at_experiment_docking():
    """The cumulative overrides of conf/ladder.yaml's rungs compose to the same config as
    experiment=docking (its algo.name aside), so the ladder measures the variant users train."""
    ladder = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder.yaml"))
    overrides = [o for r in ladder["rungs"] for o in r["overrides"]]
    a, b = _compose(*overrides), _compose("experiment=docking")
    a.pop("hydra", None), b.pop("hydra", None)
    assert b["algo"].pop("name") == "docking"
    a["algo"].pop("name")
    assert a == b
    # and the paper run is untouched by it
    assert _compose("experiment=paper")["env"]["reward"]["penalty_position"] == "x"


def test_ladder_rungs_change_one_thing_each():
    ladder = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "ladder.yaml"))
    acc, prev = [], None
    for rung in ladder["rungs"]:
        acc = acc + rung["overrides"]
        cfg = _compose(*acc)
        cfg.pop("hydra", None)
        if prev is not None:
            changed = _diff(prev, cfg)
            assert 1 <= len(changed) <= 2, f"{rung['name']} changes {changed}"
        prev = cfg


def _diff(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict) and path != "env.scenario":  # a scenario is one change
        return [d for k in set(a) | set(b) for d in _diff(a.get(k), b.get(k), f"{path}.{k}" if path else k)]
    return [] if a == b else [path]


def test_features_switch_adds_one_input_to_both_networks_and_nothing_else():
    from wsr_ppo.run.train import build

    base = _compose("experiment=smoke")
    feat = _compose("experiment=smoke", "algo.features=stop_point")
    a0, c0, *_ = build(settings(base))
    a1, c1, *_ = build(settings(feat))
    assert a0.mu[0].in_features == 2 and a1.mu[1].in_features == 3 and c1.v[1].in_features == 3
    assert isinstance(a1.mu[0], StopPointFeature) and isinstance(c1.v[0], StopPointFeature)
    assert sum(p.numel() for p in a1.parameters()) - sum(p.numel() for p in a0.parameters()) == 128  # one more input column
    with pytest.raises(ConfigError, match=r"algo\.features"):
        settings(_compose("experiment=smoke", "algo.features=velocity"))


@pytest.mark.slow
def test_anneal_lr_falls_linearly_to_zero_and_is_off_by_default(tmp_path):
    from wsr_ppo.run.train import PPOAgent

    seen = []
    for anneal in (False, True):
        c = _compose("experiment=smoke", "total_episodes=16", f"algo.anneal_lr={str(anneal).lower()}", f"run_dir={tmp_path / str(anneal)}")
        s = settings(c)
        agent = PPOAgent(s)
        from wsr_ppo.rollout.backends import make_backend

        backend = make_backend(s.env, s.algo["batch_episodes"], 0)
        lrs = []
        for it in range(s.num_iterations):
            agent.iteration(backend, it, torch.Generator().manual_seed(0), "test", iteration=it)
            lrs.append((agent.opt_actor.param_groups[0]["lr"], agent.opt_critic.param_groups[0]["lr"]))
        seen.append(lrs)
    assert all(lr == (3e-4, 1e-3) for lr in seen[0])
    assert seen[1] == [pytest.approx(((1 - i / 4) * 3e-4, (1 - i / 4) * 1e-3)) for i in range(4)]


#: the cheap budget of the learning test: 30 iterations of 10 episodes of 40 s from x0 = 1 m
# update_processes=1: the suite's two workers already fill both cores, so the critic process only adds its
# start and its pipe (measured: 75 s of CPU against 60 s for one of these runs); the episodes are bitwise the
# same either way (test_critic_process.py)
CHEAP = ("algo.batch_episodes=10", "env.episode.x0=1.0", "env.episode.max_steps=400",
         "eval.episodes=1", "checkpoint_every=1000", "progress=false", "update_processes=1")
PLANT = {"episode.x0": 1.0, "episode.max_steps": 400, "episode.terminate_on_success": False}


def _final_state(policy, plant) -> dict[str, float]:
    from envs.closed_loop import run
    from wsr_ppo.analysis.evaluation import episode_metrics

    m = episode_metrics(run(plant, policy, 1), plant)
    return {k: float(m[k][0]) for k in ("final_abs_x_m", "overshoot_m", "return")}


def _cheap_run(tmp_path: Path, experiment: str, episodes: int) -> dict[str, float]:
    """Train ``experiment`` for ``episodes`` on the cheap budget; the deterministic policy's episode on the nominal plant."""
    from wsr_ppo.analysis.evaluation import force_policy
    from wsr_ppo.run.train import load_actor, train

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"experiment={experiment}", f"run_dir={tmp_path / experiment}", f"total_episodes={episodes}", *CHEAP])
    train(OmegaConf.to_container(cfg, resolve=True))
    actor, s = load_actor(tmp_path / experiment)
    return _final_state(force_policy(actor, s.env), load_preset("towing", **PLANT))


@pytest.mark.slow
def test_on_a_cheap_budget_the_docking_variant_learns_to_approach_the_dock_and_the_paper_settings_do_not(tmp_path):
    # The two rewards differ, so their own returns cannot be compared; the yardstick is the same
    # plant for both: where the deterministic policy ends after 40 s and how far it ran past the
    # dock. Untrained, either policy's mean is ~0 (out_gain 0.01), a constant 900 N: it ends 0.397 m
    # out. Measured (seed 0, 300 episodes): experiment=docking ends 0.118 m out without overshoot;
    # the paper's settings run 0.125 m past the dock and stay there. (On the paper's own Table 1
    # reward the two are close: -2325 paper, -2355 docking.) The docking run gets half that budget
    # (2026-12-24): after 150 episodes it ends 0.112, 0.112, 0.095 m out (seeds 0, 1, 2; 100 episodes:
    # 0.141 and 0.102 m), never past the dock. The paper's settings need the 300: after 200 and 150
    # episodes they still end 0.30 and 0.38 m out, not yet past it.
    plant = load_preset("towing", **PLANT)
    untrained = _final_state(lambda x, v: np.full(x.shape, 900.0), plant)
    assert untrained["final_abs_x_m"] == pytest.approx(0.397, abs=0.001) and untrained["overshoot_m"] == 0.0
    dock, paper = _cheap_run(tmp_path, "docking", 150), _cheap_run(tmp_path, "paper", 300)
    assert dock["final_abs_x_m"] < 0.5 * untrained["final_abs_x_m"] and dock["overshoot_m"] < 0.02, dock  # closes in, never passes
    assert paper["overshoot_m"] > 0.1, paper  # rides the envelope past the dock
