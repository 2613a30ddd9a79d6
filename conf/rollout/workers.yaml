# The paper's multi-process rollout (section 5.2: 30 workers): each worker process (no torch)
# steps a contiguous slice of the batch; observations/actions cross in shared memory.
defaults:
  - in_process
num_workers: 30
