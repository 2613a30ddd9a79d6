"""The trainer on any Gymnasium env (env.kind gym): fixed-length rollouts and their GAE,
normalisation (statistics, checkpoint, resume, export), bad input, and a cheap learning test."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import wsr_ppo.run.cli  # noqa: F401 - registers the resolvers conf/config.yaml uses
from wsr_ppo.run import checkpoint
from wsr_ppo.run.config import settings
from wsr_ppo.rollout.fixed_steps import StepCollector
from wsr_ppo.rollout.gym_env import Spaces, to_env_action
from wsr_ppo.algos.hyperparams import PPOSettings
from wsr_ppo.rollout.normalization import EPS, ObsNormalizer, RewardNormalizer, RunningMeanStd
from wsr_ppo.algos.ppo import make_batch
from wsr_ppo.run.train import CHECKPOINT, train
import forked  # tests/forked.py: an entry point in its own forked process

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"


class Counter(gym.Env):
    """obs = [k, 10 e] where k counts the steps of the episode; reward = 1 + a. Env e ends at
    step 2 + e: env 0 terminates, env 1 is truncated (the final obs tells them apart)."""

    def __init__(self, index: int = 0):
        self.index = index
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (2,), np.float32)
        self.action_space = gym.spaces.Box(-2.0, 2.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.k = 0
        return np.array([0.0, 10.0 * self.index], np.float32), {}

    def step(self, action):
        self.k += 1
        end = self.k == 2 + self.index
        obs = np.array([self.k, 10.0 * self.index], np.float32)
        return obs, 1.0 + float(action[0]), end and self.index == 0, end and self.index == 1, {}


def _counter_collector(action_map: str = "affine") -> StepCollector:
    from gymnasium.vector import AutoresetMode, SyncVectorEnv

    venv = SyncVectorEnv([lambda i=i: Counter(i) for i in range(2)], autoreset_mode=AutoresetMode.SAME_STEP)
    sp = Spaces(obs_dim=2, act_dim=1, low=np.array([-2.0]), high=np.array([2.0]), action_map=action_map)
    c = StepCollector(venv, sp, 4, ObsNormalizer((2,), False, 10.0), RewardNormalizer(2, False, 10.0, 0.9))
    c.reset(seed=0)
    return c


def _counter_rollout():
    """4 steps of the two Counter envs (SAME_STEP autoreset) under the constant action u = 0.5."""
    return _counter_collector().collect(_Zero(), torch.Generator())


class _Zero(torch.nn.Module):
    """An actor whose sample is always u = 0.5 (env action 1.0 on [-2, 2])."""

    def sample(self, obs, generator=None):
        return torch.full((obs.shape[0], 1), 0.5)


def gym_cfg(tmp_path: Path, *overrides: str) -> dict:
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["experiment=gym", "progress=false", f"run_dir={tmp_path}", *overrides])
    return OmegaConf.to_container(cfg, resolve=True)


# ----------------------------------------------------------------------------- rollouts and GAE
def test_a_fixed_length_rollout_keeps_final_observations_for_the_bootstrap():
    ro, ended = _counter_rollout()
    k = ro.obs[..., 0]
    assert k[:, 0].tolist() == [0, 1, 0, 1, 0]  # env 0: 2-step episodes, the reset obs follows the end
    assert k[:, 1].tolist() == [0, 1, 2, 0, 1]  # env 1: 3-step episodes
    assert ro.next_obs[..., 0][:, 0].tolist() == [1, 2, 1, 2]  # the final obs (k = 2) where an episode ended
    assert ro.next_obs[..., 0][:, 1].tolist() == [1, 2, 3, 1]
    assert ro.terminated[:, 0].tolist() == [False, True, False, True] and not ro.truncated[:, 0].any()
    assert ro.truncated[:, 1].tolist() == [False, False, True, False] and not ro.terminated[:, 1].any()
    assert torch.all(ro.rewards == 2.0)  # 1 + env action 1.0 (u = 0.5 rescaled onto [-2, 2])
    assert [(e.env, e.t, e.ret, e.length, e.terminated) for e in ended] == [(0, 1, 4.0, 2, True), (1, 2, 6.0, 3, False), (0, 3, 4.0, 2, True)]


def test_a_fixed_length_rollout_samples_from_the_trainers_generator_in_float32_and_maps_actions_as_the_spaces_say():
    from wsr_ppo.algos.networks import Actor

    torch.manual_seed(0)
    actor = Actor(2, 1, hidden=(8,))
    ro, _ = _counter_collector().collect(actor, torch.Generator().manual_seed(5))
    torch.manual_seed(123)  # the global stream plays no part
    again, _ = _counter_collector().collect(actor, torch.Generator().manual_seed(5))
    assert all(t.dtype == torch.float32 for t in (ro.obs, ro.actions, ro.rewards, ro.next_obs))
    torch.testing.assert_close(ro.actions, again.actions, rtol=0, atol=0)
    g = torch.Generator().manual_seed(5)
    by_hand = torch.stack([actor.mu(ro.obs[t]) + actor.log_std.exp() * torch.randn((2, 1), generator=g) for t in range(4)]).detach()
    torch.testing.assert_close(ro.actions, by_hand)
    # action_map clip: u = 1.5 is an action of 1.5 in the env's units (affine: clip to 1, then 2.0); reward 1 + a

    class _Constant(torch.nn.Module):
        def sample(self, obs, generator=None):
            return torch.full((obs.shape[0], 1), 1.5)

    clipped, _ = _counter_collector("clip").collect(_Constant(), torch.Generator())
    affine, _ = _counter_collector("affine").collect(_Constant(), torch.Generator())
    assert torch.all(clipped.rewards == 2.5) and torch.all(affine.rewards == 3.0)


def test_fixed_length_gae_bootstraps_at_the_rollout_end_and_at_truncation_not_at_termination():
    ro, _ = _counter_rollout()
    critic = torch.nn.Linear(2, 1)  # V(k, j) = k + 0.1 j: env 0 has V = k, env 1 V = k + 1
    with torch.no_grad():
        critic.weight[:] = torch.tensor([[1.0, 0.1]])
        critic.bias.zero_()

    class Critic(torch.nn.Module):
        def forward(self, obs):
            return critic(obs).squeeze(-1)

    class Actor:
        def log_prob(self, obs, act):
            return torch.zeros(obs.shape[0])

    g, lam = 0.9, 0.5
    b = make_batch(ro, Actor(), Critic(), PPOSettings(gamma=g, gae_lambda=lam))
    # env 0 (V = k): k = 0,1 | 0,1 ; step 1 and 3 terminate: no bootstrap
    d0 = [2 + g * 1 - 0, 2 - 1, 2 + g * 1 - 0, 2 - 1]
    a0 = [d0[0] + g * lam * d0[1], d0[1], d0[2] + g * lam * d0[3], d0[3]]
    # env 1 (V = k + 1): k = 0,1,2 | 0 ; step 2 truncated: bootstrap V(final k = 3) = 4; step 3 is the
    # rollout's end: bootstrap V(obs[4]: k = 1) = 2
    d1 = [2 + g * 2 - 1, 2 + g * 3 - 2, 2 + g * 4 - 3, 2 + g * 2 - 1]
    a1 = [0.0] * 4
    a1[3] = d1[3]
    a1[2] = d1[2]  # done: the recursion stops
    a1[1] = d1[1] + g * lam * a1[2]
    a1[0] = d1[0] + g * lam * a1[1]
    expected = torch.tensor([a0, a1], dtype=torch.float32).T.reshape(-1)  # time-major, flattened like the batch
    torch.testing.assert_close(b.advantages, expected)
    torch.testing.assert_close(b.returns, expected + b.values)


def test_to_env_action_maps_the_unit_box_onto_any_bounds_and_clips():
    low, high = np.array([-2.0, 0.0]), np.array([2.0, 10.0])
    u = np.array([[-1.0, -1.0], [0.0, 0.5], [1.0, 3.0], [-7.0, 0.0]])
    np.testing.assert_allclose(to_env_action(u, low, high), [[-2.0, 0.0], [0.0, 7.5], [2.0, 10.0], [-2.0, 5.0]])


def test_with_action_map_clip_the_policy_acts_in_the_envs_units_and_is_clipped():
    low, high = np.array([-2.0, 0.0]), np.array([2.0, 10.0])
    u = np.array([[-1.0, -1.0], [0.5, 7.5], [3.0, 30.0], [-7.0, 4.0]])
    np.testing.assert_allclose(to_env_action(u, low, high, "clip"), [[-1.0, 0.0], [0.5, 7.5], [2.0, 10.0], [-2.0, 4.0]])
    from wsr_ppo.algos.networks import Actor
    from wsr_ppo.rollout.gym_env import deterministic_action
    from wsr_ppo.rollout.normalization import ObsNormalizer
    from wsr_ppo.run.export import DeployedGymPolicy

    torch.manual_seed(0)
    actor = Actor(3, 2, hidden=(8,))
    with torch.no_grad():
        actor.mu[-1].weight.mul_(2000.0)  # means far outside [-1, 1] and the bounds
    obs = torch.randn(6, 3)
    spaces = Spaces(3, 2, low, high, "clip")
    mu = actor.mu(obs).detach()
    np.testing.assert_allclose(deterministic_action(actor, obs).numpy(), mu.numpy())  # the mean: to_env_action clips it
    want = to_env_action(mu.numpy().astype(np.float64), low, high, "clip")
    assert (np.abs(want) > 1.0).any()
    deployed = DeployedGymPolicy(actor, ObsNormalizer((3,), False, 10.0), spaces)(obs)  # policy.ts: the same mapping
    np.testing.assert_allclose(deployed.numpy(), want, rtol=1e-6)
    affine = DeployedGymPolicy(actor, ObsNormalizer((3,), False, 10.0), Spaces(3, 2, low, high))(obs)
    np.testing.assert_allclose(affine.numpy(), to_env_action(deterministic_action(actor, obs).numpy().astype(np.float64), low, high), rtol=1e-6)


# ----------------------------------------------------------------------------- normalisation
def test_running_statistics_equal_those_of_all_samples_at_once():
    rng = np.random.default_rng(0)
    batches = [rng.normal(3.0, 2.0, (n, 3)) for n in (1, 7, 50)]
    rms = RunningMeanStd((3,), eps=0.0)
    for x in batches:
        rms.update(x)
    allx = np.concatenate(batches)
    np.testing.assert_allclose(rms.mean, allx.mean(0), rtol=1e-12)
    np.testing.assert_allclose(rms.var, allx.var(0), rtol=1e-12)
    assert rms.count == 58


def test_reward_scaling_divides_by_the_std_of_the_discounted_return_and_resets_it_at_episode_ends():
    n = RewardNormalizer(1, True, 1e9, 0.5)
    n.rms = RunningMeanStd((), eps=0.0)
    out = [n(np.array([r]), np.array([d]))[0] for r, d in ((1.0, False), (1.0, True), (2.0, False))]
    rets = [1.0, 1.5, 2.0]  # R: 1; 0.5 * 1 + 1; reset, then 2
    for k, (o, r) in enumerate(zip(out, (1.0, 1.0, 2.0))):
        assert o == pytest.approx(r / np.sqrt(np.var(rets[: k + 1]) + EPS), rel=1e-6)


def test_normalisers_keep_their_statistics_in_float64_clip_both_ways_and_return_float32():
    x = np.array([[0.1, -3.0], [0.2, 7.0], [0.3, 1e-3]], np.float32)  # float32, as the envs return them
    rms = RunningMeanStd((2,), eps=0.0)
    assert rms.mean.dtype == rms.var.dtype == np.float64
    rms.update(x)
    wide = x.astype(np.float64)
    np.testing.assert_array_equal(rms.mean, wide.mean(0))  # summed in float64, not in float32
    np.testing.assert_array_equal(rms.var, wide.var(0))
    obs = ObsNormalizer((2,), True, 1.5)
    obs.rms.mean, obs.rms.var = np.zeros(2), np.ones(2)
    out = obs(np.array([[5.0, -5.0], [0.5, -0.25]]), update=False)  # float64 in
    assert out.dtype == np.float32
    np.testing.assert_allclose(out, [[1.5, -1.5], [0.5, -0.25]], rtol=1e-7)  # clipped at +-clip_obs
    assert ObsNormalizer((2,), False, 1.5)(np.array([[5.0, -5.0]]), update=True).dtype == np.float32
    rew = RewardNormalizer(2, True, 0.5, 0.9)
    assert rew.returns.dtype == np.float64
    rew.rms = RunningMeanStd((), eps=0.0)
    r = rew(np.array([3.0, -3.0]), np.array([False, False]))  # var of R = (3, -3): 9, so r / 3 = +-1, clipped at +-0.5
    assert r.dtype == np.float32 and r.tolist() == [0.5, -0.5]
    assert RewardNormalizer(2, False, 0.5, 0.9)(np.array([3.0, -3.0]), np.array([True, False])).dtype == np.float32


def test_a_normaliser_loads_its_state_as_float64_in_its_own_shape_and_refuses_another_size():
    obs = ObsNormalizer((3,), True, 10.0)
    obs.load_state_dict({"mean": [[1, 2, 3]], "var": [[4, 5, 6]], "count": 7})  # integers, one nesting deeper (as JSON may hold them)
    assert obs.rms.mean.dtype == obs.rms.var.dtype == np.float64 and obs.rms.mean.shape == obs.rms.var.shape == (3,)
    np.testing.assert_array_equal(obs.rms.var, [4.0, 5.0, 6.0])
    assert obs.state_dict() == {"mean": [1.0, 2.0, 3.0], "var": [4.0, 5.0, 6.0], "count": 7.0}
    with pytest.raises(ValueError):
        obs.load_state_dict({"mean": [0.0] * 4, "var": [1.0, 1.0, 1.0], "count": 1.0})  # another env's obs_dim
    with pytest.raises(ValueError):
        obs.load_state_dict({"mean": [0.0] * 3, "var": [1.0] * 4, "count": 1.0})
    rew = RewardNormalizer(2, True, 10.0, 0.99)
    rew.load_state_dict({"mean": 0, "var": 2, "count": 3, "returns": [[1, -1]]})
    assert rew.returns.dtype == np.float64 and rew.returns.shape == (2,) and np.asarray(rew.rms.var).dtype == np.float64
    with pytest.raises(ValueError):
        rew.load_state_dict({"mean": 0.0, "var": 1.0, "count": 1.0, "returns": [0.0, 0.0, 0.0]})  # another num_envs


def test_normalisation_statistics_are_checkpointed_restored_on_resume_and_exported(tmp_path):
    over = ("env.num_envs=2", "rollout.num_steps=64", "total_steps=512", "algo.num_minibatches=4", "algo.update_epochs=1", "eval.episodes=1",
            "checkpoint_every=1", "+env.kwargs.max_episode_steps=50")
    stopped = train(gym_cfg(tmp_path / "r", *over), stop_after_iterations=1)
    assert stopped["stopped"]
    first = checkpoint.load(tmp_path / "r" / CHECKPOINT)
    assert first["obs_norm"]["count"] == pytest.approx(1e-4 + 2 * (1 + 64))  # the reset batch and 64 steps of 2 envs
    train({**gym_cfg(tmp_path / "r", *over), "resume": str(tmp_path / "r")}, overrides=["resume"])
    last = checkpoint.load(tmp_path / "r" / CHECKPOINT)
    # continued, not restarted: 3 more iterations of 2 x 64 plus the resumed reset batch of 2
    assert last["obs_norm"]["count"] == pytest.approx(first["obs_norm"]["count"] + 2 + 3 * 2 * 64)
    assert last["rew_norm"]["count"] == pytest.approx(first["rew_norm"]["count"] + 3 * 2 * 64)
    # policy.ts: raw observation -> action in Pendulum's units, the frozen statistics inside
    from wsr_ppo.algos.networks import Actor

    actor = Actor(3, 1, hidden=(64, 64))
    actor.load_state_dict(last["actor"])
    mean, var = np.array(last["obs_norm"]["mean"]), np.array(last["obs_norm"]["var"])
    raw = np.array([[1.0, 0.0, 0.5], [-0.3, 0.95, -7.9], [0.0, -1.0, 30.0]], np.float32)
    o = np.clip((raw - mean) / np.sqrt(var + EPS), -10.0, 10.0).astype(np.float32)
    expected = 2.0 * actor.mu(torch.from_numpy(o)).clamp(-1.0, 1.0).detach()
    policy = torch.jit.load(str(tmp_path / "r" / "policy.ts"))
    torch.testing.assert_close(policy(torch.from_numpy(raw)), expected, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(policy(torch.from_numpy(raw[0])), expected[0], rtol=1e-5, atol=1e-6)
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert s["env_steps"] == 512 and s["eval_deterministic"]["episodes"] == 1


def test_the_same_seed_gives_identical_gym_runs(tmp_path):
    over = ("rollout.num_steps=128", "total_steps=256", "algo.num_minibatches=4", "algo.update_epochs=2", "eval.episodes=1")
    for name in ("a", "b"):
        train(gym_cfg(tmp_path / name, *over))
    for f in ("episodes.csv", "iterations.csv", "evaluation.csv"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


# ----------------------------------------------------------------------------- the arresting gear is untouched
#: how far another CPU's float kernels may move the paper run's logs from tests/data (relative).
#: Measured against the committed files on a second machine: iteration 0's episodes 1e-9 (native),
#: 1.7e-8 (ATEN_CPU_CAPABILITY=default); iteration 1's 6e-9 / 2.8e-7; the iteration rows (losses after
#: 320 Adam steps; approx_kl and clipfrac are small numbers) 1.5e-5 / 2.6e-4. Each bound is >= 20x that.
GOLDEN_RTOL = {"episodes_0": 1e-6, "episodes_1": 1e-4, "iterations": 5e-3}


def _rows(path):
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _assert_close_rows(got, want, rtol, what):
    assert [r.keys() for r in got] == [r.keys() for r in want], what
    for g, w in zip(got, want):
        for k in w:
            if w[k] in ("", "nan", "True", "False") or k in ("episode", "iteration", "env", "length", "episodes", "losses/epochs"):
                assert g[k] == w[k], f"{what}: {k} {g[k]} != {w[k]}"  # counts, flags, missing values: exact
            else:
                a, b = float(g[k]), float(w[k])
                assert abs(a - b) <= rtol * abs(b) + 1e-12, f"{what}: {k} {a} vs {b} (rtol {rtol})"


@pytest.mark.slow
def test_experiment_paper_gives_the_episodes_of_the_trainer_before_the_gym_path_on_any_machine(tmp_path):
    """tests/data/paper_seed3_60_*.csv: written by main at 7121de5, before env.kind gym existed, on
    another machine. Bytes cannot travel (other CPUs pick other float kernels), so the committed logs
    are matched to GOLDEN_RTOL (iteration 0, before any update, tightest), and the bitwise guarantee
    is checked where it holds: the same code paths on this machine (in-process and 2 rollout workers)."""
    runs = {}
    for workers in (0, 2):
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            cfg = compose(config_name="config", overrides=["experiment=paper", "total_episodes=60", "seed=3", "progress=false",
                                                           f"rollout.num_workers={workers}", f"run_dir={tmp_path / str(workers)}",
                                                           "update_processes=1"])  # bitwise the 2-process update (test_critic_process.py), without its start
        train(OmegaConf.to_container(cfg, resolve=True))
        runs[workers] = tmp_path / str(workers)
    for f in ("episodes.csv", "iterations.csv"):  # bitwise on one machine, whatever the worker count
        assert (runs[0] / f).read_bytes() == (runs[2] / f).read_bytes(), f
    got, want = _rows(runs[0] / "episodes.csv"), _rows(DATA / "paper_seed3_60_episodes.csv")
    for it in (0, 1):
        pick = lambda rows: [r for r in rows if r["iteration"] == str(it)]  # noqa: E731
        _assert_close_rows(pick(got), pick(want), GOLDEN_RTOL[f"episodes_{it}"], f"episodes.csv, iteration {it}")
    _assert_close_rows(_rows(runs[0] / "iterations.csv"), _rows(DATA / "paper_seed3_60_iterations.csv"), GOLDEN_RTOL["iterations"], "iterations.csv")


# ----------------------------------------------------------------------------- bad input
@pytest.mark.slow
@pytest.mark.parametrize("override, pattern", [
    ("env.id=NoSuchEnv-v0", r"^error: env\.id: Environment `NoSuchEnv` doesn't exist"),
    ("env.id=CartPole-v1", r"^error: env\.id: CartPole-v1 has a Discrete action space"),
    ("env.num_envs=0", r"^error: env\.num_envs: must be an integer >= 1"),
    ("rollout.num_steps=null", r"^error: rollout\.num_steps: missing"),
    ("total_episodes=100", r"^error: total_episodes: env\.kind gym runs rollouts"),
    ("+env.kwargs.gravity_typo=1", r"^error: env\.kwargs: gymnasium\.make\('Pendulum-v1'"),
    ("rollout.num_workers=3", r"^error: rollout\.num_workers: 0 \(SyncVectorEnv\) or env\.num_envs = 1"),
])
def test_bad_gym_input_fails_in_one_line_naming_the_key(override, pattern, tmp_path):
    p = forked.run("train", "experiment=gym", override, f"run_dir={tmp_path / 'r'}", cwd=tmp_path, timeout=120)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2 and len(lines) == 1, p.stderr
    import re

    assert re.search(pattern, lines[0]), lines[0]
    assert not (tmp_path / "r" / "tb").exists() and not (tmp_path / "r" / CHECKPOINT).exists()  # no work started


class _Spaces(gym.Env):
    """An env of the given spaces (for check_env's refusals); never stepped."""

    def __init__(self, observation_space=None, action_space=None):
        self.observation_space = observation_space or gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.action_space = action_space or gym.spaces.Box(-1.0, 1.0, (1,), np.float32)


@pytest.mark.parametrize("name, kwargs, pattern", [
    ("Discrete", {"action_space": gym.spaces.Discrete(3)}, r"^env\.id: Test/Discrete-v0 has a Discrete action space; the trainer's Gaussian policy needs a continuous \(Box\) one$"),
    ("HalfOpen", {"action_space": gym.spaces.Box(np.array([-1.0], np.float32), np.array([np.inf], np.float32))},
     r"^env\.id: Test/HalfOpen-v0's action space Box\(-1\.0, inf, \(1,\), float32\) is unbounded; the policy's \[-1, 1\] is rescaled to finite bounds$"),
    ("Image", {"observation_space": gym.spaces.Box(0.0, 1.0, (2, 2), np.float32)},
     r"^env\.id: Test/Image-v0 has observation space Box\(0\.0, 1\.0, \(2, 2\), float32\); the MLP networks need a flat Box$"),
])
def test_check_env_refuses_what_the_gaussian_mlp_policy_cannot_drive_naming_the_key(name, kwargs, pattern):
    from wsr_ppo.rollout.gym_env import GymSettings, check_env
    from wsr_ppo.run.config import ConfigError

    gym.register(f"Test/{name}-v0", entry_point=lambda **kw: _Spaces(**kwargs), disable_env_checker=True)
    try:
        with pytest.raises(ConfigError, match=pattern):
            check_env(GymSettings(id=f"Test/{name}-v0"))
    finally:
        del gym.registry[f"Test/{name}-v0"]


def test_check_env_passes_the_kwargs_and_returns_the_spaces_in_float64():
    from wsr_ppo.rollout.gym_env import GymSettings, check_env
    from wsr_ppo.run.config import ConfigError

    with pytest.raises(ConfigError, match=r"^env\.id: Environment `NoSuchEnv` doesn't exist"):
        check_env(GymSettings(id="NoSuchEnv-v0"))
    with pytest.raises(ConfigError, match=r"^env\.kwargs: gymnasium\.make\('Pendulum-v1', \*\*\{'gravity_typo': 1\}\) failed: "):
        check_env(GymSettings(id="Pendulum-v1", kwargs={"gravity_typo": 1}))
    sp = check_env(GymSettings(id="Pendulum-v1", kwargs={"g": 5.0}, action_map="clip"))
    assert (sp.obs_dim, sp.act_dim, sp.action_map) == (3, 1, "clip")
    assert sp.low.dtype == sp.high.dtype == np.float64 and sp.low.tolist() == [-2.0] and sp.high.tolist() == [2.0]


class _Unsaid(gym.vector.VectorEnv):
    metadata = {}

    def __init__(self, num_envs: int):
        self.num_envs = num_envs

    def close(self, **kwargs):
        pass


@pytest.mark.filterwarnings("ignore:.*missing AutoresetMode metadata:UserWarning")
def test_make_vector_env_is_sync_in_process_async_with_workers_and_the_envs_own_for_the_entry_point():
    from gymnasium.vector import AsyncVectorEnv, AutoresetMode, SyncVectorEnv

    import envs
    from wsr_ppo.rollout.gym_env import GymSettings, make_vector_env
    from wsr_ppo.run.config import ConfigError

    g = GymSettings(id="Pendulum-v1", num_envs=2, kwargs={"g": 5.0})
    for workers, kind in ((0, SyncVectorEnv), (2, AsyncVectorEnv)):
        venv = make_vector_env(g, workers)
        try:
            assert type(venv) is kind and venv.num_envs == 2 and venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
            assert venv.get_attr("g") == (5.0, 5.0)  # the kwargs reach every env
        finally:
            venv.close()
    own = make_vector_env(GymSettings(id=envs.ENV_ID, num_envs=3, vectorization="vector_entry_point"), 0)
    assert type(own) is envs.ArrestingGearVectorEnv and own.num_envs == 3
    with pytest.raises(gym.error.Error):  # Pendulum has no vector entry point: the setting is not ignored
        make_vector_env(GymSettings(id="Pendulum-v1", vectorization="vector_entry_point"), 0)
    with pytest.raises(ConfigError, match=r"^env\.vectorization: UUVArrestingGear-v0's vector entry point resets in mode AutoresetMode\.DISABLED; "
                                          r"the rollout needs SAME_STEP \(final observations for the bootstrap\): use vectorization: auto$"):
        make_vector_env(GymSettings(id=envs.ENV_ID, vectorization="vector_entry_point", kwargs={"autoreset_mode": "disabled"}), 0)
    # a vector env that does not say its mode is taken as SAME_STEP (gymnasium's default)
    gym.register("Test/Unsaid-v0", vector_entry_point=lambda num_envs, **kw: _Unsaid(num_envs))
    try:
        assert type(make_vector_env(GymSettings(id="Test/Unsaid-v0", vectorization="vector_entry_point"), 0)) is _Unsaid
    finally:
        del gym.registry["Test/Unsaid-v0"]


def test_the_arresting_gear_refuses_the_gym_keys():
    from wsr_ppo.run.config import ConfigError

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        for over, key in ((["total_steps=1000"], "total_steps"), (["rollout.num_steps=8"], "rollout.num_steps")):
            with pytest.raises(ConfigError, match=rf"^{key}: the arresting-gear trainer collects"):
                settings(compose(config_name="config", overrides=over))


def test_async_workers_give_the_episodes_of_the_in_process_vector_env(tmp_path):
    over = ("env.num_envs=2", "rollout.num_steps=64", "total_steps=128", "algo.num_minibatches=2", "algo.update_epochs=1", "eval.episodes=1",
            "+env.kwargs.max_episode_steps=30")  # episodes end inside the rollout: the autoreset paths are compared too
    assert train(gym_cfg(tmp_path / "sync", *over))["episodes"] >= 4
    train(gym_cfg(tmp_path / "async", *over, "rollout.num_workers=2"))
    for f in ("episodes.csv", "iterations.csv"):
        assert (tmp_path / "sync" / f).read_bytes() == (tmp_path / "async" / f).read_bytes(), f


# ----------------------------------------------------------------------------- learning
@pytest.mark.slow
def test_on_a_cheap_budget_ppo_learns_pendulum_far_above_a_random_policy(tmp_path):
    """rl-zoo's Pendulum-v1 settings (conf/validate.yaml) on 4 x 1024 x 10 = 40 960 steps. A
    random policy scores about -1200; a broken update stays there."""
    sys.path.insert(0, str(ROOT / "experiments"))
    from validate import our_overrides

    c = OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "validate.yaml"))
    t = {**c["task_settings"]["pendulum"], "name": "pendulum", "total_steps": 40960}
    over = [o for o in our_overrides(t, {**c, "eval_episodes": 10}) if o != "experiment=gym"]
    s = train(gym_cfg(tmp_path / "p", *over, "seed=0"))
    assert s["eval_deterministic"]["return_mean"] > -700, s["eval_deterministic"]


def test_the_plant_as_a_plain_gymnasium_env_trains_through_its_own_vector_entry_point(tmp_path):
    """UUVArrestingGear-v0 (envs/__init__.py) through env.kind gym: ArrestingGearVectorEnv itself
    (vectorization: vector_entry_point, SAME_STEP autoreset), episodes ending inside rollouts."""
    over = ("env.id=UUVArrestingGear-v0", "env.vectorization=vector_entry_point", "env.num_envs=4", "+env.kwargs.params=towing",
            "rollout.num_steps=1024", "total_steps=4096", "algo.num_minibatches=8", "algo.update_epochs=1", "eval.episodes=1")
    s = train(gym_cfg(tmp_path / "u", *over))
    rows = (tmp_path / "u" / "episodes.csv").read_text().splitlines()[1:]
    assert s["env_steps"] == 4096 and len(rows) == s["episodes"] >= 4  # 1000-step episodes: each env ended one
    assert all(int(r.split(",")[5]) <= 1000 for r in rows)  # lengths within the plant's time limit


@pytest.mark.slow
def test_policy_onnx_of_a_gym_run_equals_policy_ts(tmp_path):
    pytest.importorskip("onnxruntime")
    import onnxruntime as ort

    train(gym_cfg(tmp_path / "o", "total_steps=2048", "eval.episodes=1", "onnx=true"))
    x = np.array([[1.0, 0.0, 0.5], [-0.3, 0.9, -7.0]], np.float32)
    onnx_action = ort.InferenceSession(str(tmp_path / "o" / "policy.onnx")).run(None, {"obs": x})[0]
    ts_action = torch.jit.load(str(tmp_path / "o" / "policy.ts"))(torch.from_numpy(x)).numpy()
    assert onnx_action.shape == (2, 1)
    np.testing.assert_allclose(onnx_action, ts_action, rtol=1e-5, atol=1e-6)


@pytest.mark.slow
def test_a_gym_seed_sweep_runs_through_the_multirun_and_reports_each_return(tmp_path):
    import csv

    p = forked.run("train", "-m", "experiment=gym", "total_steps=2048", "eval.episodes=1",
                   "seed=0,1", "progress=false", f"hydra.sweep.dir={tmp_path / 'sweep'}", cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(tmp_path / "sweep" / "multirun_report.csv")))
    assert [r["status"] for r in rows] == ["COMPLETED", "COMPLETED"]
    for r in rows:
        assert float(r["eval_return"]) == json.loads((Path(r["run_dir"]) / "summary.json").read_text())["eval_deterministic"]["return_mean"]
