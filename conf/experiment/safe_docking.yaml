# @package _global_
# Beyond the paper: the docking variant (conf/experiment/docking.yaml) inside the velocity envelope
# of paper 4.2, the envelope as a constraint (docs/reproduction.md, "Safe docking"; the rungs in
# conf/ladder_safe.yaml measure each change):
#   python experiments/train.py experiment=safe_docking seed=0
defaults:
  - docking
  - override /algo: safe_docking     # PPO-Lagrangian on the envelope cost (conf/algo/safe_docking.yaml)
# 4200 episodes (the paper's; experiment=docking trains 3000): the penalised advantage is divided by
# 1 + lambda (1.6-1.9 at the end), so the reward signal is weaker; measured on the validation draws,
# 3000 -> 4200 episodes took the compound draws docked inside the envelope from 40.0% to 51.5% and the
# nominal recovery from 1.304 to 1.168 x the bound (seed 0; validation.csv). 242 s of training, 4 min 10 s alone on 2 cores
# (with update_processes: 2; 321 s, 5 min 30 s with one process).
total_episodes: 4200
env:
  reward:
    stop_speed_cap: envelope         # the stop point read with the speed capped at the envelope: a breach
                                     # buys no stop-point reward (conf/env/towing.yaml)
