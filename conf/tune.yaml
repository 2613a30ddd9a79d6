# experiments/tune.py: the tunings behind the classical controllers' values in conf/compare.yaml.
#   python experiments/tune.py                       # nominal: the grid below, one episode each -> <out_dir>/<kind>.csv, best first
#   python experiments/tune.py mode=robust           # robust: Optuna on the learned controller's training draws -> <out_dir>/robust_<search>.csv
#   python experiments/tune.py mode=robust 'robust.only=[kedt_pid]'   # one search
#   make tune                                        # both, into docs/results/tuning/
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

mode: nominal               # nominal (the grid) | robust (the Optuna search below)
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
  envelope_load_cell:       # the envelope tracker's grid; the load cell's window fixed at 4 s (40 steps), the
    margin: [0.8, 0.85, 0.9, 0.93, 0.95, 0.97, 0.99, 1.0]   # one the learned probes read (conf/ladder_safe_round6.yaml)
    k: [0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0]
    window: [40]

# Robust tuning (issue 24): the same chance as the learned controller. experiment=docking and
# experiment=safe_docking train on the compound +-10% draws (conf/scenario/compound.yaml), so the
# classical controllers are tuned on compound draws too, under a seed of their own (used by no
# training, validation or held-out set), to the comparison's horizon and rest condition
# (conf/compare.yaml). Objective, lexicographic (wsr_ppo.controllers.tuning.robust_score): draws
# docked inside the velocity envelope (the paper's pseudo-hard constraint, which these controllers
# are designed to keep), then draws docked, then the mean recovery / time-optimal bound. The first
# trial is the nominal tuning of conf/compare.yaml, so the search can only improve on it.
# Budget: 200 trials x 100 draws = 20,000 episodes per search, against 4200 for one training run of
# experiment=safe_docking and 36,600 for the 11 seed-0 variants its choice was made between (10
# probes and the capped-stop-point rung: 8 x 3000 + 3 x 4200). With the widened searches below the
# envelope tracker had 60,000 and KEDT+PID 40,000; the first search alone gave them 80% and 75% of
# the tuning draws docked inside the envelope, against 81% and 75% for the best of all.
robust:
  scenario: compound        # conf/scenario/: the learned controllers' training distribution
  seed: 31415               # the tuning draws' seed (used by nothing else)
  draws: 100                # episodes per trial, the same draws for every trial
  trials: 200
  sampler_seed: 0           # Optuna's TPESampler (multivariate); trials run one after another
  horizon_s: 200.0          # s, as conf/compare.yaml
  rest_v_tol: 0.001         # m/s, as conf/compare.yaml
  only: null                # null: every search below; or a list of search names
  # Every search that was run, each its own study and file (robust_<search>.csv); a search is
  # kept when a later one widens its ranges (two ended at an edge of theirs), and conf/compare.yaml's
  # <controller>_robust is the best trial over every search of that controller.
  searches:                 # search -> the conf/compare.yaml controller, its space ([low, high] or [low, high, log]), fixed values
    kedt_pid_first:
      controller: kedt_pid
      space:
        v_c: [0.02, 0.05]         # m/s cruise
        x_b: [0.25, 2.5]          # m braking distance
        kp: [1.0e3, 1.0e6, log]   # N s/m
        ki: [1.0, 1.0e5, log]     # N/m (ended at 7e4, near the edge: widened below)
        kd: [1.0e2, 1.0e6, log]   # N s^2/m
      fixed: {tf: 0.5}            # s derivative filter (as the nominal tuning)
    kedt_pid:
      controller: kedt_pid
      space:
        v_c: [0.02, 0.05]
        x_b: [0.25, 2.5]
        kp: [1.0e3, 1.0e6, log]
        ki: [1.0, 1.0e6, log]
        kd: [1.0e2, 1.0e6, log]
      fixed: {tf: 0.5}
    envelope_tracking_first:
      controller: envelope_tracking
      space:
        margin: [0.6, 1.0]        # fraction of the time-optimal braking curve tracked (ended at 0.616: widened)
        k: [0.0, 10.0]            # 1/s speed-error feedback
      fixed: {}
    envelope_tracking_second:
      controller: envelope_tracking
      space:
        margin: [0.3, 1.0]
        k: [0.0, 10.0]            # ended at 9.25: widened
      fixed: {}
    envelope_tracking:
      controller: envelope_tracking
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {}
    # The same distribution as experiment=safe_docking (2026-12-17): it trains on the compound plants
    # that can dock inside the envelope (env.scenario.feasible: envelope), so these searches draw
    # only those (feasible: envelope; default all). The widest space of each controller, 200 trials
    # of 100 draws each; the best trial is <controller>_robust_feasible in conf/compare.yaml.
    kedt_pid_feasible:
      controller: kedt_pid
      feasible: envelope
      space:
        v_c: [0.02, 0.05]
        x_b: [0.25, 2.5]
        kp: [1.0e3, 1.0e6, log]
        ki: [1.0, 1.0e6, log]
        kd: [1.0e2, 1.0e6, log]
      fixed: {tf: 0.5}
    envelope_tracking_feasible:
      controller: envelope_tracking
      feasible: envelope
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {}
    # The tracker with a load cell (2026-12-17, round 6 of the safe-docking ladder): the same search as
    # envelope_tracking_feasible's (space, draws, trials), the window as in its nominal tuning
    envelope_tracking_load_cell_feasible:
      controller: envelope_tracking_load_cell
      feasible: envelope
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {window: 40}
    # Under issue 19's targets for the learned controller on the nominal plant (2026-12-23): the same searches,
    # each trial admissible only if it docks the nominal plant inside the envelope and meets nominal_limits
    # there (one more nominal episode per trial, wsr_ppo.controllers.tuning.robust_search): _cap105 and _cap102
    # the recovery target (1.05 x the in-envelope bound) and goal (1.02); _targets that target and the force
    # quality of experiment=docking (force TV 3528 N, largest step 99 N: docs/reproduction.md) as well, so
    # that a classical controller is held to everything the learned one is. conf/compare.yaml:
    # <controller>_robust_feasible_cap105, _cap102, _targets (the best admissible trial; none where none is).
    envelope_tracking_load_cell_feasible_cap105:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {window: 40}
    envelope_tracking_load_cell_feasible_cap102:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.02}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {window: 40}
    envelope_tracking_load_cell_feasible_targets:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05, force_tv_N: 3528, force_max_step_N: 99}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {window: 40}
    kedt_pid_feasible_targets:
      controller: kedt_pid
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05, force_tv_N: 3528, force_max_step_N: 99}
      space:
        v_c: [0.02, 0.05]
        x_b: [0.25, 2.5]
        kp: [1.0e3, 1.0e6, log]
        ki: [1.0, 1.0e6, log]
        kd: [1.0e2, 1.0e6, log]
      fixed: {tf: 0.5}
    # Matched to experiment=safe_docking as committed (its worst seed on the nominal plant: 1.240 x the bound,
    # force TV 3431 N, largest step 74 N; docs/reproduction.md, issue 19's targets): a classical controller no
    # slower and no rougher there than the learned one, whose compound share is then compared at equal terms.
    envelope_tracking_load_cell_feasible_matched:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {window: 40}
    envelope_tracking_feasible_matched:   # the envelope tracker reads (x, v) alone, as safe_docking does
      controller: envelope_tracking
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
      fixed: {}
    # The trackers with their command shaped (2026-12-24, wsr_ppo.controllers.envelope.CommandShaper): full drive
    # within `hold` of the dock and a ramp of at most `slew` on the set-point. Unshaped, no trial of either tracker
    # met a force-quality limit (their law cuts the drive to 0 near the dock and slams it to full there: steps of
    # >= 903 N). The same draws, trials and objective as the searches above, the matched and the target limits;
    # the first trial is the nominal tuning's margin and k with slew and hold drawn by the sampler (the nominal
    # tuning has neither). _first: the wide space (slew 50-2000 N/s log, 5-200 N per 0.1 s step; hold 0-0.5 m),
    # run for three of the four (not for the load-cell tracker's targets, stopped for time once the others had
    # shown the wide space's failure); none of their trials met the limits: TPE went for the compound share with
    # slow ramps (slew 50-80 N/s) and long holds (0.3-0.4 m), which do not dock the nominal plant inside the
    # envelope within the limits. Measured then on the nominal plant alone (a grid of 6048: margin 0.6-1.0, k 0-0.5
    # /s, slew 150-990 N/s, hold 0-0.3 m), the matched limits are met by 105 points of the tracker's grid (104 of
    # the load-cell tracker's), all with margin 0.78-1.0, k 0.05-0.2 /s, slew 150-600 N/s and hold 0.05-0.15 m; the target
    # limits by none (the fastest flight inside the envelope within their force quality: 1.066 x). The second
    # searches (no suffix) draw from around that region: margin 0.6-1.0, k 0-2 /s (2: the nominal tuning's, the
    # first trial), slew from 100 N/s to the step limit (740 or 990 N/s), hold 0-0.3 m.
    envelope_tracking_feasible_matched_smooth_first:
      controller: envelope_tracking
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
        slew: [50.0, 2000.0, log]   # N/s
        hold: [0.0, 0.5]            # m
      fixed: {}
    envelope_tracking_feasible_matched_smooth:
      controller: envelope_tracking
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.6, 1.0]
        k: [0.0, 2.0]
        slew: [100.0, 740.0]
        hold: [0.0, 0.3]
      fixed: {}
    envelope_tracking_feasible_targets_smooth_first:
      controller: envelope_tracking
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05, force_tv_N: 3528, force_max_step_N: 99}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
        slew: [50.0, 2000.0, log]
        hold: [0.0, 0.5]
      fixed: {}
    envelope_tracking_feasible_targets_smooth:
      controller: envelope_tracking
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05, force_tv_N: 3528, force_max_step_N: 99}
      space:
        margin: [0.6, 1.0]
        k: [0.0, 2.0]
        slew: [100.0, 990.0]
        hold: [0.0, 0.3]
      fixed: {}
    envelope_tracking_load_cell_feasible_matched_smooth_first:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.3, 1.0]
        k: [0.0, 40.0]
        slew: [50.0, 2000.0, log]
        hold: [0.0, 0.5]
      fixed: {window: 40}
    envelope_tracking_load_cell_feasible_matched_smooth:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        margin: [0.6, 1.0]
        k: [0.0, 2.0]
        slew: [100.0, 740.0]
        hold: [0.0, 0.3]
      fixed: {window: 40}
    envelope_tracking_load_cell_feasible_targets_smooth:
      controller: envelope_tracking_load_cell
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.05, force_tv_N: 3528, force_max_step_N: 99}
      space:
        margin: [0.6, 1.0]
        k: [0.0, 2.0]
        slew: [100.0, 990.0]
        hold: [0.0, 0.3]
      fixed: {window: 40}
    kedt_pid_feasible_matched:
      controller: kedt_pid
      feasible: envelope
      nominal_limits: {recovery_over_bound: 1.240, force_tv_N: 3431, force_max_step_N: 74}
      space:
        v_c: [0.02, 0.05]
        x_b: [0.25, 2.5]
        kp: [1.0e3, 1.0e6, log]
        ki: [1.0, 1.0e6, log]
        kd: [1.0e2, 1.0e6, log]
      fixed: {tf: 0.5}

# out_dir= is where the results go: Hydra then makes no folder of its own (no .hydra/ among results)
hydra:
  run:
    dir: ${wsr.first:${out_dir},outputs/tune/${now:%Y-%m-%d_%H-%M-%S}}
  output_subdir: ${wsr.unless:${out_dir},.hydra}
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
