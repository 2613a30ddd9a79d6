# experiments/robustness.py: every controller on the same held-out draws of every scenario, the
# sensor scenarios included (issue 24): the fair table, its headline and Fig 16. No training.
#   python experiments/robustness.py                 # = make robustness (22-40 min, see the Makefile; no training)
#   python experiments/robustness.py scenarios=[sensors] episodes=100 out_dir=/tmp/rob
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

out_dir: docs/results/robustness
# The held-out draws of issue 19 (conf/ladder.yaml: heldout), committed before any variant they
# judge was trained; never used for a choice. The sensor scenarios draw their noise streams and
# drift rates from the same per-draw generators.
seed: 20261216
episodes: 1000              # distinct draws per scenario, the same for every controller and seed
horizon_s: 200.0            # s, as conf/compare.yaml
rest_v_tol: 0.001           # m/s, as conf/compare.yaml
scenarios: [initial_position, initial_velocity, compound, compound_tied,            # paper 5.3 (Fig 16)
            sensor_noise, sensor_latency, command_delay, sensor_drift, sensors, field]   # sensors and valve (conf/scenario/)
# conf/compare.yaml's classical controllers, in both tunings (*_robust: experiments/tune.py mode=robust;
# *_robust_feasible: tuned on the feasible compound plants alone, experiment=safe_docking's training draws), and
# the envelope tracker that also reads a load cell on the cable (conf/compare.yaml; the best classical controller
# of the safe-docking rounds since round 6, and the base of the residual policies of rounds 13-16): its state is
# measured as the others' (through the sensor scenarios' noise, latency and drift), its load cell exactly
classical: [kedt_pid, kedt_pid_robust, kedt_pid_robust_feasible, envelope_tracking, envelope_tracking_robust, envelope_tracking_robust_feasible,
            envelope_tracking_load_cell, envelope_tracking_load_cell_robust_feasible,
            # held to issue 19's nominal targets for the learned controller (conf/tune.yaml, nominal_limits; 2026-12-23)
            envelope_tracking_load_cell_robust_feasible_cap105, envelope_tracking_load_cell_robust_feasible_cap102,
            kedt_pid_robust_feasible_matched,
            # the envelope tracker with its command shaped, held to the same limits (conf/tune.yaml; 2026-12-24)
            envelope_tracking_robust_feasible_matched_smooth, envelope_tracking_load_cell_robust_feasible_matched_smooth]
learned:                    # group -> committed policies (policies/index.md)
  paper: [paper_seed0, paper_seed1, paper_seed2, paper_seed3, paper_seed4]
  docking: [docking_seed0, docking_seed1, docking_seed2, docking_seed3, docking_seed4]
  safe_docking: [safe_docking_seed0, safe_docking_seed1, safe_docking_seed2, safe_docking_seed3, safe_docking_seed4]   # since round 9 (2026-12-22)
  safe_docking_round3: [safe_docking_round3_seed0, safe_docking_round3_seed1, safe_docking_round3_seed2, safe_docking_round3_seed3, safe_docking_round3_seed4]   # rounds 3-8
  safe_sensors: [safe_sensors_seed0, safe_sensors_seed1, safe_sensors_seed2, safe_sensors_seed3, safe_sensors_seed4]
# paired.csv / paired.md: each learned group against each classical controller and against the ceiling on
# the same draws (experiments/robustness.py, paired). The margin is issue 19's "within 2 points of the
# in-envelope ceiling", set by the issue before any safe variant was trained, not chosen here.
paired:
  groups: [safe_docking]    # the learned groups paired.md lists (paired.csv holds every group)
  ceiling_margin: 0.02      # rate: "within the margin" where the 95% interval of ceiling - group lies below it

hydra:
  run:
    dir: ${out_dir}
  output_subdir: null
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
