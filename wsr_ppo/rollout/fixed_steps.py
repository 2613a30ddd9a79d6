"""Fixed-length rollouts (``rollout.num_steps``) on a Gymnasium vector env.

Each iteration steps every environment ``num_steps`` times; episodes run across rollouts and
reset inside them (SAME_STEP autoreset). The GAE (wsr_ppo.algos.gae) then needs, per step, V of the
state the step *reached*: ``next_obs[t]`` is obs[t + 1] inside an episode and the episode's
final observation where it ended, so
  * at the rollout's end the last step bootstraps from V(obs[T]) (the episode goes on),
  * at a truncation from V(final observation) (the time limit cut a state that has a future),
  * at a termination not at all (gae masks it).
Observations are normalised (and the statistics updated) as they arrive, rewards scaled
(wsr_ppo.rollout.normalization); the episode statistics logged are the raw returns.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from wsr_ppo.rollout.gym_env import Spaces, to_env_action
from wsr_ppo.rollout.normalization import ObsNormalizer, RewardNormalizer
from wsr_ppo.rollout.episodes import Rollout


@dataclass
class Episode:
    """One episode that ended during a rollout (raw, unnormalised return)."""

    env: int
    t: int  # the rollout step that ended it (0-based)
    ret: float
    length: int
    terminated: bool


class StepCollector:
    """Runs the actor for ``num_steps`` steps on each of the vector env's environments."""

    def __init__(self, venv, spaces: Spaces, num_steps: int, obs_norm: ObsNormalizer, rew_norm: RewardNormalizer):
        self.venv, self.spaces, self.T = venv, spaces, int(num_steps)
        self.obs_norm, self.rew_norm = obs_norm, rew_norm
        self.n = venv.num_envs
        self._obs = None  # normalised observation the next step starts from
        self._ret = np.zeros(self.n)
        self._len = np.zeros(self.n, dtype=np.int64)

    def reset(self, seed: int) -> None:
        """Start every environment afresh (environment i seeded seed + i, Gymnasium's rule)."""
        raw, _ = self.venv.reset(seed=int(seed))
        self._obs = self.obs_norm(raw, update=True)
        self._ret[:], self._len[:] = 0.0, 0
        self.rew_norm.returns[:] = 0.0  # R restarts with the episodes (its statistics stay)

    def collect(self, actor, generator: torch.Generator) -> tuple[Rollout, list[Episode]]:
        with torch.no_grad():
            T, n, d = self.T, self.n, self.spaces.obs_dim
            obs = np.zeros((T + 1, n, d), np.float32)
            next_obs = np.zeros((T, n, d), np.float32)
            acts = np.zeros((T, n, self.spaces.act_dim), np.float32)
            rews = np.zeros((T, n), np.float32)
            term = np.zeros((T, n), bool)
            trunc = np.zeros((T, n), bool)
            episodes: list[Episode] = []
            obs[0] = self._obs
            for t in range(T):
                u = actor.sample(torch.from_numpy(obs[t]), generator).numpy()
                acts[t] = u
                raw, r, te, tr, info = self.venv.step(to_env_action(u.astype(np.float64), self.spaces.low, self.spaces.high,
                                                                    self.spaces.action_map).astype(np.float32))
                r = np.asarray(r, np.float64)
                done = te | tr
                self._ret += r
                self._len += 1
                obs[t + 1] = self.obs_norm(raw, update=True)
                next_obs[t] = obs[t + 1]
                if done.any():
                    final = np.stack([info["final_obs"][i] for i in np.flatnonzero(done)])
                    next_obs[t, done] = self.obs_norm(final, update=False)
                    for i in np.flatnonzero(done):
                        episodes.append(Episode(int(i), t, float(self._ret[i]), int(self._len[i]), bool(te[i])))
                    self._ret[done], self._len[done] = 0.0, 0
                rews[t] = self.rew_norm(r, done)
                term[t], trunc[t] = te, tr & ~te
            self._obs = obs[T].copy()
            ro = Rollout(obs=torch.from_numpy(obs), actions=torch.from_numpy(acts), rewards=torch.from_numpy(rews),
                         terminated=torch.from_numpy(term), truncated=torch.from_numpy(trunc),
                         valid=torch.ones((T, n), dtype=torch.bool), next_obs=torch.from_numpy(next_obs))
            return ro, episodes
