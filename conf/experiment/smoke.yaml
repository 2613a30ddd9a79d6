# @package _global_
# A few seconds: 2 iterations of 4 short episodes, for tests and a first look at the outputs.
total_episodes: 8
checkpoint_every: 1
algo:
  batch_episodes: 4
  update_epochs: 2
  num_minibatches: 4
env:
  episode:
    max_steps: 100
eval:
  episodes: 4
