# experiments/evaluate.py: run a trained policy deterministically and save its trajectory.
#   python experiments/evaluate.py checkpoint=outputs/train/wsr_e_ppo/<run>
#   python experiments/evaluate.py checkpoint=<run> 'env_overrides={episode.x0: 2.3}'
defaults:
  - _self_
  - override hydra/job_logging: none

checkpoint: ???             # a run directory (uses checkpoints/last.pt) or a checkpoint file
env_overrides: null         # dotted env parameters changed from the run's own env (the scenario)
episodes: 1                 # episodes (scenario draws); the trajectory files show the first
seed: 0                     # seed of the scenario draws
deterministic: true         # false: sample the Gaussian policy instead of clip(mu)

hydra:
  run:
    dir: outputs/evaluate/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
