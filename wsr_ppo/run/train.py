"""``train(cfg)``: a training run, callable with or without Hydra.

One iteration = one batch of ``algo.batch_episodes`` complete episodes (one per environment
slot, stepped by the rollout backend) and the agent's learning on them -> log -> maybe checkpoint.
With a critic process (``update_processes: 2``) an iteration's critics finish during the next
rollout, and its row is logged then; a checkpoint waits for them.
The agent is chosen by ``algo.kind``:
  ppo  WSR-E-PPO (Algorithm 1) and its ablations: collect, then GAE and K epochs of PPO;
  sac  Soft Actor-Critic: gradient steps interleaved with the collection (wsr_ppo/algos/sac.py).
Both share everything else here: run directory, seeding, logs, checkpoints, resume, export,
evaluation.

Run directory (``run_dir``):
  config.yaml          the resolved config (the run is defined by it; ``resume`` reads it)
  checkpoints/last.pt  the agent (networks, optimisers; SAC also its temperature and replay
                       buffer), RNG state, counters (atomic, every ``checkpoint_every``
                       iterations and at the end)
  tb/, episodes.csv, iterations.csv   logs (wsr_ppo.run.logger)
  policy.ts            the deterministic actor with observation scaling (TorchScript), and
                       policy.onnx with onnx=true (export extra)
  learning_curve.png, evaluation.png, evaluation.csv, summary.json   at the end

Seeding: ``seed`` fixes the network initialisation, the action noise and minibatch order (one
torch.Generator), and each iteration's scenario draws (``iteration_seed(seed, i)``, per global
environment index). Same seed and config give bitwise-identical runs for any rollout.num_workers.
"""

from __future__ import annotations

import functools
import json
import math
import os
import time
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf
from tqdm.auto import tqdm

from envs.scenarios import nominal_dock_push
from wsr_ppo.run import checkpoint
from wsr_ppo.analysis import plots
from wsr_ppo.run.checkpoint import CheckpointError
from wsr_ppo.run.config import ConfigError, Settings, settings, to_container
from wsr_ppo.run.resume import RESUME_MAY_CHANGE, resolve  # noqa: F401  (RESUME_MAY_CHANGE: re-exported)
from wsr_ppo.analysis.evaluation import evaluate
from wsr_ppo.algos.critic_process import start_if_useful
from wsr_ppo.algos.features import feature_layer
from wsr_ppo.algos.lagrange import make_multiplier
from wsr_ppo.run.export import export_onnx, export_torchscript, onnx_available
from wsr_ppo.run.bookkeeping import batch_charts, episode_rows
from wsr_ppo.run.logger import EPISODE_FIELDS, RunLogger
from wsr_ppo.run.provenance import versions
from wsr_ppo.algos.networks import Actor, Critic
from wsr_ppo.algos.residual import Residual
from wsr_ppo.algos.saute import SafetyBudget
from wsr_ppo.algos.ppo import anneal_lr, make_batch, start_update
from wsr_ppo.algos.pretrain import pretrain
from wsr_ppo.rollout.backends import make_backend
from wsr_ppo.rollout.braking_curve import BrakingCurveInput
from wsr_ppo.rollout.episodes import Collector
from wsr_ppo.rollout.history import ACCEL_SCALE, ResponseHistory
from wsr_ppo.algos.sac import SAC, SquashedGaussianActor

CHECKPOINT = checkpoint.IN_RUN


def iteration_seed(seed: int, iteration: int) -> int:
    """Seed of the scenario draws of one iteration (independent streams per (seed, iteration))."""
    return int(np.random.SeedSequence([seed, iteration]).generate_state(1, np.uint64)[0] >> np.uint64(1))


def _prepare_dir(run_dir: Path, resuming: bool) -> None:
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        probe = run_dir / ".write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise ConfigError(f"run_dir: cannot write to {run_dir} ({exc.strerror or exc})") from exc
    if not resuming and (run_dir / CHECKPOINT).exists():
        raise ConfigError(f"run_dir: {run_dir} already holds a run; pass resume={run_dir} to continue it")
    for stale in (run_dir / CHECKPOINT).parent.glob(f".{CHECKPOINT.name}.*.tmp"):  # a write cut by a kill
        stale.unlink()


def build(s: Settings) -> tuple[Actor, Critic, torch.optim.Adam, torch.optim.Adam]:
    """Networks (Table 2) and their separate Adam optimisers (Table 4), seeded by ``seed``."""
    a = s.algo
    torch.manual_seed(s.top["seed"])
    actor = ppo_actor(s)
    critic = ppo_critic(s)
    # fused: one kernel per step for all parameters (~25% faster updates on CPU, same maths)
    opt_a = torch.optim.Adam(actor.parameters(), lr=a["actor_lr"], eps=a["adam_eps"], fused=True)
    opt_c = torch.optim.Adam(critic.parameters(), lr=a["critic_lr"], eps=a["adam_eps"], fused=True)
    return actor, critic, opt_a, opt_c


def _features(s: Settings) -> dict:
    """The networks' inputs: the observation (with the plant-response inputs of ``algo.history``)
    and the fixed features of ``algo.features``."""
    features, extra = feature_layer(s.algo.get("features"), s.env, s.algo.get("history_pull_scale", ACCEL_SCALE))
    h = response_history(s)
    return {"obs_dim": 2 + (h.inputs if h else 0) + bool(s.algo.get("saute")) + bool(s.algo.get("told_push"))
            + bool(s.algo.get("braking_curve")), "features": features, "extra": extra}


def ppo_actor(s: Settings) -> Actor:
    """The PPO actor of a config (Table 2, with the inputs of ``algo.history`` and ``algo.features``)."""
    a = s.algo
    return _history_init(s, Actor(hidden=tuple(a["actor_hidden"]), log_std_init=a["log_std_init"], ortho_init=a["ortho_init"],
                                  history=a.get("history") or 0, history_pull=bool(a.get("history") and a.get("history_pull")),
                                  history_response=a.get("history_response", True), history_pull_scale=a.get("history_pull_scale", ACCEL_SCALE),
                                  residual=a.get("residual"), saute=a.get("saute"), told_push=bool(a.get("told_push")), braking_curve=bool(a.get("braking_curve")),
                                  braking_curve_box=a.get("braking_curve_box", "zero"), **_features(s)))


def ppo_critic(s: Settings) -> Critic:
    """A PPO critic of a config (Table 2; the value critic, and the cost critic under ``algo.constraint``)."""
    return _history_init(s, Critic(hidden=tuple(s.algo["critic_hidden"]), ortho_init=s.algo["ortho_init"], **_features(s)))


def _history_init(s: Settings, net):
    """With ``algo.history_zero_init``: the first layer's weights on the plant-response inputs set
    to 0, so the network starts by ignoring them (their gradients are not 0: it learns to read them)."""
    h = response_history(s)
    if h and s.algo.get("history_zero_init"):
        first = next(m for m in net.modules() if isinstance(m, torch.nn.Linear))
        with torch.no_grad():
            first.weight[:, 2 : 2 + h.inputs] = 0.0
    return net


def response_history(s: Settings) -> ResponseHistory | None:
    """The rollout's plant-response inputs of ``algo.history`` (None: off), reading the cable's pull
    with ``algo.history_pull`` (the drift estimate uses the nominal UUV mass), without the mean
    acceleration and command under ``algo.history_response: false``; the drift estimate in units of
    ``algo.history_pull_scale`` [m/s^2]."""
    w = s.algo.get("history")
    mass = s.env.uuv.mass if s.algo.get("history_pull") else None
    return ResponseHistory(w, s.env.episode.dt, s.env.reward.v_max, mass, s.algo.get("history_response", True),
                           s.algo.get("history_pull_scale", ACCEL_SCALE)) if w else None


class PPOAgent:
    """WSR-E-PPO and its ablations (``algo.kind: ppo``) in the trainer's interface; with
    ``algo.constraint`` PPO-Lagrangian: a cost critic and a Lagrange multiplier on the episode
    cost of ``info["cost"]`` (wsr_ppo.algos.lagrange)."""

    def __init__(self, s: Settings):
        self.s = s
        self.actor, self.critic, self.opt_actor, self.opt_critic = build(s)
        self.collector = None
        self.critic_process = None  # set by the trainer: wsr_ppo.algos.critic_process.CriticProcess
        self.finish = None  # the last iteration's metrics (iteration's second value): they wait for its critics
        self.constraint = c = s.algo.get("constraint")
        if c:  # built after the actor and critic, so their initialisation is that of the unconstrained run
            self.cost_critic = ppo_critic(s)
            self.opt_cost = torch.optim.Adam(self.cost_critic.parameters(), lr=c["cost_critic_lr"], eps=s.algo["adam_eps"], fused=True)
            self.multiplier = make_multiplier(c)

    def pretrain(self, gen: torch.Generator) -> dict:
        """``algo.pretrain``: the actor cloned from a controller, the critics fitted to its returns
        (wsr_ppo.algos.pretrain); the run's log values."""
        from wsr_ppo.controllers import make

        cfg = self.s.algo["pretrain"]
        teacher = make(cfg["teacher"], self.s.env, "algo.pretrain.teacher")
        c = self.constraint or {}
        return pretrain(self.actor, self.critic, self.cost_critic if c else None, teacher, self.s.env, response_history(self.s), cfg,
                        self.s.ppo.gamma, self.s.top["seed"], gen, cost_gamma=c.get("cost_gamma"))

    def iteration(self, backend, seed: int, gen: torch.Generator, where: str, iteration: int = 0):
        """Phase 1: B complete episodes; phases 2-3: advantages, K epochs of PPO. Returns the rollout
        and the function that gives the iteration's metrics. With a critic process the critics' epochs
        are still running when this returns: they overlap the next iteration's rollout, which needs
        only the actor, and that iteration waits for them before its advantages (bitwise the same run;
        experiment=safe_docking in 0.87x the time, make bench); the trainer calls the function before a checkpoint."""
        if self.collector is None:
            res, sa = self.s.algo.get("residual"), self.s.algo.get("saute")
            self.collector = Collector(backend, self.s.env.episode.max_steps, response_history(self.s), res and Residual(res, self.s.env),
                                       sa and SafetyBudget(sa["budget"], sa["unsafe_reward"]),
                                       nominal_dock_push(self.s.env) if self.s.algo.get("told_push") else None,
                                       BrakingCurveInput(self.s.env, self.s.algo.get("braking_curve_box", "zero")) if self.s.algo.get("braking_curve") else None)
        t0 = time.perf_counter()
        ro = self.collector.collect(self.actor, seed, gen)
        t1 = time.perf_counter()
        if self.finish is not None:
            self.finish()  # the last update's critics, which ran during this rollout: the advantages read them
        t2 = time.perf_counter()
        if self.s.algo["anneal_lr"]:
            anneal_lr(self.opt_actor, self.opt_critic, self.s.algo, iteration, self.s.num_iterations)
        extra = {}
        if not self.constraint:
            batch = make_batch(ro, self.actor, self.critic, self.s.ppo)
            finish = start_update(self.actor, self.critic, self.opt_actor, self.opt_critic, batch, self.s.ppo, gen, where=where,
                                  critic_process=self.critic_process)
        else:  # the multiplier first, from this batch's mean episode cost (OmniSafe's order)
            jc = float(ro.cost_returns.mean())
            lam = self.multiplier.update(jc)
            batch = make_batch(ro, self.actor, self.critic, self.s.ppo, self.cost_critic, self.constraint["cost_gamma"])
            finish = start_update(self.actor, self.critic, self.opt_actor, self.opt_critic, batch, self.s.ppo, gen, where=where,
                                  cost=(self.cost_critic, self.opt_cost, lam), critic_process=self.critic_process,
                                  standardize_cost_advantages=self.constraint["cost_advantages"] == "standardize")
            extra = {"charts/episode_cost": jc, "charts/lagrange_multiplier": lam}
        if ro.budget_left is not None:  # algo.saute: what the Lagrangian runs log, and the share of episodes within their budget
            extra.setdefault("charts/episode_cost", float(ro.cost_returns.mean()))
            extra["charts/budget_kept"] = float((ro.budget_left > 0.0).mean())
        update_s = time.perf_counter() - t2

        @functools.cache
        def metrics() -> dict:
            t = time.perf_counter()
            losses = finish()  # update_s: the batch, the actor's epochs and the wait for the critics, wherever it falls
            return {**losses, **extra, "time/rollout_s": t1 - t0, "time/update_s": update_s + time.perf_counter() - t}

        self.finish = metrics
        return ro, metrics

    def state_dict(self) -> dict:
        state = {"actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
                 "opt_actor": self.opt_actor.state_dict(), "opt_critic": self.opt_critic.state_dict()}
        if self.constraint:
            state.update(cost_critic=self.cost_critic.state_dict(), opt_cost=self.opt_cost.state_dict(), multiplier=self.multiplier.state_dict())
        return state

    def load_state_dict(self, state: dict, what: str) -> None:
        _load(self.actor, state["actor"], what)
        _load(self.critic, state["critic"], what)
        self.opt_actor.load_state_dict(state["opt_actor"])
        self.opt_critic.load_state_dict(state["opt_critic"])
        if self.constraint:
            if "cost_critic" not in state:
                raise CheckpointError(f"{what}: it has no cost critic (algo.constraint)")
            _load(self.cost_critic, state["cost_critic"], what)
            self.opt_cost.load_state_dict(state["opt_cost"])
            self.multiplier.load_state_dict(state["multiplier"])


class SACAgent(SAC):
    """Soft Actor-Critic (``algo.kind: sac``) in the trainer's interface."""

    def __init__(self, s: Settings):
        torch.manual_seed(s.top["seed"])
        super().__init__(s.sac, hidden=tuple(s.algo["hidden"]))
        self.max_steps = s.env.episode.max_steps

    def iteration(self, backend, seed: int, gen: torch.Generator, where: str, iteration: int = 0):
        t0 = time.perf_counter()
        episodes, losses = self.collect(backend, self.max_steps, seed, gen, where)
        metrics = {**losses, "time/rollout_s": time.perf_counter() - t0}
        return episodes, lambda: metrics

    def load_state_dict(self, state: dict, what: str) -> None:
        try:
            super().load_state_dict(state)
        except (RuntimeError, ValueError, KeyError) as exc:
            raise CheckpointError(f"{what}: {str(exc).splitlines()[0]}") from exc


def make_agent(s: Settings):
    return SACAgent(s) if s.algo["kind"] == "sac" else PPOAgent(s)


#: with a critic process, whether an iteration's critics may finish during the next rollout (bitwise the
#: same run either way; False waits for them in each iteration, as before 2026-12-24: make bench's baseline)
OVERLAP = True

def load_actor(run_or_checkpoint: str | Path) -> tuple[Actor, Settings]:
    """The trained actor and settings of a run directory, a checkpoint file, or a committed
    policy's name (policies/<name>.pt, e.g. ``safe_docking_seed0``)."""
    ckpt = checkpoint.checkpoint_of(run_or_checkpoint)
    state = checkpoint.load(ckpt)
    s = settings(state["config"])
    a = s.algo
    # only the actor: a whole SAC agent would allocate its replay buffer for nothing
    actor = SquashedGaussianActor(hidden=tuple(a["hidden"])) if a["kind"] == "sac" else ppo_actor(s)
    _load(actor, state["actor"], f"checkpoint {ckpt} does not match the actor of its config")
    return actor.eval(), s


def _load(module, state_dict, what: str) -> None:
    try:
        module.load_state_dict(state_dict)
    except RuntimeError as exc:
        raise CheckpointError(f"{what}: {str(exc).splitlines()[0]}") from exc


def train(cfg, stop_after_iterations: int | None = None, overrides: list[str] | None = None) -> dict:
    """Train per ``cfg`` (a DictConfig or mapping of conf/config.yaml's shape). Returns the run
    summary. ``stop_after_iterations`` ends this call early without a final checkpoint, as a
    kill would; ``resume`` continues from the last checkpoint with the run's saved config, except
    for the keys named in ``overrides`` (dotted; only RESUME_MAY_CHANGE may be: raising
    ``total_episodes`` continues a finished run for more iterations, exactly as if it had been
    started with that total, unless ``algo.anneal_lr``, whose schedule then follows the new total
    from the resumed iteration on)."""
    asked = to_container(cfg)
    if asked.get("if_exists") == "skip" and not asked.get("resume"):
        done = Path(settings(asked).top["run_dir"] or "/nonexistent") / "summary.json"
        if done.is_file():  # a finished run: nothing to do (a re-entered sweep)
            return {**json.loads(done.read_text()), "skipped": True}
    c, state = resolve(cfg, overrides)
    s = settings(c)
    top, p = s.top, s.env
    if top["onnx"] and not onnx_available():
        raise ConfigError("onnx: true needs the export extra (pip install -e '.[export]')")
    if s.gym is not None:
        from wsr_ppo.rollout.gym_env import check_env

        spaces = check_env(s.gym)  # an unknown id or a discrete action space fails before the run directory is made
    run_dir = Path(top["run_dir"] or Path("outputs") / "train" / time.strftime("%Y-%m-%d_%H-%M-%S"))
    _prepare_dir(run_dir, state is not None)
    if state is None:
        tmp = run_dir / "config.yaml.tmp"
        tmp.write_text(OmegaConf.to_yaml(OmegaConf.create({**s.cfg, "run_dir": str(run_dir)})))
        tmp.replace(run_dir / "config.yaml")
    torch.set_num_threads(top["torch_threads"])
    if s.gym is not None:  # any Gymnasium env: fixed-length rollouts (wsr_ppo/run/gym_train.py)
        from wsr_ppo.run.gym_train import train_gym

        return train_gym(s, spaces, run_dir, state, stop_after_iterations)

    agent = make_agent(s)
    actor = agent.actor
    agent_costs = bool(getattr(agent, "constraint", None) or s.algo.get("saute"))  # constrained and Sauté runs log each episode's cost
    gen = torch.Generator().manual_seed(top["seed"])
    it0 = episodes = env_steps = 0
    elapsed = 0.0
    phases = {"rollout_s": 0.0, "update_s": 0.0}  # of elapsed: the rollouts' and the updates' time [s]
    if state:  # resumed from a checkpoint ({} resumes from scratch: the logs are truncated to nothing)
        agent.load_state_dict(state, f"checkpoint {run_dir / CHECKPOINT} does not match the networks of {run_dir / 'config.yaml'}")
        gen.set_state(state["generator"])
        it0, episodes, env_steps, elapsed = state["iteration"], state["episodes"], state["env_steps"], state["elapsed_s"]
        phases = state.get("phases_s", {k: math.nan for k in phases})  # checkpoints before the split was kept: unknown

    if state:
        print(f"resuming {run_dir} from iteration {it0} / episode {episodes} of {top['total_episodes']}", flush=True)
    else:
        print(f"{'restarting' if state is not None else 'starting'} {run_dir}: {s.num_iterations} iterations of {s.algo['batch_episodes']} episodes", flush=True)

    def save_checkpoint() -> None:
        checkpoint.save(run_dir / CHECKPOINT, {
            **agent.state_dict(), "generator": gen.get_state(), "iteration": it, "episodes": episodes,
            "env_steps": env_steps, "elapsed_s": elapsed, "phases_s": phases, "config": {**s.cfg, "run_dir": str(run_dir), "resume": None},
        })

    B, dt = s.algo["batch_episodes"], p.episode.dt
    r = s.rollout
    resuming = state is not None
    fields = EPISODE_FIELDS + (("cost",) if agent_costs else ())
    # the logs first: one this version cannot continue is refused before any worker starts
    logger = RunLogger(run_dir, s.cfg, resume_episodes=episodes if resuming else None, resume_iteration=it0 if resuming else None,
                       episode_fields=fields)
    try:
        backend = make_backend(p, B, r["num_workers"], r["step_timeout_s"], r["startup_timeout_s"])
        if isinstance(agent, PPOAgent):
            agent.critic_process = start_if_useful(top, s.ppo)
    except BaseException:
        logger.close()
        raise
    if not state and isinstance(agent, PPOAgent) and s.algo.get("pretrain"):  # a fresh run: the warm start first
        t0 = time.perf_counter()
        for key, value in agent.pretrain(gen).items():
            logger.tb.add_scalar(key, value, 0)
        elapsed += time.perf_counter() - t0
    bar = tqdm(total=top["total_episodes"], initial=episodes, unit="ep", disable=not top["progress"], dynamic_ncols=True)
    # with a critic process an iteration's critics finish during the next one's rollout (PPOAgent.iteration),
    # so its row is written then; a checkpoint, the last iteration and an early stop wait for them at once
    overlap = OVERLAP and getattr(agent, "critic_process", None) is not None
    pending = None  # (iteration, rollout, first episode, episodes, env steps, elapsed, SPS, metrics) of the row not yet written

    def write(it_, ro_, first_, episodes_, env_steps_, elapsed_, sps, finish) -> None:
        losses = finish()
        for key in phases:
            phases[key] += losses.get(f"time/{key}", math.nan)  # SAC updates inside its rollout: no split
        metrics = {"iteration": it_, "episodes": episodes_, "charts/env_steps": env_steps_, **batch_charts(ro_, dt), **losses,
                   "charts/SPS": sps, "time/elapsed_s": elapsed_}
        logger.iteration(episodes_, metrics)
        logger.episodes(episode_rows(ro_, dt, first_, it_, costs=bool(agent_costs)))
        bar.set_postfix(ret=f"{metrics['charts/episodic_return']:.0f}", success=f"{metrics['charts/success_rate']:.2f}")

    it = it0
    try:
        for it in range(it0, s.num_iterations):
            # --- B complete episodes and the agent's learning on them
            t0 = time.perf_counter()
            ro, finish = agent.iteration(backend, iteration_seed(top["seed"], it), gen, where=f"iteration {it}", iteration=it)
            checkpoint_due = (it + 1) % top["checkpoint_every"] == 0 or it + 1 == s.num_iterations
            stopping = stop_after_iterations is not None and it + 1 - it0 >= stop_after_iterations
            sync = not overlap or checkpoint_due or stopping
            if sync:
                finish()  # the critics of this update: the checkpoint holds them
            t2 = time.perf_counter()

            # --- bookkeeping and logs (step = episodes completed, the paper's x-axis)
            if pending is not None:  # the last iteration's row: this one waited for its critics after its rollout
                write(*pending)
            first = episodes
            episodes += B
            steps = int(ro.lengths.sum())
            env_steps += steps
            elapsed += t2 - t0
            pending = (it, ro, first, episodes, env_steps, elapsed, steps / (t2 - t0), finish)
            if sync:
                write(*pending)
                pending = None
            it += 1
            if checkpoint_due:
                save_checkpoint()
            bar.update(B)
            if stopping and it < s.num_iterations:
                # like a kill: what was logged after the last checkpoint is redone on resume
                return {"run_dir": str(run_dir), "iterations": it, "episodes": episodes, "stopped": True}
    finally:
        bar.close()
        backend.close()
        if getattr(agent, "critic_process", None) is not None:
            agent.critic_process.close()
        if it < s.num_iterations:  # stopped early or failed: nothing more will be logged
            logger.close()

    # --- the end: export, evaluate, plot, summarise
    try:
        if (getattr(actor, "residual", None) is None and getattr(actor, "saute", None) is None and not getattr(actor, "told_push", False)
                and not getattr(actor, "braking_curve", False)):
            export_torchscript(actor, p, run_dir / "policy.ts")
            if top["onnx"]:
                export_onnx(actor, p, run_dir / "policy.onnx")
        else:  # a residual actor's output is a correction: its command needs the base controller; a Sauté actor reads its budget
            why = ("algo.residual's command is the base controller's (numpy) plus the actor's" if getattr(actor, "residual", None) is not None
                   else "algo.told_push's actor reads the plant's true push at the dock speed (privileged), which no sensor gives"
                   if getattr(actor, "told_push", False)
                   else "algo.braking_curve's input is a least-squares fit of the load cell's readings (numpy), kept step by step"
                   if getattr(actor, "braking_curve", False)
                   else "algo.saute's actor reads the safety budget it has left, which the policy keeps from the costs of its readings")
            print(f"policy.ts / policy.onnx: not written: {why}; "
                  "load the run with wsr_ppo.run.cli.load_actor and wsr_ppo.analysis.evaluation.force_policy", flush=True)
        det, sto, traj = evaluate(actor, p, s.eval["episodes"], s.eval["seed"])
        for key, val in det.items():
            logger.tb.add_scalar(f"eval/{key}", val, episodes)
        logger.tb.add_scalar("eval/stochastic_success_rate", sto["success_rate"], episodes)
    finally:
        logger.close()
    plots.save_trajectory_csv(traj, p, run_dir / "evaluation.csv")
    plots.trajectory(traj, p, run_dir / "evaluation.png", title=f"{s.algo['name']}, seed {top['seed']}: deterministic policy after {episodes} episodes")
    plots.learning_curve(run_dir / "episodes.csv", run_dir / "learning_curve.png", title=f"{s.algo['name']}, seed {top['seed']}")
    summary = {
        "run_dir": str(run_dir), "algo": s.algo["name"], "seed": top["seed"], "iterations": it, "episodes": episodes,
        "env_steps": env_steps, "train_time_s": round(elapsed, 2),
        "train_time_split_s": {k.removesuffix("_s"): None if math.isnan(v) else round(v, 2) for k, v in phases.items()},
        "eval_deterministic": det, "eval_stochastic": sto, "versions": versions(),
    }
    if top["validation"] is not None:  # what a search optimises: the deterministic policy on the validation draws
        from wsr_ppo.analysis.compare import validation
        from wsr_ppo.analysis.evaluation import force_policy

        summary["validation"] = {**top["validation"], **validation(p, force_policy(actor, p, True), top["validation"])}
    tmp = run_dir / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2))
    os.replace(tmp, run_dir / "summary.json")
    return summary
