"""NumPy simulator of the post-arrest retrieval of a 450 t UUV by a hydraulic arresting gear.

``import envs`` registers ``UUVArrestingGear-v0`` with Gymnasium: ``gymnasium.make`` gives the
single environment, ``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")`` the
batched one. Keyword ``params`` takes an ``EnvParams`` or a preset name (``towing``, ``literal``).
"""

import gymnasium as gym

from envs.arresting_gear import INFO_KEYS, ArrestingGearEnv, ArrestingGearVectorEnv
from envs.params import ConfigError, EnvParams, from_dict, load_preset

ENV_ID = "UUVArrestingGear-v0"

if ENV_ID not in gym.registry:
    gym.register(
        id=ENV_ID,
        entry_point="envs.arresting_gear:ArrestingGearEnv",
        vector_entry_point="envs.arresting_gear:ArrestingGearVectorEnv",
        # episode length is part of the physics config (episode.max_steps): truncation comes
        # from the environment itself, so no TimeLimit wrapper is added
        max_episode_steps=None,
        disable_env_checker=False,
    )

__all__ = ["ENV_ID", "INFO_KEYS", "ArrestingGearEnv", "ArrestingGearVectorEnv", "ConfigError", "EnvParams", "from_dict", "load_preset"]
