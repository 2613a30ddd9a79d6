# @package _global_
# Ablation 5.4.3 / comparison 5.5: PPO with neither PBRS nor the entropy bonus.
defaults:
  - wsr_e_ppo@algo
algo:
  name: vanilla_ppo
  ent_coef: 0.0
env:
  reward:
    use_pbrs: false
