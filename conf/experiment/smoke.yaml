# @package _global_
# A few seconds: 2 iterations of 4 short episodes of a PPO algo (any of conf/algo/ but sac), for
# tests and a first look at the outputs. SAC's is experiment=smoke_sac: the update keys below are
# PPO's, so `experiment=smoke algo=sac` is refused, naming one of them.
total_episodes: 8
checkpoint_every: 1
algo:
  batch_episodes: 4
  # 2 epochs of 4 minibatches of ~100 transitions per update, not the algo's own (Table 4's 10 x 32
  # would be minibatches of ~12 transitions here): a smoke run's training took 1.07 s instead of 2.5 s
  # (in-process, 2026-12-24); train() ran 114 times in one profiled run of the test suite
  update_epochs: 2
  num_minibatches: 4
env:
  episode:
    max_steps: 100
eval:
  episodes: 4
update_processes: 1         # a few seconds of training: the critic process's start (~2 s) would be most of it
