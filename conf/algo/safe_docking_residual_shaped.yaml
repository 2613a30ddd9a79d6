# conf/algo/safe_docking_residual.yaml on a smooth base: the load-cell tracker with its command shaped (full drive
# within `hold` of the dock, a ramp of at most `slew` on the set-point; wsr_ppo.controllers.envelope.CommandShaper),
# tuned robustly on the tuning draws under safe_docking's own nominal terms (conf/compare.yaml's
# envelope_tracking_load_cell_robust_feasible_matched_smooth: docs/results/tuning/
# robust_envelope_tracking_load_cell_feasible_matched_smooth.csv, trial 138: 87% of them docked inside the
# envelope; nominal 1.232 x the bound, force TV 3426 N, largest step 69 N). The residual rounds 13-16 corrected the
# unshaped tracker, whose force steps by the full 1800 N; the safe-docking ladder's nineteenth round
# (conf/ladder_safe_round19.yaml) measures this base. Copied here: the run's config defines the run.
defaults:
  - safe_docking_residual
name: safe_docking_residual_shaped
residual:
  base:
    kind: envelope_load_cell
    margin: 0.8076228266045706
    k: 0.10198970319554679  # 1/s
    window: 40              # steps (4 s)
    slew: 685.6097570355455 # N/s
    hold: 0.09649955688975931  # m
