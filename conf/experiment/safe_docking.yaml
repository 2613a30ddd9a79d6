# @package _global_
# Beyond the paper: the docking variant (conf/experiment/docking.yaml) inside the velocity envelope
# of paper 4.2, the envelope as a constraint (docs/reproduction.md, "Safe docking"; the rungs in
# conf/ladder_safe.yaml measure each change):
#   python experiments/train.py experiment=safe_docking seed=0
defaults:
  - docking
  - override /algo: safe_docking     # PPO-Lagrangian on the envelope cost (conf/algo/safe_docking.yaml)
env:
  reward:
    stop_speed_cap: envelope         # the stop point read with the speed capped at the envelope: a breach
                                     # buys no stop-point reward (conf/env/towing.yaml)
