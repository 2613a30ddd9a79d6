# Optional (pip install -e '.[launchers]'): run a multirun's jobs in parallel processes on this
# machine. python experiments/train.py -m hydra/launcher=local_parallel seed=0,1,2,3,4
defaults:
  - joblib
n_jobs: 2                   # one job per core; each run then uses rollout.num_workers=0
