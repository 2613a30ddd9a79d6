"""SAC: the loss pieces against hand computation, one update on a fixed batch, truncation in the
replay buffer, and `algo=sac` through the shared trainer (tags, checkpoint, exact resume)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from wsr_ppo.run import checkpoint
from wsr_ppo.run.config import settings
from wsr_ppo.rollout.backends import InProcess
from wsr_ppo.algos.sac import SAC, SACSettings, actor_objective, critic_target, squashed_log_prob, temperature_loss
from wsr_ppo.run.train import CHECKPOINT, load_actor, train
from tests.test_trainer import compose_cfg

SAC_SMOKE = ("experiment=smoke_sac", "progress=false", "algo.hidden=[16,16]", "algo.buffer_size=2000")


def sac_cfg(tmp_path: Path, name: str, *extra: str) -> dict:
    return OmegaConf.to_container(compose_cfg(*SAC_SMOKE, f"run_dir={tmp_path / name}", *extra), resolve=True)


# ----------------------------------------------------------------------------- loss pieces
def test_squashed_log_prob_is_the_change_of_variables():
    mu, log_std = torch.tensor([[0.3], [-1.2], [2.0]]), torch.tensor([[-0.5], [0.1], [0.4]])
    u = torch.tensor([[0.9], [-2.5], [4.0]])  # 4.0: tanh saturates, the stable form must stay finite
    expected = []
    for m, ls, uu in zip(mu[:, 0].tolist(), log_std[:, 0].tolist(), u[:, 0].tolist()):
        sigma = math.exp(ls)
        normal = -0.5 * ((uu - m) / sigma) ** 2 - math.log(sigma) - 0.5 * math.log(2 * math.pi)
        expected.append(normal - math.log(1.0 - math.tanh(uu) ** 2))
    torch.testing.assert_close(squashed_log_prob(u, mu, log_std), torch.tensor(expected), rtol=1e-5, atol=1e-5)
    dist = torch.distributions.TransformedDistribution(torch.distributions.Normal(mu, log_std.exp()),
                                                       [torch.distributions.TanhTransform()])
    torch.testing.assert_close(squashed_log_prob(u[:2], mu[:2], log_std[:2]), dist.log_prob(torch.tanh(u))[:2, 0], rtol=1e-4, atol=1e-4)


def test_critic_target_actor_and_temperature_losses_by_hand():
    r, term = torch.tensor([1.0, -2.0, 0.5]), torch.tensor([0.0, 1.0, 0.0])
    q1n, q2n, logpn = torch.tensor([10.0, 7.0, -3.0]), torch.tensor([8.0, 9.0, -1.0]), torch.tensor([-0.5, 0.2, 1.0])
    y = critic_target(r, term, q1n, q2n, logpn, alpha=0.1, gamma=0.9)
    # min(Q') - alpha logp: 8.05, (terminal), -3.1
    torch.testing.assert_close(y, torch.tensor([1.0 + 0.9 * 8.05, -2.0, 0.5 + 0.9 * -3.1]))
    q1p, q2p, logp = torch.tensor([1.0, 4.0]), torch.tensor([2.0, 3.0]), torch.tensor([-1.0, 0.5])
    torch.testing.assert_close(actor_objective(q1p, q2p, logp, alpha=0.2), torch.tensor(((0.2 * -1 - 1) + (0.2 * 0.5 - 3)) / 2))
    log_alpha = torch.tensor(math.log(0.2), requires_grad=True)
    loss = temperature_loss(log_alpha, logp, target_entropy=-1.0)
    torch.testing.assert_close(loss, torch.tensor(-0.2 * ((-1 - 1) + (0.5 - 1)) / 2))
    loss.backward()  # d/dlog_alpha = loss itself (alpha = exp(log_alpha)); logp gets no gradient
    torch.testing.assert_close(log_alpha.grad, loss.detach())


def test_one_update_on_a_fixed_batch_equals_the_formulas():
    torch.manual_seed(0)
    agent = SAC(SACSettings(gamma=0.9, tau=0.5, buffer_size=64, alpha_init=0.3), hidden=(8, 8))
    for p in agent.qf1_target.parameters():  # targets that differ from the online networks
        p.data.add_(0.1)
    obs, nxt = torch.randn(5, 2), torch.randn(5, 2)
    act, rew, term = torch.rand(5, 1) * 2 - 1, torch.randn(5), torch.tensor([0.0, 0.0, 1.0, 0.0, 0.0])
    nets = {k: {n: t.clone() for n, t in getattr(agent, k).state_dict().items()} for k in ("qf1", "qf2", "qf1_target", "qf2_target")}
    gen = torch.Generator().manual_seed(7)
    state = gen.get_state()
    # by hand, with the same noise: a' = tanh(mu' + sigma' eps), target from the target networks
    with torch.no_grad():
        mu, log_std = agent.actor(nxt)
        eps = torch.randn(mu.shape, generator=torch.Generator().set_state(state))
        u = mu + log_std.exp() * eps
        a2 = torch.tanh(u)
        logp2 = (torch.distributions.Normal(mu, log_std.exp()).log_prob(u) - torch.log(1 - a2**2)).sum(-1)
        y = rew + 0.9 * (1 - term) * (torch.minimum(agent.qf1_target(nxt, a2), agent.qf2_target(nxt, a2)) - 0.3 * logp2)
        expected_qf = ((agent.qf1(obs, act) - y) ** 2).mean() + ((agent.qf2(obs, act) - y) ** 2).mean()
    losses = agent.update((obs, act, rew, nxt, term), gen)
    torch.testing.assert_close(losses[0], expected_qf, rtol=1e-4, atol=1e-5)
    torch.testing.assert_close(losses[3], torch.tensor(0.3))  # alpha used in this step
    # Polyak: target' = tau * online' + (1 - tau) * target (tau = 0.5)
    for k, online in (("qf1_target", "qf1"), ("qf2_target", "qf2")):
        new_online = getattr(agent, online).state_dict()
        for n, t in getattr(agent, k).state_dict().items():
            torch.testing.assert_close(t, 0.5 * new_online[n] + 0.5 * nets[k][n])
    # temperature: loss -alpha (log pi + H_target) = -alpha (H_target - entropy); its gradient in
    # log alpha is the loss itself, and Adam's first step moves by lr against its sign
    entropy, alpha_loss = losses[5].item(), losses[4].item()
    assert alpha_loss == pytest.approx(-0.3 * (agent.target_entropy - entropy), rel=1e-5)
    assert agent.log_alpha.item() == pytest.approx(math.log(0.3) - agent.s.alpha_lr * math.copysign(1.0, alpha_loss), abs=1e-7)


def test_actor_output_is_inside_the_action_space_and_deterministic_is_tanh_mean():
    torch.manual_seed(1)
    agent = SAC(SACSettings(buffer_size=8), hidden=(8, 8))
    obs = torch.randn(100, 2)
    a, logp = agent.actor.act(obs, generator=torch.Generator().manual_seed(0))
    with torch.no_grad():  # by hand, with the same noise: a = tanh(u), u ~ N(mu, sigma), and the tanh Jacobian
        mu, log_std = agent.actor(obs)
        u = mu + log_std.exp() * torch.randn(mu.shape, generator=torch.Generator().manual_seed(0))
        expect = (torch.distributions.Normal(mu, log_std.exp()).log_prob(u) - torch.log(1.0 - torch.tanh(u) ** 2)).sum(-1)
    torch.testing.assert_close(a, torch.tanh(u))
    torch.testing.assert_close(logp, expect, rtol=1e-4, atol=1e-4)
    far, logp_far = agent.actor.act(obs * 1e4, generator=torch.Generator().manual_seed(0))  # saturated: still finite
    assert (far.abs() <= 1).all() and torch.isfinite(logp_far).all()
    det, _ = agent.actor.act(obs, deterministic=True)
    torch.testing.assert_close(det, torch.tanh(agent.actor(obs)[0]))


# ----------------------------------------------------------------------------- truncation
@pytest.mark.parametrize("case", ["truncated", "terminated"])
def test_replay_stores_terminations_only_for_true_ends(case):
    over = ["env.episode.max_steps=30"] if case == "truncated" else ["env.episode.safe_v_max=0.002", "env.episode.max_steps=300"]
    s = settings(compose_cfg(*SAC_SMOKE, *over))
    agent = SAC(s.sac, hidden=(8, 8))
    backend = InProcess(s.env, 4)
    episodes, _ = agent.collect(backend, s.env.episode.max_steps, seed=3, generator=torch.Generator().manual_seed(0))
    n = len(agent.buffer)
    assert n == episodes.lengths.sum()  # one transition per live step, none after an episode's end
    term = agent.buffer.terminated[:n]
    if case == "truncated":  # the time limit: every episode runs out, none is a true end
        assert (episodes.lengths == 30).all() and term.sum() == 0
    else:  # leaving the safe speed ends the episode: exactly one terminal transition per episode
        assert (episodes.lengths < 300).all() and term.sum() == 4


# ----------------------------------------------------------------------------- through the trainer
@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:.*torch.jit.load.*:DeprecationWarning")
def test_sac_trains_from_the_shared_entry_point_and_logs_its_tags(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    summary = train(sac_cfg(tmp_path, "run"))
    run = Path(summary["run_dir"])
    assert summary["algo"] == "sac" and summary["episodes"] == 8
    acc = EventAccumulator(str(run / "tb"))
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    for tag in ("losses/qf_loss", "losses/actor_loss", "losses/alpha", "losses/alpha_loss", "losses/qf1_values",
                "charts/episodic_return", "charts/success_rate", "eval/success_rate"):
        assert tag in tags, tag
    assert all(math.isfinite(e.value) for e in acc.Scalars("losses/qf_loss"))
    actor, s = load_actor(run)
    assert s.algo["kind"] == "sac" and (run / "policy.ts").is_file()
    ts = torch.jit.load(str(run / "policy.ts"))
    state = torch.tensor([[2.5, 0.0], [1.0, -0.03]])
    expected = (actor.act(state / torch.tensor([2.5, 0.05]), deterministic=True)[0][:, 0] + 1.0) * 900.0
    torch.testing.assert_close(ts(state), expected)


def _state(run: Path) -> dict[str, torch.Tensor]:
    st = checkpoint.load(run / CHECKPOINT)
    out = {f"{n}.{k}": v for n in ("actor", "qf1", "qf2", "qf1_target", "qf2_target") for k, v in st[n].items()}
    out.update({f"buffer.{k}": v for k, v in st["buffer"].items() if torch.is_tensor(v)})
    out["log_alpha"], out["generator"] = st["log_alpha"], st["generator"]
    for n in ("opt_actor", "opt_q"):
        for pid, pstate in st[n]["state"].items():
            out.update({f"{n}.{pid}.{k}": v for k, v in pstate.items() if torch.is_tensor(v)})
    return out


@pytest.mark.slow
def test_sac_resume_continues_exactly_like_an_uninterrupted_run(tmp_path):
    extra = ("total_episodes=12", "checkpoint_every=1")
    train(sac_cfg(tmp_path, "full", *extra))
    part = train(sac_cfg(tmp_path, "part", *extra), stop_after_iterations=2)
    assert part["stopped"] and checkpoint.load(tmp_path / "part" / CHECKPOINT)["iteration"] == 2
    train({"resume": str(tmp_path / "part")})
    for name in ("episodes.csv", "iterations.csv"):
        assert (tmp_path / "part" / name).read_text() == (tmp_path / "full" / name).read_text()
    a, b = _state(tmp_path / "full"), _state(tmp_path / "part")
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    with open(tmp_path / "full" / "iterations.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3 and all(np.isfinite(float(r[k])) for r in rows[1:] for k in ("losses/qf_loss", "losses/actor_loss", "losses/alpha"))


def test_sac_config_errors_name_the_key():
    from wsr_ppo.run.config import ConfigError

    for over, key in (("algo.tau=0", "algo.tau"), ("algo.batch_size=0", "algo.batch_size"), ("algo.clip_coef=0.2", "algo.clip_coef"),
                      ("algo.kind=ddpg", "algo.kind")):
        c = OmegaConf.to_container(compose_cfg("algo=sac"), resolve=True)
        k, _, v = over.partition("=")
        c["algo"][k.split(".")[1]] = float(v) if v[0].isdigit() else v
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            settings(c)
