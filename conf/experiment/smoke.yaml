# @package _global_
# A few seconds: 2 iterations of 4 short episodes, for tests and a first look at the outputs.
# It sets only keys every algo has, so `experiment=smoke algo=sac` works too (SAC then stays in
# its uniform-random warm-up: 800 transitions < algo.learning_starts).
total_episodes: 8
checkpoint_every: 1
algo:
  batch_episodes: 4
env:
  episode:
    max_steps: 100
eval:
  episodes: 4
update_processes: 1         # a few seconds of training: the critic process's start (~2 s) would be most of it
