# experiments/compare.py: every controller and trained policy on the same scenarios and seeds
# (paper 5.5, Figs 20-23), beside the time-optimal bound.
#   python experiments/compare.py                                   # the classical controllers
#   python experiments/compare.py +policies.wsr_e_ppo=outputs/train/wsr_e_ppo/<run> \
#       +policies.sac=outputs/train/sac/<run>                       # ... and trained agents
#   python experiments/compare.py env.scenario.x0_range=0.2 episodes=200   # a Monte Carlo
#   make compare                                                    # the committed nominal table
defaults:
  - env: towing
  - scenario: nominal       # per-episode draws of paper 5.3 (conf/scenario/), into env.scenario
  - _self_
  - override hydra/job_logging: none

episodes: 1                 # scenario draws; the nominal scenario has none (one episode says all)
seed: 0                     # seed of the draws (identical for every controller)
stochastic: false           # trained policies: false = deterministic action, true = sampled
# Every controller runs on after docking for this long (training episodes keep 100 s): a controller
# still drifting past the dock at 100 s is seen, and docked needs the UUV at rest at the end.
horizon_s: 200.0            # s
rest_v_tol: 0.001           # m/s: docked = in the box from the recovery time on and |v| < 1 mm/s at the end
out_dir: null               # null: the Hydra run directory (outputs/compare/<time>)

# The classical controllers (wsr_ppo/controllers). Each one's values come from the grid search
# on the nominal scenario of `make tune` (experiments/tune.py, conf/tune.yaml), whose full
# ranking is docs/results/tuning/<kind>.csv: docked first, inside the velocity envelope next,
# then the shortest recovery (or, if nothing docks, the smallest final distance).
controllers:
  constant_tension:
    kind: constant
    # No constant force docks (the tension that carries the UUV in also carries it through).
    # 650 N ends closest to the dock (|x| = 0.08 m, but at 0.022 m/s) of the 0-1800 N scan;
    # the paper states no level.
    force: 650.0
  kedt_pid:
    kind: kedt_pid
    v_c: 0.04               # m/s cruise (best of 0.02-0.05; tied at 87.1 s with 0.045 and x_b = 2.0)
    x_b: 1.5                # m braking distance (best of 0.25-2.5)
    kp: 1.0e5               # N s/m
    ki: 1.0e4               # N/m
    kd: 1.0e5               # N s^2/m
    tf: 0.5                 # s derivative filter (fixed)
  envelope_tracking:
    kind: envelope
    margin: 1.0             # fraction of the time-optimal braking curve tracked (best of 0.8-1.0)
    k: 2.0                  # 1/s speed-error feedback (best of 0-5, tied with 5; 0.5-5 within 0.1 s)
  # The same two controllers tuned with the learned controllers' chance (issue 24): on the compound
  # +-10% draws they train on (seed 31415, 100 draws, 200 s), by Optuna's TPE sampler, for the most
  # draws docked inside the envelope, then docked, then the shortest recovery / bound
  # (`python experiments/tune.py mode=robust`, conf/tune.yaml: robust). Each value is the best trial
  # over every search of that controller (robust.searches; docs/results/tuning/robust_<search>.csv, 200 trials each).
  kedt_pid_robust:          # robust_kedt_pid.csv trial 164: 75% docked, 75% inside the envelope, 1.912 x bound
    kind: kedt_pid          #   (its nominal tuning on the same draws: 64%, 49%, 1.268)
    v_c: 0.0241676388566963     # m/s
    x_b: 1.841012487101274      # m
    kp: 81527.31594458972       # N s/m
    ki: 106924.70910491783      # N/m
    kd: 300.54549064146147      # N s^2/m
    tf: 0.5                     # s (fixed)
  envelope_tracking_robust: # robust_envelope_tracking_second.csv trial 141: 97% docked, 81% inside, 1.564 x bound
    kind: envelope          #   (its nominal tuning on the same draws: 76%, 32%, 1.068)
    margin: 0.554929051265258   # -
    k: 9.253548931887273        # 1/s
  # Tuned on the distribution experiment=safe_docking trains on (2026-12-17): the same compound draws
  # (seed 31415, 100, 200 s) but only the plants that can dock inside the envelope (scenario.feasible:
  # envelope), the widest search space of each, 200 trials (robust_<controller>_feasible.csv).
  kedt_pid_robust_feasible: # robust_kedt_pid_feasible.csv trial 54: 89% docked, 89% inside the envelope, 1.900 x bound
    kind: kedt_pid          #   (its nominal tuning on the same draws: 75%, 59%, 1.253)
    v_c: 0.02746954933503484    # m/s
    x_b: 2.416121038509364      # m
    kp: 256164.11880252833      # N s/m
    ki: 73710.81064012976       # N/m
    kd: 682052.5295888269       # N s^2/m
    tf: 0.5                     # s (fixed)
  envelope_tracking_robust_feasible: # robust_envelope_tracking_feasible.csv trial 173: 99% docked, 95% inside, 1.618 x bound
    kind: envelope          #   (its nominal tuning on the same draws: 90%, 40%, 1.064)
    margin: 0.5544405490152979  # -
    k: 10.757488330032697       # 1/s

  # With a load cell on the cable (2026-12-17, round 6 of the safe-docking ladder): the envelope tracker
  # following the braking curve of the plant the cable's measured pull reveals (wsr_ppo/controllers/
  # envelope_load_cell.py). It reads more than the others, as the learned policies of algo.history_pull do.
  envelope_tracking_load_cell:  # docs/results/tuning/envelope_load_cell.csv (the envelope grid, window 40 steps)
    kind: envelope_load_cell
    margin: 1.0             # as the nominal tracker's: on the nominal plant it is that tracker
    k: 2.0                  # 1/s
    window: 40              # steps (4 s), the window of the learned probes
  # Tuned as envelope_tracking_robust_feasible was (conf/tune.yaml: the same space, draws and trials)
  envelope_tracking_load_cell_robust_feasible: # robust_envelope_tracking_load_cell_feasible.csv trial 165: 100% docked, 100% inside, 1.153 x bound
    kind: envelope_load_cell  #   (its nominal tuning on the same draws: 98%, 20%, 0.998)
    margin: 0.8278771591029189  # -
    k: 0.6019947224721641        # 1/s
    window: 40                  # steps (fixed)
  # Tuned as above but held to issue 19's targets for the learned controller on the nominal plant (conf/tune.yaml,
  # robust.searches.*_cap105 / _cap102 / _targets / _matched; 2026-12-23): the best trial that docks the nominal
  # plant inside the envelope within the limits. A search with no such trial has no controller here.
  envelope_tracking_load_cell_robust_feasible_cap105: # robust_envelope_tracking_load_cell_feasible_cap105.csv trial 143: 100% docked, 90% inside, nominal 1.046 x bound
    kind: envelope_load_cell    #   (81 of 200 trials within 1.05 x; force TV 246 kN on the nominal plant (compare.py): a feedback gain k ~ 39 /s chatters)
    margin: 0.9438561087305885  # -
    k: 38.56991323864975        # 1/s
    window: 40                  # steps (fixed)
  envelope_tracking_load_cell_robust_feasible_cap102: # robust_envelope_tracking_load_cell_feasible_cap102.csv trial 23: 100% docked, 73% inside, nominal 1.018 x bound
    kind: envelope_load_cell    #   (64 of 200 trials within 1.02 x)
    margin: 0.9766263752867963  # -
    k: 5.66843486422583         # 1/s
    window: 40                  # steps (fixed)
  # _targets (1.05 x, force TV <= 3528 N, largest step <= 99 N, experiment=docking's): no trial of either
  # controller met them (KEDT+PID's fastest nominal flight inside the envelope 1.086 x, 1.0503 x in _matched; the load-cell tracker's
  # smallest largest step 903 N). _matched (no slower or rougher than safe_docking's worst seed: 1.240 x,
  # 3431 N, 74 N): KEDT+PID below; no trial of the load-cell tracker (its steps of >= 903 N) nor of the envelope
  # tracker (>= 1086 N) in any trial.
  kedt_pid_robust_feasible_matched: # robust_kedt_pid_feasible_matched.csv trial 130: 69% docked, 69% inside, nominal 1.213 x bound, TV 3420 N, largest step 17 N
    kind: kedt_pid          #   (30 of 200 trials within the limits)
    v_c: 0.04228684011403475    # m/s
    x_b: 2.2793871388000833     # m
    kp: 57187.43459725119       # N s/m
    ki: 4685.984801088059       # N/m
    kd: 1760.5458741167581      # N s^2/m
    tf: 0.5                     # s (fixed)
  # The envelope tracker with its command shaped (wsr_ppo.controllers.envelope.CommandShaper: full drive within
  # `hold` of the dock, a ramp of at most `slew`; 2026-12-24), tuned as kedt_pid_robust_feasible_matched was
  # (conf/tune.yaml: robust.searches.envelope_tracking_feasible_matched_smooth): reads (x, v) alone, as
  # safe_docking does, and flies the nominal plant no slower and no rougher than safe_docking's worst seed.
  envelope_tracking_robust_feasible_matched_smooth: # robust_envelope_tracking_feasible_matched_smooth.csv trial 191: 99% docked, 70% inside, nominal 1.203 x bound, TV 3415 N, largest step 69 N
    kind: envelope              #   (44 of 200 trials within the limits)
    margin: 0.8038737652952641  # -
    k: 0.21426379463280398      # 1/s
    slew: 691.8945809085515     # N/s
    hold: 0.10163589372672835   # m
  # The same with the load cell (robust.searches.envelope_tracking_load_cell_feasible_matched_smooth): more
  # information than safe_docking reads, the same nominal terms.
  envelope_tracking_load_cell_robust_feasible_matched_smooth: # robust_envelope_tracking_load_cell_feasible_matched_smooth.csv trial 138: 98% docked, 87% inside, nominal 1.232 x bound, TV 3426 N, largest step 69 N
    kind: envelope_load_cell    #   (45 of 200 trials within the limits)
    margin: 0.8076228266045706  # -
    k: 0.10198970319554679      # 1/s
    slew: 685.6097570355455     # N/s
    hold: 0.09649955688975931   # m
    window: 40                  # steps (fixed)
  # _targets_smooth (1.05 x, TV <= 3528 N, largest step <= 99 N): no trial of either shaped tracker (conf/tune.yaml)

policies: {}                # name: a run directory or checkpoint of experiments/train.py

# out_dir= is where the results go: Hydra then makes no folder of its own (no .hydra/ among results)
hydra:
  run:
    dir: ${wsr.first:${out_dir},outputs/compare/${now:%Y-%m-%d_%H-%M-%S}}
  output_subdir: ${wsr.unless:${out_dir},.hydra}
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
