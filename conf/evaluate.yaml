# experiments/evaluate.py: run a trained policy deterministically and save its trajectory.
#   python experiments/evaluate.py checkpoint=outputs/train/wsr_e_ppo/<run>
#   python experiments/evaluate.py checkpoint=<run> 'env_overrides={episode.x0: 2.3}'
defaults:
  - _self_
  - override hydra/job_logging: none

checkpoint: ???             # a run directory (uses checkpoints/last.pt) or a checkpoint file
scenario_draws: null        # a conf/scenario/ name: its draws replace the run's own scenario (null: the run's own)
env_overrides: null         # dotted env parameters changed from the run's own env (after scenario)
horizon_s: null             # [s]: episodes run on after docking for this long (null: the run's own episodes)
episodes: 1                 # episodes (scenario draws); the trajectory files show the first
seed: 0                     # seed of the scenario draws
deterministic: true         # false: sample the Gaussian policy instead of clip(mu)
out_dir: null               # where the files go; null: outputs/evaluate/<time>, made only once the input is valid

# Hydra's own folder is a scratch one: a refused input leaves no empty outputs/evaluate/<time>/
hydra:
  run:
    dir: ${wsr.scratch:evaluate}
  output_subdir: null
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
