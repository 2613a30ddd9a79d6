"""Experience collection: complete episodes of the arresting gear (``episodes``) stepped in-process
or in torch-free worker processes (``backends``, ``worker``), and fixed-length rollouts of any
Gymnasium env (``gym_env``, ``fixed_steps``) with running normalisation (``normalization``); the plant-response inputs of
``algo.history`` (``history``).
Imports nothing, so ``python -m wsr_ppo.rollout.worker`` stays torch-free."""
