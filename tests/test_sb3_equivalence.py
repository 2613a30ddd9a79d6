"""Our PPO is Stable-Baselines3's PPO, checked at the level of the implementation: with the
CleanRL/SB3 conventions of conf/algo/cleanrl.yaml, identical initial weights and one identical
rollout batch (a termination and truncations inside it),
  * our GAE advantages and returns equal SB3's RolloutBuffer.compute_returns_and_advantage, with
    SB3's own treatment of a time limit (gamma V(final observation) folded into the reward);
  * one epoch of our update on one minibatch in the same order gives SB3's train() losses,
    clipped gradients and new weights, to float32 rounding;
  * our running observation and reward statistics equal VecNormalize's over the same stream of
    Pendulum-v1 steps, through episode ends.
Every setting of ours comes from the composed cleanrl config; where SB3's value clipping (the
clipped prediction only) differs from CleanRL's (the max of the two), ``algo.value_clip`` selects it.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

sb3 = pytest.importorskip("stable_baselines3")
from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.buffers import RolloutBuffer  # noqa: E402
from stable_baselines3.common.logger import Logger  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize  # noqa: E402

from wsr_ppo.algos.networks import Actor, Critic  # noqa: E402
from wsr_ppo.algos.ppo import make_batch, update  # noqa: E402
from wsr_ppo.rollout.episodes import Rollout  # noqa: E402
from wsr_ppo.run.config import settings  # noqa: E402

T, N, D = 9, 2, 3  # steps, environments, observation size
GAMMA, LAM, LR = 0.97, 0.9, 3e-4


class _Box(gym.Env):
    """Only the spaces: SB3's PPO is built on them; the batch is given, never collected."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (D,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(D, np.float32), {}

    def step(self, action):
        return np.zeros(D, np.float32), 0.0, False, False, {}


def _settings(*overrides: str):
    """Our update's settings from conf/algo/cleanrl.yaml, as a gym run composes them."""
    from wsr_ppo.run.jobs import compose_training

    cfg = compose_training(["experiment=gym", f"algo.gamma={GAMMA}", f"algo.gae_lambda={LAM}", f"algo.actor_lr={LR}",
                            f"algo.critic_lr={LR}", "algo.anneal_lr=false", *overrides])
    return settings(cfg)


def _batch_data(seed: int = 0):
    """A rollout of T steps on N envs: env 0 terminates at t=3 and is truncated at the last step,
    env 1 is truncated at t=5; where an episode ends, the step reached a final observation that
    is not the next episode's first."""
    rng = np.random.default_rng(seed)
    obs = rng.normal(size=(T + 1, N, D)).astype(np.float32)
    next_obs = obs[1:].copy()
    term, trunc = np.zeros((T, N), bool), np.zeros((T, N), bool)
    term[3, 0], trunc[5, 1], trunc[T - 1, 0] = True, True, True
    for t, e in ((3, 0), (5, 1), (T - 1, 0)):
        next_obs[t, e] = rng.normal(size=D).astype(np.float32)
    return {"obs": obs, "next_obs": next_obs, "actions": rng.normal(size=(T, N, 1)).astype(np.float32),
            "rewards": rng.normal(size=(T, N)).astype(np.float32), "terminated": term, "truncated": trunc}


def _ours(s):
    torch.manual_seed(1)
    a = s.algo
    actor = Actor(D, 1, hidden=tuple(a["actor_hidden"]), log_std_init=-0.3)
    critic = Critic(D, hidden=tuple(a["critic_hidden"]))
    with torch.no_grad():  # a policy that is not the initial one: non-trivial ratios, values and entropy
        for p in list(actor.parameters()) + list(critic.parameters()):
            p.add_(0.1 * torch.randn(p.shape))
    return actor, critic


def _sb3_model(actor, critic, s, clip_range_vf=None):
    a = s.algo
    venv = DummyVecEnv([_Box] * N)
    model = PPO("MlpPolicy", venv, learning_rate=LR, n_steps=T, batch_size=T * N, n_epochs=1, gamma=GAMMA, gae_lambda=LAM,
                clip_range=a["clip_coef"], clip_range_vf=clip_range_vf, ent_coef=a["ent_coef"], vf_coef=a["vf_coef"],
                max_grad_norm=a["max_grad_norm"], normalize_advantage=a["normalize_advantages"], device="cpu", seed=0,
                policy_kwargs={"net_arch": {"pi": list(a["actor_hidden"]), "vf": list(a["critic_hidden"])}, "activation_fn": torch.nn.Tanh})
    p = model.policy
    pairs = [(p.mlp_extractor.policy_net[0], actor.mu[0]), (p.mlp_extractor.policy_net[2], actor.mu[2]), (p.action_net, actor.mu[4]),
             (p.mlp_extractor.value_net[0], critic.v[0]), (p.mlp_extractor.value_net[2], critic.v[2]), (p.value_net, critic.v[4])]
    with torch.no_grad():
        for theirs, mine in pairs:
            theirs.weight.copy_(mine.weight)
            theirs.bias.copy_(mine.bias)
        p.log_std.copy_(actor.log_std)
    model.set_logger(Logger(folder=None, output_formats=[]))  # in memory: SB3's default writes a folder under /tmp per model
    model._setup_learn(total_timesteps=T * N)  # the logger train() records into
    return model, pairs


def _sb3_buffer(model, d):
    """The rollout as SB3's collect_rollouts stores it: V and log-probs from its own policy, a
    truncated step's reward plus gamma V(final observation), episode starts."""
    pol = model.policy
    buf = RolloutBuffer(T, model.observation_space, model.action_space, device="cpu", gamma=GAMMA, gae_lambda=LAM, n_envs=N)
    done = d["terminated"] | d["truncated"]
    with torch.no_grad():
        for t in range(T):
            o = torch.from_numpy(d["obs"][t])
            values, logp, _ = pol.evaluate_actions(o, torch.from_numpy(d["actions"][t]))
            r = d["rewards"][t].copy()
            for e in np.flatnonzero(d["truncated"][t]):
                r[e] += GAMMA * pol.predict_values(torch.from_numpy(d["next_obs"][t, e][None]))[0].item()
            starts = np.ones(N, np.float32) if t == 0 else done[t - 1].astype(np.float32)
            buf.add(d["obs"][t], d["actions"][t], r, starts, values, logp)
        last = pol.predict_values(torch.from_numpy(d["obs"][T]))
    buf.compute_returns_and_advantage(last_values=last, dones=done[T - 1])
    return buf


def _our_rollout(d) -> Rollout:
    tt = {k: torch.from_numpy(v) for k, v in d.items()}
    return Rollout(obs=tt["obs"], actions=tt["actions"], rewards=tt["rewards"], terminated=tt["terminated"], truncated=tt["truncated"],
                   valid=torch.ones((T, N), dtype=torch.bool), next_obs=tt["next_obs"])


def test_our_gae_equals_sb3s_rollout_buffer_through_a_termination_and_truncations():
    s = _settings()
    actor, critic = _ours(s)
    model, _ = _sb3_model(actor, critic, s)
    d = _batch_data()
    buf = _sb3_buffer(model, d)
    batch = make_batch(_our_rollout(d), actor, critic, s.ppo)
    torch.testing.assert_close(batch.advantages.reshape(T, N), torch.from_numpy(buf.advantages), rtol=1.3e-6, atol=1e-6)
    torch.testing.assert_close(batch.returns.reshape(T, N), torch.from_numpy(buf.returns), rtol=1.3e-6, atol=1e-6)
    torch.testing.assert_close(batch.logp.reshape(T, N), torch.from_numpy(buf.log_probs), rtol=1.3e-6, atol=1e-6)
    # the three episode ends matter: without them the advantages differ
    assert not np.allclose(batch.advantages.reshape(T, N).numpy()[:, 1], _no_ends_gae(buf, d)[:, 1], atol=1e-3)


def _no_ends_gae(buf, d):
    """SB3's GAE of the same values with no episode ending anywhere (a control for the test above)."""
    v = buf.values
    adv, last = np.zeros_like(v), 0.0
    nxt = np.concatenate([v[1:], v[-1:]])
    for t in reversed(range(T)):
        last = d["rewards"][t] + GAMMA * nxt[t] - v[t] + GAMMA * LAM * last
        adv[t] = last
    return adv


def _one_update(monkeypatch, epochs: int, *overrides: str, clip_range_vf=None):
    """Our update and SB3's train() from the same weights on the same batch in the same order:
    (our metrics, SB3's logged values, [(SB3 layer, our layer)], {our layer: weights before})."""
    s = _settings(f"algo.update_epochs={epochs}", "algo.num_minibatches=1", *overrides)
    actor, critic = _ours(s)
    model, pairs = _sb3_model(actor, critic, s, clip_range_vf=clip_range_vf)
    model.n_epochs = epochs
    d = _batch_data(seed=3)
    model.rollout_buffer = _sb3_buffer(model, d)
    batch = make_batch(_our_rollout(d), actor, critic, s.ppo)
    env_major = torch.arange(T * N).reshape(T, N).T.reshape(-1)  # SB3 flattens its (T, N) buffer env by env
    for k in ("obs", "actions", "logp", "advantages", "returns", "values"):
        setattr(batch, k, getattr(batch, k)[env_major])
    monkeypatch.setattr(np.random, "permutation", lambda n: np.arange(n))  # SB3's minibatch order: the buffer's
    monkeypatch.setattr(torch, "randperm", lambda n, generator=None: torch.arange(n))  # ours: the batch's
    a = s.algo
    opt_a = torch.optim.Adam(actor.parameters(), lr=a["actor_lr"], eps=a["adam_eps"], fused=True)  # as wsr_ppo.run.gym_train
    opt_c = torch.optim.Adam(critic.parameters(), lr=a["critic_lr"], eps=a["adam_eps"], fused=True)
    before = {id(m): (m.weight.detach().clone(), m.bias.detach().clone()) for _, m in pairs}
    before["log_std"] = actor.log_std.detach().clone()
    out = update(actor, critic, opt_a, opt_c, batch, s.ppo, torch.Generator().manual_seed(0))
    model.train()
    return out, model.logger.name_to_value, pairs, before, actor, model


@pytest.mark.parametrize("epochs, value_clip, clip_coef", [(1, None, 0.2), (2, 0.002, 0.002)])
def test_our_update_is_sb3s_train_losses_gradients_and_new_weights(epochs, value_clip, clip_coef, monkeypatch):
    """One epoch on one minibatch (the first: ratio 1), and two epochs with the ratio and the value
    clipped in the second (SB3's value clipping: algo.value_clip=clipped_prediction)."""
    out, logged, pairs, before, actor, model = _one_update(
        monkeypatch, epochs, "algo.ent_coef=0.01", "algo.vf_coef=0.5", f"algo.clip_coef={clip_coef}",
        f"algo.clip_value={'null' if value_clip is None else value_clip}", "algo.value_clip=clipped_prediction", clip_range_vf=value_clip)
    # on the first minibatch the ratio is 1 and the loss -mean(normalised A) ~ 0: equal to float32 rounding of the mean
    assert out["losses/policy_loss"] == pytest.approx(logged["train/policy_gradient_loss"], rel=1e-5, abs=1e-7)
    assert out["losses/value_loss"] == pytest.approx(logged["train/value_loss"], rel=1e-6)
    assert -out["losses/entropy"] == pytest.approx(logged["train/entropy_loss"], rel=1e-6)
    assert out["losses/clipfrac"] == pytest.approx(logged["train/clip_fraction"], abs=1e-9)
    if epochs == 1:  # SB3 logs the approx KL of its last epoch only, ours over all
        assert out["losses/approx_kl"] == pytest.approx(logged["train/approx_kl"], rel=1e-5, abs=1e-7)  # ratio 1: ~0
    else:
        assert out["losses/clipfrac"] > 0  # the second epoch's ratio was clipped: the clip is compared too
    for theirs, mine in pairs:  # the clipped gradients of the last step and the new weights
        for t_p, m_p, m_0 in ((theirs.weight, mine.weight, before[id(mine)][0]), (theirs.bias, mine.bias, before[id(mine)][1])):
            # float32 rounding of sums with cancellation: relative to the layer's largest gradient (the CPU's
            # kernels move the small elements: 2e-8 under ATEN_CPU_CAPABILITY=default where avx2/avx512 agree to 1e-8)
            torch.testing.assert_close(m_p.grad, t_p.grad, rtol=1e-5, atol=1e-5 * float(t_p.grad.abs().max()))
            torch.testing.assert_close(m_p.detach(), t_p.detach(), rtol=1.3e-6, atol=1e-8)  # new weights: float32 rounding
            assert (m_p.detach() - m_0).abs().max() > 1e-5  # and the steps moved them (Adam's first step: ~lr)
    torch.testing.assert_close(actor.log_std.grad, model.policy.log_std.grad, rtol=1e-5, atol=1e-8)
    torch.testing.assert_close(actor.log_std.detach(), model.policy.log_std.detach(), rtol=1.3e-6, atol=1e-8)
    assert (actor.log_std.detach() != before["log_std"]).all()


@pytest.mark.parametrize("mismatch", ["algo.adv_norm_std=population", "algo.value_clip=max"])
def test_each_mismatched_convention_is_seen_by_the_comparison(mismatch, monkeypatch):
    """The paper trainer's population std, and CleanRL's max-style value clipping: each moves the
    update away from SB3's by far more than float rounding (so the tests above can fail)."""
    out, logged, pairs, *_ = _one_update(monkeypatch, 2, "algo.clip_coef=0.002", "algo.clip_value=0.002", "algo.adv_norm_std=unbiased",
                                         "algo.value_clip=clipped_prediction", mismatch, clip_range_vf=0.002)
    theirs, mine = pairs[-1] if mismatch.startswith("algo.value_clip") else pairs[2]  # the value head / the action head
    assert not torch.allclose(mine.weight.grad, theirs.weight.grad, rtol=1e-3, atol=1e-6)


def test_our_running_statistics_equal_vecnormalizes_over_the_same_stream():
    from wsr_ppo.rollout.fixed_steps import StepCollector
    from wsr_ppo.rollout.gym_env import GymSettings, check_env, make_vector_env, to_env_action
    from wsr_ppo.rollout.normalization import ObsNormalizer, RewardNormalizer

    g = GymSettings(id="Pendulum-v1", num_envs=2, normalize_obs=True, normalize_reward=True)
    spaces = check_env(g)
    steps, gamma, seed = 450, 0.99, 7  # two time limits (200 steps) inside the stream
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, 2, 1)).astype(np.float32)

    class Replay:  # the actor replaced by the recorded actions
        t = 0

        def sample(self, obs, generator=None):
            Replay.t += 1
            return torch.from_numpy(actions[Replay.t - 1])

    ours = StepCollector(make_vector_env(g, 0), spaces, steps, ObsNormalizer((3,), True, 10.0), RewardNormalizer(2, True, 10.0, gamma))
    ours.reset(seed)
    ro, episodes = ours.collect(Replay(), torch.Generator())
    assert len(episodes) == 4 and not any(e.terminated for e in episodes)
    theirs = VecNormalize(DummyVecEnv([lambda: gym.make("Pendulum-v1")] * 2), norm_obs=True, norm_reward=True, clip_obs=10.0, clip_reward=10.0, gamma=gamma)
    theirs.seed(seed)
    first = theirs.reset()
    np.testing.assert_allclose(ro.obs[0].numpy(), first, rtol=1e-6, atol=1e-7)
    for t in range(steps):
        # the env action ours sends (its [-1, 1] mapped onto Pendulum's [-2, 2])
        obs, rew, done, infos = theirs.step(to_env_action(actions[t].astype(np.float64), spaces.low, spaces.high).astype(np.float32))
        np.testing.assert_allclose(ro.obs[t + 1].numpy(), obs, rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(ro.rewards[t].numpy(), rew, rtol=1e-6, atol=1e-7)
        for e in np.flatnonzero(done):  # the final observation, normalised without updating the statistics
            np.testing.assert_allclose(ro.next_obs[t, e].numpy(), infos[e]["terminal_observation"], rtol=1e-6, atol=1e-7)
    # SB3 takes each batch's mean and variance of the float32 observations in float32 and keeps the
    # rewards as float32 (DummyVecEnv's buffer), ours both in float64: they agree to float32 rounding
    np.testing.assert_allclose(ours.obs_norm.rms.mean, theirs.obs_rms.mean, rtol=1e-6)
    np.testing.assert_allclose(ours.obs_norm.rms.var, theirs.obs_rms.var, rtol=1e-6)
    assert ours.obs_norm.rms.count == theirs.obs_rms.count == 1e-4 + 2 * (steps + 1)
    np.testing.assert_allclose(ours.rew_norm.rms.var, theirs.ret_rms.var, rtol=1e-6)
    assert ours.rew_norm.rms.count == theirs.ret_rms.count
    np.testing.assert_allclose(ours.rew_norm.returns, theirs.returns, rtol=1e-6)
