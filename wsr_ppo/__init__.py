"""WSR-E-PPO: a hand-written PyTorch PPO for the arresting-gear environment (envs/).

Pure pieces, each testable on hand-made tensors: ``gae`` (advantages, truncation-aware),
``losses`` (clipped surrogate, value loss, approx-KL, clip fraction), ``networks`` (Table 2
actor-critic), ``features`` (fixed network inputs such as the stop point). ``ppo`` composes
them into the update, ``rollout`` / ``worker`` collect episodes (in-process or in torch-free
worker processes), ``train`` runs Algorithm 1 with ``config`` (validation), ``checkpoint``,
``logger``, ``evaluation``, ``export`` and ``plots``; ``sweep`` is a Hydra callback for
multiruns, ``cli`` what every entry point does with bad input. This package's __init__ imports
nothing, so workers stay torch-free.
"""
