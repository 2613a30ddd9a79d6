# @package _global_
# Beyond the paper: the docking variant (conf/experiment/docking.yaml) inside the velocity envelope
# of paper 4.2, the envelope as a constraint (docs/reproduction.md, "Safe docking"; the rungs in
# conf/ladder_safe.yaml measure each change):
#   python experiments/train.py experiment=safe_docking seed=0
defaults:
  - docking
  - override /algo: safe_docking_standardized   # PPO-Lagrangian on the envelope cost, its advantages standardised
                                                # (conf/algo/safe_docking_standardized.yaml; round 9, 2026-12-22)
# 4200 episodes (the paper's; experiment=docking trains 3000): the penalised advantage is divided by
# 1 + lambda (1.6-1.9 at the end), so the reward signal is weaker; measured on the validation draws,
# 3000 -> 4200 episodes took the compound draws docked inside the envelope from 40.0% to 51.5% and the
# nominal recovery from 1.304 to 1.168 x the bound (seed 0; validation.csv). With scenario.feasible below: 234 s of
# training, 4 min 01 s alone on 2 cores (update_processes: 2; measured 2026-12-17; 242 s before it). Round 9's
# algorithm (conf/algo/safe_docking_standardized.yaml): 441 s and 418 s of training (7 min 33 s, 7 min 08 s)
# alone on 2026-12-22's machine, where round 3's setting took 533 s (262 s on 2026-12-17's).
# With the critics overlapping the next rollout (2026-12-24, bitwise the same run): 352 s (6 min 02 s).
total_episodes: 4200
env:
  reward:
    stop_speed_cap: envelope         # the stop point read with the speed capped at the envelope: a breach
                                     # buys no stop-point reward (conf/env/towing.yaml)
  scenario:
    # Train only on the compound plants that can dock inside the envelope (conf/env/towing.yaml,
    # envs/scenarios.py); evaluation draws every plant. ~8% cannot: their water no longer brakes them
    # to the envelope's 6 mm/s at the dock, where the cable cannot, so their cost (~100 per episode,
    # whatever the policy does) alone kept the multiplier rising against a limit of 1. Chosen on the
    # validation draws over 5 seeds (conf/ladder_safe.yaml, rung feasible_plants): 60.4% of the
    # validation compound draws docked inside the envelope against 62.3% without it (within the rule's
    # 2 points), at a median nominal recovery of 1.048 x the bound against 1.135.
    feasible: envelope
    # Train from a spread of initial states too, x0 = 2.5 +- 0.3 m, v0 = 0 +- 0.03 m/s (1.5 x the
    # robustness scenarios' +-0.2 m, +-0.02 m/s; evaluation draws its own). Trained from one start,
    # three of five seeds left the envelope on 12-30% of the x0 +-0.2 m validation draws. Chosen on the
    # validation draws over 5 seeds (conf/ladder_safe_round3.yaml, rung initial_spread; 2026-12-17):
    # docked inside the envelope x0 100% (87.4% without), compound 63.2% (60.4%), tied thrust 92.0%
    # (85.5%), at a median nominal recovery of 1.053 x the bound (1.048).
    x0_range: 0.3                    # m
    v0_range: 0.03                   # m/s
