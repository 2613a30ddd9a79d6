# experiment=safe_docking_curve's algorithm (the safe-docking ladder's rung curve_uncapped_rate_10,
# conf/ladder_safe_round27.yaml): experiment=safe_docking's (conf/algo/safe_docking_standardized.yaml) with the
# keys below, every one documented in conf/algo/wsr_e_ppo.yaml. A file of its own, so that
# experiment=safe_docking_curve algo=<other> composes as every experiment does. Its runs' resolved config is the
# rung's but for this name (outputs/train/safe_docking_curve/; the committed policies/safe_curve_seed0-4 say
# safe_docking, the name they were trained under).
defaults:
  - safe_docking_standardized
name: safe_docking_curve
# Sauté RL (Sootla et al. 2022): the envelope's episode cost as a budget in the state, on the PPO-Lagrangian
# (wsr_ppo/algos/saute.py; rounds 17 and 21-23)
saute:
  budget: 1.0            # cost units per episode (the PPO-Lagrangian's own limit)
  unsafe_reward: -12.5   # reward units per step once the budget is spent
# the speed [/ v_max] the in-envelope braking curve of the measured plant allows at x: its push at the dock speed
# fitted from the load cell since the episode began (wsr_ppo/rollout/braking_curve.py, push_fit.py; deployable, a
# load cell on the cable; rounds 22-23)
braking_curve: true
# inside the success box each curve's exit speed, not capped by the envelope: the cap's notch at the dock was what
# round 23's rung's command followed (round 26)
braking_curve_box: exit_uncapped
# the squared step of the deterministic command in the actor's loss, weight 10 [per squared action unit]: a gentler
# braking onset (round 27; the weight 1.0 left a 132 N step). The update runs the mean network over twice the rows
smooth_temporal: 10.0
smooth_temporal_power: 2
