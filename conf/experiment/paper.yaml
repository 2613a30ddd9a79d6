# @package _global_
# The paper's run: Table 4 as is (4200 episodes, 30 per iteration) on the default towing preset.
# Rollouts in-process: on 2 cores the 30-worker backend gives the same numbers, slower (make bench).
defaults:
  - override /algo: wsr_e_ppo
  - override /rollout: in_process
total_episodes: 4200
