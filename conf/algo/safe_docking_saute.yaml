# Sauté RL (Sootla et al., ICML 2022; OmniSafe's PPOSaute): the velocity envelope as a safety budget in the
# state instead of a Lagrange multiplier (wsr_ppo/algos/saute.py). The observation carries the share z of the
# episode's budget left (z_0 = 1, z <- z - cost / budget, the env's envelope cost, info["cost"]), and every
# reward from the step that spends it on is replaced by unsafe_reward, so an episode that breaches the budget
# is paid that for the rest of it. Plain PPO otherwise: experiment=docking's algorithm (conf/algo/docking.yaml),
# no cost critic, no multiplier. The safe-docking ladder's seventeenth round (conf/ladder_safe_round17.yaml)
# measures it alone and on top of experiment=safe_docking's PPO-Lagrangian (algo.saute set there).
# Its runs log charts/episode_cost (the mean episode cost) and charts/budget_kept (the share of the batch's episodes
# that ended with budget left) in iterations.csv and TensorBoard.
defaults:
  - docking
name: safe_docking_saute
saute:
  # cost units per episode (env.reward.cost_unit = 1 mm/s of excess over the envelope, summed over the steps):
  # algo.constraint.cost_limit of experiment=safe_docking, e.g. 2 steps at 0.5 mm/s over (issue 19's tolerance).
  budget: 1.0
  # reward per step once the budget is spent: -k1 x_max = -5 x 2.5 m, the position penalty of a UUV that never
  # left its start (the stop point's penalty is at most that on the approach), and below every step's reward of
  # a docked UUV (k4 = +3 in the box). Chosen before training, not measured.
  unsafe_reward: -12.5
