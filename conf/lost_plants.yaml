# experiments/lost_plants.py: which held-out compound plants every controller of the robustness table
# loses, by the water's push at the dock speed (wsr_ppo/analysis/lost_plants.py), and the load-cell
# tracker told that push (privileged: an instrument, not a controller of record).
#   python experiments/lost_plants.py     # = make lost-plants (after make robustness) -> docs/results/safe_docking/lost_plants.*
defaults:
  - robustness               # the same held-out draws, horizon, classical controllers and learned groups
  - _self_

out_dir: docs/results/safe_docking
plants: compound             # compound or compound_tied (not `scenario`: that name is the config group conf/scenario/)
outcomes_csv: docs/results/robustness/outcomes.csv.gz   # every controller's outcome per draw (make robustness)
# bins of the push H(-v_min) [N]: <= 0 cannot dock inside the envelope; the nominal plant pushes 169 N;
# the compound +-10% draws span about -250 to 560 N
edges: [-.inf, 0, 50, 100, 150, 200, 300, .inf]
told:
  # the load-cell tracker held to 1.05 x the bound on the nominal plant (1.046 x; deviation 48), flown at its
  # own margin and at each margin below (fixed in advance: slower flights, none chosen)
  base: envelope_tracking_load_cell_robust_feasible_cap105
  margins: [0.92, 0.90, 0.88, 0.85]
# load-cell trackers of conf/compare.yaml flown again with their push fitted from the load cell
# (kind envelope_load_cell_fit, wsr_ppo/controllers/push_fit.py: deployable; each one's parameters unchanged,
# none re-tuned): the robust one and the one held to safe_docking's nominal terms with its command shaped
fitted: [envelope_tracking_load_cell_robust_feasible, envelope_tracking_load_cell_robust_feasible_matched_smooth]
figure: [docking, safe_docking, safe_docking_round3, envelope_tracking_robust_feasible, kedt_pid_robust_feasible_matched,
         envelope_tracking_robust_feasible_matched_smooth, envelope_tracking_load_cell_robust_feasible,
         envelope_tracking_load_cell_robust_feasible_matched_smooth]
# learned policies the robustness table does not hold (a ladder round's probes), flown here on the same draws:
# {group: [run directory or committed policy, ...]}; make ladder-safe passes round 20's (out_dir .../round20)
runs: null
