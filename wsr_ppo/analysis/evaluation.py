"""Evaluate an actor on the simulator: trajectories and success statistics.

The actor becomes a force policy (state -> command force [N]) and runs through the same loop
as every controller (envs.closed_loop), so learned and classical controllers are measured alike.
"""

from __future__ import annotations

import numpy as np

from envs.closed_loop import envelope_violation, episode_returns, in_episode, run
from envs.params import EnvParams
from envs.reward import velocity_limit
from wsr_ppo.rollout.history import ACCEL_SCALE, ResponseHistory


#: how text says that an episode never docked (its time is nan in CSV and JSON files)
NO_RECOVERY = "none"


def fmt_time(t: float) -> str:
    """A recovery time [s] for text: '81.4 s', or NO_RECOVERY."""
    return NO_RECOVERY if t is None or not np.isfinite(t) else f"{t:.1f} s"


def force_policy(actor, params: EnvParams, deterministic: bool = True, generator: torch.Generator | None = None):
    """policy(x, v) -> command force [N] from the actor (observation scaling as in the env). An
    actor with plant-response inputs (``actor.history`` > 0) gives a stateful policy: its ``reset(n)``
    (closed_loop.run calls it) starts a new batch, whose first call is each episode's first step."""
    import torch  # here, not at the top: the entry points that only simulate or check a config never load it

    r, fmax = params.reward, params.drive.force_max

    def action(obs):
        obs = torch.from_numpy(obs)
        if deterministic:  # the mean alone: Actor.act would also compute a log-prob (a second forward pass)
            with torch.no_grad():
                a = actor.mu(obs)
        else:
            a, _ = actor.act(obs, deterministic=False, generator=generator)
        return np.clip(a[:, 0].numpy().astype(np.float64), -1.0, 1.0)

    def observe(x, v):  # the env's observation (envs.arresting_gear: _obs)
        return np.stack((x / r.x_max, v / r.v_max), axis=1).astype(np.float32)

    def command(x, v, pull=None):  # the actor's output in [-1, 1]
        return action(observe(x, v))

    def policy(x, v):
        return (command(x, v) + 1.0) * (0.5 * fmax)

    told = None
    if getattr(actor, "told_push", False):  # no history, no residual with it (wsr_ppo.run.config)
        from envs.scenarios import nominal_dock_push

        told = _ToldPush(observe, nominal_dock_push(params))
        if getattr(actor, "saute", None) is None:
            return _ToldPushPolicy(told, action, fmax)
    curve = None
    if getattr(actor, "braking_curve", False):  # no history, residual or told push with it (wsr_ppo.run.config)
        from wsr_ppo.rollout.braking_curve import BrakingCurveInput

        curve = _BrakingCurve(observe, BrakingCurveInput(params, getattr(actor, "braking_curve_box", "zero")))
        if getattr(actor, "saute", None) is None:
            return _BrakingCurvePolicy(curve, action, fmax)
    if getattr(actor, "saute", None) is not None:  # no history, no residual with it (wsr_ppo.run.config)
        return _SautePolicy(told or curve or observe, action, actor.saute, params, fmax, told, curve)
    if getattr(actor, "history", 0):
        mass = params.uuv.mass if getattr(actor, "history_pull", False) else None  # the nominal UUV's, as in training
        response, scale = getattr(actor, "history_response", True), getattr(actor, "history_pull_scale", ACCEL_SCALE)
        policy = _HistoryPolicy(observe, action, ResponseHistory(actor.history, params.episode.dt, r.v_max, mass, response, scale), fmax)
        command = policy.command
    if getattr(actor, "residual", None) is None:
        return policy
    from wsr_ppo.algos.residual import Residual

    return _ResidualPolicy(command, getattr(policy, "reset", None), Residual(actor.residual, params), fmax)


class _HistoryPolicy:
    """force_policy of an actor that reads the plant's recent response (wsr_ppo.rollout.history):
    the same inputs as in its training rollouts, step by step."""

    def __init__(self, observe, action, history: ResponseHistory, fmax: float):
        self.observe, self.action, self.history, self.fmax = observe, action, history, fmax
        self.last = None  # the previous call's command a in [-1, 1]; None: the next call starts episodes
        self.reads_pull = history.mass is not None  # closed_loop.run then passes the cable's pull

    def reset(self, n: int) -> None:
        self.last = None

    def command(self, x, v, pull=None):
        """The actor's output a in [-1, 1] at (x [m], v [m/s]); ``pull``: the arresting force [N] of the step just taken."""
        obs = self.observe(x, v)
        first = self.last is None or self.last.shape[0] != obs.shape[0]
        self.last = self.action(self.history.reset(obs) if first else self.history.step(self.last, obs, pull if self.reads_pull else None))
        return self.last

    def __call__(self, x, v, pull=None):
        """Command force [N] at (x [m], v [m/s]); ``pull``: the arresting force [N] of the step just taken."""
        return (self.command(x, v, pull) + 1.0) * (0.5 * self.fmax)


class _ToldPush:
    """The observation of an actor told each plant's true water force at the dock speed (``algo.told_push``:
    privileged): (x, v) and push / ``scale`` (the nominal plant's), as in its training rollouts. envs.closed_loop.run
    tells the policy the batch's pushes [N] after each reset."""

    def __init__(self, observe, scale: float):
        self.observe, self.scale, self.push = observe, float(scale), None

    def tell(self, push) -> None:
        self.push = np.asarray(push, dtype=np.float64)

    def __call__(self, x, v):
        if self.push is None or self.push.shape != np.shape(x):
            raise ValueError("algo.told_push: the policy reads each plant's push at the dock speed; run it through envs.closed_loop.run, "
                             "which tells it")
        return np.concatenate((self.observe(x, v), (self.push / self.scale).astype(np.float32)[:, None]), axis=1)


class _ToldPushPolicy:
    """force_policy of an actor told the push (``_ToldPush``) and nothing else."""

    def __init__(self, told: _ToldPush, action, fmax: float):
        self.told, self.action, self.fmax = told, action, fmax
        self.tell = told.tell

    def reset(self, n: int) -> None:
        self.told.push = None

    def __call__(self, x, v):
        """Command force [N] at (x [m], v [m/s])."""
        return (self.action(self.told(x, v)) + 1.0) * (0.5 * self.fmax)


class _BrakingCurve:
    """The observation of an actor that reads the measured plant's braking curve (``algo.braking_curve``,
    wsr_ppo.rollout.braking_curve): (x, v) and the curve's speed at x for the push the load cell's fit
    gives, from the same float32 observation and pull as in its training rollouts."""

    def __init__(self, observe, curve):
        self.observe, self.curve, self.n = observe, curve, None  # n: the batch's size; None: the next call starts one

    def reset(self) -> None:
        self.n = None

    def __call__(self, x, v, pull=None):
        obs = self.observe(x, v)
        if self.n == obs.shape[0] and pull is not None:
            u = self.curve.step(obs, pull)
        else:  # each episode's first step: the fit's prior
            u, self.n = self.curve.reset(obs), obs.shape[0]
        return np.concatenate((obs, u.astype(np.float32)[:, None]), axis=1)


class _BrakingCurvePolicy:
    """force_policy of an actor that reads the braking curve (``_BrakingCurve``) and nothing else."""

    reads_pull = True  # envs.closed_loop.run passes the cable's pull of each step

    def __init__(self, curve: _BrakingCurve, action, fmax: float):
        self.curve, self.action, self.fmax = curve, action, fmax

    def reset(self, n: int) -> None:
        self.curve.reset()

    def __call__(self, x, v, pull=None):
        """Command force [N] at (x [m], v [m/s]); ``pull``: the arresting force [N] of the step just taken."""
        return (self.action(self.curve(x, v, pull)) + 1.0) * (0.5 * self.fmax)


class _SautePolicy:
    """force_policy of an actor that reads its safety budget (``algo.saute``, wsr_ppo.algos.saute): the
    budget spent step by step by the envelope cost of the state each call reads (envs.reward.envelope_cost,
    the env's own cost of that state), appended to the observation as in its training rollouts."""

    def __init__(self, observe, action, saute: dict, params: EnvParams, fmax: float, told: _ToldPush | None = None,
                 curve: _BrakingCurve | None = None):
        from wsr_ppo.algos.saute import SafetyBudget

        self.observe, self.action, self.reward_params, self.fmax = observe, action, params.reward, fmax
        self.budget = SafetyBudget(saute["budget"], saute["unsafe_reward"])
        self.started = False  # False: the next call is each episode's first step (the whole budget)
        self.told = told  # algo.told_push as well: ``observe`` is it, and the budget's share follows the push
        if told is not None:
            self.tell = told.tell
        self.curve = curve  # algo.braking_curve as well: ``observe`` is it, and it reads the cable's pull
        self.reads_pull = curve is not None

    def reset(self, n: int) -> None:
        self.started = False
        if self.told is not None:
            self.told.push = None
        if self.curve is not None:
            self.curve.reset()

    def __call__(self, x, v, pull=None):
        """Command force [N] at (x [m], v [m/s])."""
        from envs.reward import envelope_cost

        x, v = np.asarray(x, dtype=np.float64), np.asarray(v, dtype=np.float64)
        if self.started and self.budget.z.shape == x.shape:
            self.budget.step(envelope_cost(x, v, self.reward_params))
        else:
            self.budget.reset(x.shape[0])
            self.started = True
        obs = np.concatenate((self.observe(x, v, pull) if self.curve is not None else self.observe(x, v), self.budget.observed()[:, None]), axis=1)
        return (self.action(obs) + 1.0) * (0.5 * self.fmax)


class _ResidualPolicy:
    """force_policy of an actor that corrects a base controller (``algo.residual``,
    wsr_ppo.algos.residual): the actor's output ``command`` added within the bound to the base's, as
    in its training rollouts; the load cell's pull read where the base or the actor reads it."""

    def __init__(self, command, reset, residual, fmax: float):
        self.actor_command, self.actor_reset, self.residual, self.fmax = command, reset, residual, fmax
        self.reads_pull = True  # the base's pull is None on an episode's first step, as in the rollouts

    def reset(self, n: int) -> None:
        if self.actor_reset is not None:
            self.actor_reset(n)
        self.residual.reset(n)

    def __call__(self, x, v, pull=None):
        """Command force [N] at (x [m], v [m/s]); ``pull``: the arresting force [N] of the step just taken."""
        u = self.actor_command(x, v, pull)
        return (self.residual.command(x, v, pull, u) + 1.0) * (0.5 * self.fmax)


def summarize(out: dict, params: EnvParams) -> dict[str, float]:
    """Per-batch statistics of a closed_loop.run result."""
    m = episode_metrics(out, params)  # first entry into the box: also where episodes run on after docking
    ok, t_rec = m["success"], m["first_entry_s"]
    return {
        "episodes": int(ok.size),
        "success_rate": float(ok.mean()),
        "recovery_time_s": float(np.mean(t_rec[ok])) if ok.any() else float("nan"),
        "docked_rate": float(m["docked"].mean()),
        "return": float(episode_returns(out).mean()),
        "peak_speed_mps": float(np.abs(out["v"]).max()),
        "peak_force_N": float(out["force_cmd"].max()),
        "envelope_excess_mps": float(max(0.0, envelope_violation(out, params).max())),
        "final_abs_x_m": float(np.abs(out["x"][-1]).mean()),
    }


def evaluate(actor, params: EnvParams, episodes: int, seed: int) -> tuple[dict, dict, dict]:
    """(deterministic summary, stochastic summary, deterministic run) over ``episodes`` draws
    of the scenario (seeded by ``seed``; identical episodes in the nominal scenario)."""
    import torch

    det = run(params, force_policy(actor, params, True), episodes, seed=seed)
    gen = torch.Generator().manual_seed(seed)
    sto = run(params, force_policy(actor, params, False, gen), episodes, seed=seed)
    return summarize(det, params), summarize(sto, params), det


#: the comparison's per-episode metrics (experiments/compare.py), in table order, with units
METRICS = {
    "success": "entered the success box (the paper's success; what ends a training episode)",
    "docked": "in the box from the recovery time to the end of the horizon (and, where a rest tolerance is set, |v| below it at the end)",
    "at_rest": "|v| below the rest tolerance at the end (1 mm/s; without one: the success box's 0.01 m/s) [-]",
    "rest_x_m": "x at the end of the horizon: where the UUV comes to rest, if at_rest [m]",
    "first_entry_s": "time of the first entry into the box [s]",
    "recovery_time_s": "first entry into the box for good [s]",
    "overshoot_m": "largest excursion past the dock, max(0, -min x) [m]",
    "peak_speed_mps": "largest |v| [m/s]",
    "envelope_time_share": "share of the steps with |v| above the velocity envelope [-]",
    "envelope_excess_mps": "largest excess of |v| over the envelope (<= 0: inside) [m/s]",
    "peak_force_N": "largest command force [N]",
    "force_tv_N": "total variation of the command force, sum over steps of |F_t - F_t-1| [N]",
    "force_max_step_N": "largest change of the command force between two steps [N]",
    "hydraulic_energy_J": "work of the load pressure on both motors' displacement flow, 2 sum max(0, P_L D_m w / r_d) dt, with the nominal D_m, r_d, L [J]",
    "final_abs_x_m": "|x| at the end [m]",
    "final_abs_v_mps": "|v| at the end [m/s]",
    "return": "episode return under the env's reward, summed up to the first entry (as in training)",
}


def episode_metrics(out: dict, params: EnvParams, rest_v_tol: float | None = None) -> dict[str, np.ndarray]:
    """Per-episode metrics (arrays (n,)) of a closed_loop.run result recorded over the whole
    episode (``episode.terminate_on_success`` false, so what happens after docking is seen).
    ``rest_v_tol`` [m/s]: docked also needs |v| below it at the end (at rest, not passing through)."""
    e, d, dt = params.episode, params.drive, params.episode.dt
    x, v, force = out["x"], out["v"], out["force_cmd"]
    T, n = x.shape
    t = np.arange(1, T + 1) * dt
    box = (np.abs(x) < e.success_x_tol) & (np.abs(v) < e.success_v_tol)
    entered = box.any(0)
    first = np.where(entered, np.argmax(box, 0), T)
    # last step outside the box (-1: never outside); docked for good if in the box at the end
    outside = ~box
    last_out = np.where(outside.any(0), T - 1 - np.argmax(outside[::-1], 0), -1)
    at_rest = np.abs(v[-1]) < (e.success_v_tol if rest_v_tol is None else rest_v_tol)
    docked = box[-1] & entered & (at_rest if rest_v_tol is not None else True)
    limit = velocity_limit(x, params.reward)
    w = -x / np.sqrt(params.geometry.half_span**2 + x * x) * v  # cable speed [m/s] (nominal L)
    power = 2.0 * np.maximum(out["load_pressure"] * d.D_m * w / d.drum_radius, 0.0)  # [W]
    dF = np.abs(np.diff(force, axis=0)) if T > 1 else np.zeros((1, n))
    own = in_episode(out)  # an episode that left the safe range is frozen after its end: not counted
    upto = (np.arange(T)[:, None] <= first[None, :]) & own
    return {
        "success": entered,
        "docked": docked,
        "at_rest": at_rest,
        "rest_x_m": x[-1],
        "first_entry_s": np.where(entered, t[np.minimum(first, T - 1)], np.inf),
        "recovery_time_s": np.where(docked, t[np.minimum(last_out + 1, T - 1)], np.inf),
        "overshoot_m": np.maximum(0.0, -x.min(0)),
        "peak_speed_mps": np.abs(v).max(0),
        "envelope_time_share": ((np.abs(v) > limit) & own).sum(0) / own.sum(0),
        "envelope_excess_mps": (np.abs(v) - limit).max(0),
        "peak_force_N": force.max(0),
        "force_tv_N": dF.sum(0),
        "force_max_step_N": dF.max(0),
        "hydraulic_energy_J": (power * own).sum(0) * dt,
        "final_abs_x_m": np.abs(x[-1]),
        "final_abs_v_mps": np.abs(v[-1]),
        "return": (out["reward"] * upto).sum(0),
    }
