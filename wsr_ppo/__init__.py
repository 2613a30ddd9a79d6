"""WSR-E-PPO: a hand-written PyTorch PPO for the arresting-gear environment (envs/).

Pure pieces, each testable on hand-made tensors: ``gae`` (advantages, truncation-aware),
``losses`` (clipped surrogate, value loss, entropy, approx-KL, clip fraction), ``networks``
(Table 2 actor-critic). The trainer composes them.
"""
