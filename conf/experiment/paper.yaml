# @package _global_
# The paper's run: Table 4 as is (4200 episodes, 30 per iteration) on the default towing preset,
# with the default algo (wsr_e_ppo) and in-process rollouts (on 2 cores the 30-worker backend
# gives the same numbers, slower: make bench). It selects no algo or rollout itself, so
# `experiment=paper algo=no_pbrs` or `rollout=workers` combine with it as written.
total_episodes: 4200
