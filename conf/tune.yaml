# experiments/tune.py: the documented grid search behind the classical controllers' values in
# conf/compare.yaml, on the nominal scenario (one episode per combination, all in one batch).
#   python experiments/tune.py                       # writes <out_dir>/<kind>.csv, best first
#   make tune                                        # into docs/results/tuning/
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

seed: 0
out_dir: null               # null: the Hydra run directory (outputs/tune/<time>)
grids:
  constant:
    force: [0, 25, 50, 75, 100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 375, 400, 425, 450,
            475, 500, 525, 550, 575, 600, 625, 650, 675, 700, 725, 750, 775, 800, 825, 850, 875, 900,
            950, 1000, 1100, 1200, 1300, 1400, 1500, 1600, 1700, 1800]
  kedt_pid:
    v_c: [0.02, 0.03, 0.04, 0.045, 0.05]
    x_b: [0.25, 0.5, 1.0, 1.5, 2.0, 2.5]
    kp: [3.0e3, 1.0e4, 3.0e4, 1.0e5, 3.0e5]
    ki: [0.0, 1.0e2, 1.0e3, 1.0e4]
    kd: [0.0, 1.0e4, 1.0e5]
    tf: [0.5]
  envelope:
    margin: [0.8, 0.85, 0.9, 0.93, 0.95, 0.97, 0.99, 1.0]
    k: [0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0]

# out_dir= is where the results go: Hydra then makes no folder of its own (no .hydra/ among results)
hydra:
  run:
    dir: ${wsr.first:${out_dir},outputs/tune/${now:%Y-%m-%d_%H-%M-%S}}
  output_subdir: ${wsr.unless:${out_dir},.hydra}
  job:
    chdir: false
