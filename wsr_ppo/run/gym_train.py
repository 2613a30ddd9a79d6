"""The training loop of a Gymnasium run (``env.kind: gym``), called by ``wsr_ppo.run.train.train``.

One iteration = ``rollout.num_steps`` steps of each of ``env.num_envs`` environments
(wsr_ppo.rollout.fixed_steps), then the same GAE and PPO update as the arresting gear (wsr_ppo.algos.ppo).
Run directory, checkpoint, logs and export as wsr_ppo.run.train documents, with these differences:
  * TensorBoard's step is the env step (CleanRL's global_step); episodes.csv holds every episode
    that ended (env, step, return, length, terminated);
  * the checkpoint also holds the normalisation statistics; a resumed run continues networks,
    optimisers, statistics and random streams, and restarts the environments (an episode in
    progress at the checkpoint is cut: a Gymnasium env's state cannot be saved in general);
  * policy.ts maps a raw observation to an action in the env's units, normalisation included;
  * the evaluation runs ``eval.episodes`` episodes (seeds eval.seed + k) with frozen statistics.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from pathlib import Path

import numpy as np
import torch
from tqdm.auto import tqdm

from wsr_ppo.run.provenance import versions
from wsr_ppo.run import checkpoint
from wsr_ppo.analysis import plots
from wsr_ppo.run.checkpoint import CheckpointError
from wsr_ppo.run.config import Settings
from wsr_ppo.run.export import export_gym_onnx, export_gym_policy
from wsr_ppo.rollout.fixed_steps import StepCollector
from wsr_ppo.rollout.gym_env import Spaces, deterministic_action, make_vector_env, to_env_action
from wsr_ppo.run.logger import RunLogger
from wsr_ppo.algos.critic_process import start_if_useful
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.rollout.normalization import ObsNormalizer, RewardNormalizer
from wsr_ppo.algos.ppo import anneal_lr, make_batch, update

EPISODE_FIELDS = ("episode", "iteration", "env", "step", "return", "length", "terminated")


def reset_seed(seed: int, iteration: int) -> int:
    """Seed of the environments' reset at a run's start (iteration 0) or its resumption."""
    return int(np.random.SeedSequence([seed, iteration, 1]).generate_state(1, np.uint32)[0])


class GymPPO:
    """Networks (CleanRL's 64-64 tanh unless algo says otherwise), optimisers, normalisers."""

    def __init__(self, s: Settings, spaces: Spaces):
        a, g = s.algo, s.gym
        torch.manual_seed(s.top["seed"])
        self.actor = Actor(spaces.obs_dim, spaces.act_dim, hidden=tuple(a["actor_hidden"]), log_std_init=a["log_std_init"], ortho_init=a["ortho_init"])
        self.critic = Critic(spaces.obs_dim, hidden=tuple(a["critic_hidden"]), ortho_init=a["ortho_init"])
        self.opt_actor = torch.optim.Adam(self.actor.parameters(), lr=a["actor_lr"], eps=a["adam_eps"], fused=True)
        self.opt_critic = torch.optim.Adam(self.critic.parameters(), lr=a["critic_lr"], eps=a["adam_eps"], fused=True)
        self.obs_norm = ObsNormalizer((spaces.obs_dim,), g.normalize_obs, g.clip_obs)
        self.rew_norm = RewardNormalizer(g.num_envs, g.normalize_reward, g.clip_reward, a["gamma"])

    def state_dict(self) -> dict:
        return {"actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
                "opt_actor": self.opt_actor.state_dict(), "opt_critic": self.opt_critic.state_dict(),
                "obs_norm": self.obs_norm.state_dict(), "rew_norm": self.rew_norm.state_dict()}

    def load_state_dict(self, state: dict, what: str) -> None:
        try:
            self.actor.load_state_dict(state["actor"])
            self.critic.load_state_dict(state["critic"])
            self.opt_actor.load_state_dict(state["opt_actor"])
            self.opt_critic.load_state_dict(state["opt_critic"])
            self.obs_norm.load_state_dict(state["obs_norm"])
            self.rew_norm.load_state_dict(state["rew_norm"])
        except (RuntimeError, ValueError, KeyError) as exc:
            raise CheckpointError(f"{what}: {str(exc).splitlines()[0]}") from exc


def evaluate(actor, obs_norm: ObsNormalizer, s: Settings, spaces: Spaces, deterministic: bool) -> dict:
    """Mean and spread of the return over eval.episodes episodes of one env (seeds eval.seed + k)."""
    import gymnasium as gym

    env = gym.make(s.gym.id, **s.gym.kwargs)
    gen = torch.Generator().manual_seed(s.eval["seed"])
    returns, lengths = [], []
    try:
        for k in range(s.eval["episodes"]):
            raw, _ = env.reset(seed=s.eval["seed"] + k)
            ret, n, done = 0.0, 0, False
            while not done:
                obs = torch.from_numpy(obs_norm(raw[None], update=False))
                u = deterministic_action(actor, obs) if deterministic else actor.sample(obs, gen)
                raw, r, te, tr, _ = env.step(to_env_action(u[0].numpy().astype(np.float64), spaces.low, spaces.high, spaces.action_map).astype(np.float32))
                ret, n, done = ret + float(r), n + 1, te or tr
            returns.append(ret)
            lengths.append(n)
    finally:
        env.close()
    r = np.asarray(returns)
    return {"episodes": int(r.size), "return_mean": float(r.mean()), "return_std": float(r.std()),
            "return_min": float(r.min()), "return_max": float(r.max()), "length_mean": float(np.mean(lengths)), "returns": r.tolist()}


def train_gym(s: Settings, spaces: Spaces, run_dir: Path, state: dict | None, stop_after_iterations: int | None) -> dict:
    """The loop (after wsr_ppo.run.train.train has validated the config and the env, and prepared run_dir)."""
    top, g, r = s.top, s.gym, s.rollout
    agent = GymPPO(s, spaces)
    gen = torch.Generator().manual_seed(top["seed"])
    it0 = episodes = env_steps = 0
    elapsed = 0.0
    ckpt = run_dir / checkpoint.IN_RUN
    if state:
        agent.load_state_dict(state, f"checkpoint {ckpt} does not match the networks of {run_dir / 'config.yaml'}")
        gen.set_state(state["generator"])
        it0, episodes, env_steps, elapsed = state["iteration"], state["episodes"], state["env_steps"], state["elapsed_s"]
        print(f"resuming {run_dir} from iteration {it0} / step {env_steps} of {top['total_steps']}", flush=True)
    else:
        print(f"{'restarting' if state is not None else 'starting'} {run_dir}: {s.num_iterations} iterations of "
              f"{g.num_envs} x {r['num_steps']} steps on {g.id}", flush=True)

    def save_checkpoint() -> None:
        checkpoint.save(ckpt, {**agent.state_dict(), "generator": gen.get_state(), "iteration": it, "episodes": episodes,
                               "env_steps": env_steps, "elapsed_s": elapsed, "config": {**s.cfg, "run_dir": str(run_dir), "resume": None}})

    venv = make_vector_env(g, r["num_workers"])
    critic_process = start_if_useful(top, s.ppo)
    collector = StepCollector(venv, spaces, r["num_steps"], agent.obs_norm, agent.rew_norm)
    collector.reset(g.reset_seed if g.reset_seed is not None and it0 == 0 else reset_seed(top["seed"], it0))
    resuming = state is not None
    logger = RunLogger(run_dir, s.cfg, resume_episodes=episodes if resuming else None, resume_iteration=it0 if resuming else None,
                       episode_fields=EPISODE_FIELDS, resume_step=env_steps if resuming else None)
    batch_steps = g.num_envs * r["num_steps"]
    bar = tqdm(total=s.num_iterations * batch_steps, initial=env_steps, unit="step", disable=not top["progress"], dynamic_ncols=True)
    it = it0
    try:
        for it in range(it0, s.num_iterations):
            if s.algo["anneal_lr"]:
                anneal_lr(agent.opt_actor, agent.opt_critic, s.algo, it, s.num_iterations)
            t0 = time.perf_counter()
            ro, ended = collector.collect(agent.actor, gen)
            t1 = time.perf_counter()
            batch = make_batch(ro, agent.actor, agent.critic, s.ppo)
            losses = update(agent.actor, agent.critic, agent.opt_actor, agent.opt_critic, batch, s.ppo, gen, where=f"iteration {it}",
                            critic_process=critic_process)
            t2 = time.perf_counter()
            step0 = env_steps
            env_steps += batch_steps
            elapsed += t2 - t0
            rets = np.array([e.ret for e in ended])
            metrics = {
                "iteration": it, "episodes": episodes + len(ended), "charts/env_steps": env_steps,
                "charts/episodic_return": float(rets.mean()) if rets.size else math.nan,
                "charts/episodic_length": float(np.mean([e.length for e in ended])) if ended else math.nan,
                "charts/episodes_ended": len(ended), "charts/learning_rate": agent.opt_actor.param_groups[0]["lr"],
                **losses, "charts/SPS": batch_steps / (t2 - t0), "time/rollout_s": t1 - t0, "time/update_s": t2 - t1, "time/elapsed_s": elapsed,
            }
            logger.iteration(env_steps, metrics)
            logger.episodes([{"episode": episodes + k, "iteration": it, "env": e.env, "step": step0 + g.num_envs * (e.t + 1),
                              "return": e.ret, "length": e.length, "terminated": e.terminated} for k, e in enumerate(ended)])
            episodes += len(ended)
            it += 1
            if it % top["checkpoint_every"] == 0 or it == s.num_iterations:
                save_checkpoint()
            bar.update(batch_steps)
            if rets.size:
                bar.set_postfix(ret=f"{rets.mean():.1f}")
            if stop_after_iterations is not None and it - it0 >= stop_after_iterations and it < s.num_iterations:
                return {"run_dir": str(run_dir), "iterations": it, "env_steps": env_steps, "stopped": True}
    finally:
        bar.close()
        venv.close()
        if critic_process is not None:
            critic_process.close()
        if it < s.num_iterations:
            logger.close()

    try:
        actor = agent.actor.eval()
        export_gym_policy(actor, agent.obs_norm, spaces, run_dir / "policy.ts")
        if top["onnx"]:
            export_gym_onnx(actor, agent.obs_norm, spaces, run_dir / "policy.onnx")
        det = evaluate(actor, agent.obs_norm, s, spaces, deterministic=True)
        sto = evaluate(actor, agent.obs_norm, s, spaces, deterministic=False)
        for key in ("return_mean", "return_std", "length_mean"):
            logger.tb.add_scalar(f"eval/{key}", det[key], env_steps)
        logger.tb.add_scalar("eval/stochastic_return_mean", sto["return_mean"], env_steps)
    finally:
        logger.close()
    with (run_dir / "evaluation.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(("episode", "seed", "return_deterministic", "return_stochastic"))
        w.writerows((k, s.eval["seed"] + k, a, b) for k, (a, b) in enumerate(zip(det.pop("returns"), sto.pop("returns"))))
    plots.step_learning_curve(run_dir / "episodes.csv", run_dir / "learning_curve.png", title=f"{s.algo['name']} on {g.id}, seed {top['seed']}")
    summary = {"run_dir": str(run_dir), "algo": s.algo["name"], "env_id": g.id, "seed": top["seed"], "iterations": it, "episodes": episodes,
               "env_steps": env_steps, "train_time_s": round(elapsed, 2), "eval_deterministic": det, "eval_stochastic": sto,
               "versions": versions()}
    tmp = run_dir / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2))
    os.replace(tmp, run_dir / "summary.json")
    return summary
