# @package _global_
# Beyond the paper (its section 6, future work): the paper run (Table 4) trained with domain
# randomisation, every training episode drawing the compound perturbation of section 5.3
# (conf/scenario/compound.yaml). Evaluated on held-out draws beside the nominally trained policy.
defaults:
  - override /scenario: compound
total_episodes: 4200
