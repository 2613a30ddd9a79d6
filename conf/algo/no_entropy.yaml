# Ablation 5.4.2: WSR-E-PPO without the entropy bonus (PBRS kept).
defaults:
  - wsr_e_ppo
name: no_entropy
ent_coef: 0.0
