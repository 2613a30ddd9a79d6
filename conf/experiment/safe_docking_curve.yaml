# @package _global_
# Beyond the paper: experiment=safe_docking reading the measured plant's braking curve, constrained per episode,
# its command's steps penalised (the safe-docking ladder's rung curve_uncapped_rate_10, conf/ladder_safe_round27.yaml;
# docs/reproduction.md, rounds 22-27; the keys in conf/algo/safe_docking_curve.yaml):
#   python experiments/train.py experiment=safe_docking_curve seed=0
# experiment=safe_docking and its committed policies are unchanged.
defaults:
  - safe_docking
  - override /algo: safe_docking_curve
