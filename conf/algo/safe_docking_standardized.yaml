# experiment=safe_docking's algorithm since the safe-docking ladder's ninth round (2026-12-22): PPO-Lagrangian
# (conf/algo/safe_docking.yaml, every key documented there) with the cost's advantages standardised and the
# cost discounted over the whole episode. A file of its own, so that experiment=safe_docking algo=<other>
# composes as every experiment does; its name stays safe_docking (outputs/train/safe_docking/, the runs'
# configs). experiment=safe_docking before round 9 is
# experiment=safe_docking algo.constraint.cost_advantages=center algo.constraint.cost_gamma=null.
defaults:
  - safe_docking
constraint:
  # The cost's advantages standardised as the reward's, and the cost discounted over the whole episode
  # (0.999, ~100 s; the reward keeps the paper's 0.98): lambda weighs two advantages of unit spread, and
  # the cost critic credits a breach to every step before it (wsr_ppo/algos/ppo.py). Chosen on the
  # validation draws over 5 seeds (conf/ladder_safe_round9.yaml, rung standardized_cost_0999; 2026-12-22):
  # docked inside the envelope compound 74.7% (63.2% without), tied thrust 99.6% (92.0%), x0 and v0 100%
  # (100%), force TV 3228-3431 N (3183-3571), at a nominal recovery of 1.119-1.240 x the bound
  # (1.045-1.078): the robustness is paid in recovery time. The policies before it (rounds 3-8) are
  # policies/safe_docking_round3_seed0-4.
  cost_advantages: standardize
  cost_gamma: 0.999
