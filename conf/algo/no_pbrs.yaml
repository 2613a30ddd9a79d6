# @package _global_
# Ablation 5.4.1: WSR-E-PPO without potential-based shaping (base penalty + terminal bonus only).
defaults:
  - wsr_e_ppo@algo
algo:
  name: no_pbrs
env:
  reward:
    use_pbrs: false
