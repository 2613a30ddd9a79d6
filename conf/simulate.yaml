# experiments/simulate.py: open-loop responses of the simulator (no learning).
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

forces: [800.0, 1200.0]   # N, constant command forces (cf. the constant-tension baseline)
low_force: 100.0          # N, a low force like the failed ablations' (Figs 17-19: 27-102 N)

hydra:
  run:
    dir: outputs/simulate/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
