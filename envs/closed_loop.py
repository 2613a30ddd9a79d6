"""Run a force policy on the batched simulator: the one loop every evaluation uses.

A policy maps the state arrays (x [m], v [m/s], each of shape (n,): what the sensors read, the
true state unless a sensor switch of ``env.scenario`` is on) to command forces [N];
controllers, trained actors (wsr_ppo.analysis.evaluation) and open-loop profiles all fit it. A policy
with a ``reset(n)`` method (a stateful controller) is reset before the first step; one with
``reads_pull`` true (a load cell on the cable) is called ``policy(x, v, pull)`` with the arresting
force [N] of the step just taken (None at the first step); one with a ``tell(push)`` method is told
each plant's true water force at the dock speed [N] (envs.scenarios.dock_push) after the reset: a
privileged input (algo.told_push), for diagnostics only.
"""

from __future__ import annotations

import numpy as np

from envs import scenarios
from envs.arresting_gear import INFO_KEYS, ArrestingGearVectorEnv
from envs.params import EnvParams
from envs.reward import velocity_limit

#: the per-step series ``run`` records (info keys that are physical quantities, plus reward)
SERIES = tuple(k for k in INFO_KEYS if k != "success") + ("reward",)


def run(params: EnvParams, policy, n: int, steps: int | None = None, seed: int = 0, state: dict | None = None) -> dict[str, np.ndarray]:
    """Run n environments under ``policy(x, v) -> force [N]``; environments that end are
    frozen at their last values. Returns {series: (T, n)} plus 'done_step' (steps, -1 if the
    episode did not end) and 'success' (n,). ``state`` = {"x", "v"} overrides the start."""
    env = ArrestingGearVectorEnv(n, params, autoreset_mode="disabled")
    env.reset(seed=seed, options={"state": state} if state else None)
    steps = steps or params.episode.max_steps
    if hasattr(policy, "reset"):
        policy.reset(n)
    if hasattr(policy, "tell"):  # a policy told each plant's true push at the dock speed (algo.told_push: privileged)
        policy.tell(scenarios.dock_push(params, env.values))
    fmax = params.drive.force_max
    done = np.zeros(n, dtype=bool)
    end = np.full(n, -1)
    success = np.zeros(n, dtype=bool)
    log: dict[str, list] = {k: [] for k in SERIES}
    reads_pull, pull = getattr(policy, "reads_pull", False), None
    for t in range(steps):
        force = np.clip(policy(env.x_meas, env.v_meas, pull) if reads_pull else policy(env.x_meas, env.v_meas), 0.0, fmax)
        _, rew, term, trunc, info = env.step((2.0 * force / fmax - 1.0)[:, None])
        pull = info["arresting_force"]
        info = dict(info, reward=rew)
        for k in SERIES:
            log[k].append(np.where(done, log[k][-1], info[k]) if t else info[k])
        newly = (term | trunc) & ~done
        end[newly] = t + 1
        success |= newly & info["success"]
        done |= term | trunc
        if done.all():
            break
    out = {k: np.array(v) for k, v in log.items()}
    out["done_step"], out["success"] = end, success
    return out


def in_episode(out) -> np.ndarray:
    """(T, n) bool: the steps each episode really took (``run`` repeats an ended episode's last
    values until the whole batch has ended; those steps must not be summed)."""
    T, n = out["x"].shape
    done = out.get("done_step", np.full(n, -1))  # a series without it: every step counts
    end = np.where(done < 0, T, done)
    return np.arange(T)[:, None] < end[None, :]


def episode_returns(out) -> np.ndarray:
    """Return of each episode [-], summed up to its own end."""
    return (out["reward"] * in_episode(out)).sum(0)


def recovery_time(out, dt: float) -> np.ndarray:
    """Time of success [s] per environment (inf where it never docked)."""
    return np.where(out["success"], out["done_step"] * dt, np.inf)


def envelope_violation(out, params: EnvParams) -> np.ndarray:
    """Largest excess of |v| over the velocity envelope [m/s] per environment."""
    return np.max(np.abs(out["v"]) - velocity_limit(out["x"], params.reward), axis=0)
