# @package _global_
# experiment=smoke for SAC (conf/algo/sac.yaml): the same 2 iterations of 4 short episodes, with
# gradient steps from the 100th transition on (its own default, 5000, would leave all 800 in the
# uniform-random warm-up) on minibatches of 32.
defaults:
  - override /algo: sac
total_episodes: 8
checkpoint_every: 1
algo:
  batch_episodes: 4
  learning_starts: 100
  batch_size: 32
env:
  episode:
    max_steps: 100
eval:
  episodes: 4
