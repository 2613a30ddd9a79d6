"""Any Gymnasium continuous-action environment as the trainer's env (``env.kind: gym``).

``GymSettings`` is the ``env`` section of conf/env/gym.yaml (validated by wsr_ppo.run.config);
``check_env`` refuses an id that is not registered and an action space that is not a bounded Box,
naming the key.
Vectorisation is Gymnasium's own (``gymnasium.make_vec``): SyncVectorEnv in the trainer's process
(rollout.num_workers = 0), AsyncVectorEnv with one worker process per environment
(num_workers = num_envs), or the env's own vector entry point (env.vectorization: vector_entry_point).
Autoreset is SAME_STEP: the step that ends an episode returns the next episode's first
observation and the final one in ``info["final_obs"]``, which the GAE bootstraps from at a
truncation (wsr_ppo.rollout.fixed_steps).

Actions: the policy acts on [-1, 1]^d (clipped there, as for the arresting gear) and
``to_env_action`` maps that affinely onto the space's [low, high]; with ``env.action_map: clip``
it acts in the env's units and the action is clipped to [low, high] (SB3's convention).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from envs.params import ConfigError

VECTORIZATION = ("auto", "vector_entry_point")


@dataclass(frozen=True)
class GymSettings:
    id: str
    kwargs: dict = field(default_factory=dict)
    num_envs: int = 1
    vectorization: str = "auto"  # auto: sync / async by rollout.num_workers; vector_entry_point: the env's own
    normalize_obs: bool = False
    normalize_reward: bool = False
    clip_obs: float = 10.0
    clip_reward: float = 10.0
    reset_seed: int | None = None  # the first reset: env i seeded reset_seed + i (SB3's, CleanRL's seed + i); None: derived from the run's seed
    action_map: str = "affine"  # affine: the policy acts on [-1, 1], mapped onto [low, high] | clip: in the env's units, clipped (SB3)


@dataclass(frozen=True)
class Spaces:
    obs_dim: int
    act_dim: int
    low: np.ndarray  # (act_dim,) action bounds in the env's units
    high: np.ndarray
    action_map: str = "affine"  # GymSettings.action_map


def check_env(g: GymSettings) -> Spaces:
    """Make the env once: the id must exist, the observation be a flat Box and the action a
    bounded Box (the Gaussian policy is continuous). Returns the sizes the networks need."""
    import gymnasium as gym

    try:
        gym.spec(g.id)
    except gym.error.Error as exc:
        raise ConfigError(f"env.id: {exc}") from exc
    try:
        env = gym.make(g.id, **g.kwargs)
    except (TypeError, gym.error.Error) as exc:
        raise ConfigError(f"env.kwargs: gymnasium.make({g.id!r}, **{g.kwargs}) failed: {exc}") from exc
    try:
        obs, act = env.observation_space, env.action_space
    finally:
        env.close()
    if not isinstance(act, gym.spaces.Box):
        raise ConfigError(f"env.id: {g.id} has a {type(act).__name__} action space; the trainer's Gaussian policy needs a continuous (Box) one")
    if not (np.all(np.isfinite(act.low)) and np.all(np.isfinite(act.high))):
        raise ConfigError(f"env.id: {g.id}'s action space {act} is unbounded; the policy's [-1, 1] is rescaled to finite bounds")
    if not isinstance(obs, gym.spaces.Box) or len(obs.shape) != 1:
        raise ConfigError(f"env.id: {g.id} has observation space {obs}; the MLP networks need a flat Box")
    return Spaces(obs_dim=int(obs.shape[0]), act_dim=int(act.shape[0]), low=act.low.astype(np.float64), high=act.high.astype(np.float64),
                  action_map=g.action_map)


def make_vector_env(g: GymSettings, num_workers: int):
    """The vector env: SAME_STEP autoreset; sync (num_workers 0) or async (one process per env)."""
    import gymnasium as gym
    from gymnasium.vector import AutoresetMode

    if g.vectorization == "vector_entry_point":
        mode = "vector_entry_point"
        kwargs = {}
    else:
        mode = "async" if num_workers else "sync"
        kwargs = {"autoreset_mode": AutoresetMode.SAME_STEP}
    venv = gym.make_vec(g.id, num_envs=g.num_envs, vectorization_mode=mode, vector_kwargs=kwargs, **g.kwargs)
    if venv.metadata.get("autoreset_mode", AutoresetMode.SAME_STEP) != AutoresetMode.SAME_STEP:
        venv.close()
        raise ConfigError(f"env.vectorization: {g.id}'s vector entry point resets in mode {venv.metadata['autoreset_mode']}; "
                          "the rollout needs SAME_STEP (final observations for the bootstrap): use vectorization: auto")
    return venv


def to_env_action(u: np.ndarray, low: np.ndarray, high: np.ndarray, action_map: str = "affine") -> np.ndarray:
    """Policy action u (any real) -> the env's [low, high]: ``affine``: clip to [-1, 1], then
    affine; ``clip``: u is in the env's units already, clipped to [low, high] (SB3's convention)."""
    if action_map == "clip":
        return np.clip(u, low, high)
    return low + (np.clip(u, -1.0, 1.0) + 1.0) * (0.5 * (high - low))


def deterministic_action(actor, obs):
    """The deterministic policy's action before to_env_action: the mean mu (to_env_action clips
    it, onto [-1, 1] before the affine map or onto [low, high] with action_map clip)."""
    import torch

    with torch.no_grad():
        return actor.mu(obs)
