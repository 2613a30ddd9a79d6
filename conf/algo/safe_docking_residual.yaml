# experiment=safe_docking's algorithm (PPO-Lagrangian on the envelope cost, conf/algo/safe_docking.yaml with
# round 9's standardised cost advantages) as a residual policy (algo.residual, wsr_ppo/algos/residual.py):
# the actor's output corrects the robust load-cell envelope tracker by at most +-scale in action units, so the
# untrained actor is that tracker and PPO learns where to leave it. The safe-docking ladder's thirteenth round
# (conf/ladder_safe_round13.yaml). The actor reads the same load cell as the base (algo.history_pull with the
# drift estimate alone, round 11's inputs), so it can tell the plants apart as the base does.
defaults:
  - safe_docking_standardized
name: safe_docking_residual
history: 40                 # steps (4 s): the base's window too
history_pull: true
history_response: false     # the drift estimate alone: no mean command (the actor's own correction) fed back
history_pull_scale: 2.5e-4  # m/s^2 (round 11: the compound draws' drift spans about +-1 in this unit)
residual:
  # conf/compare.yaml's envelope_tracking_load_cell_robust_feasible, tuned on the tuning draws (seed 31415)
  # only (docs/results/tuning/robust_envelope_tracking_load_cell_feasible.csv, trial 165): 100% of them docked
  # inside the envelope, 1.153 x the bound on them (round 7's teacher). Copied here: the run's config defines the run.
  base:
    kind: envelope_load_cell
    margin: 0.8278771591029189
    k: 0.6019947224721641   # 1/s
    window: 40              # steps (4 s)
  # The correction's bound in action units (F = (a + 1) F_max / 2): 0.25 = +-225 N on the 1800 N drive, 12.5%
  # of its range. Chosen before training, not measured; the round's probes measure 0.25 and 0.5.
  scale: 0.25
  # m: the bound falls linearly from scale at |x| >= fade to 0 at the dock, so the base alone flies the last of
  # the approach (wsr_ppo/algos/residual.py). 0 = off: the bound is scale everywhere (rounds 13-15). The
  # sixteenth round's probes (conf/ladder_safe_round16.yaml) measure 0.03 and 0.125 m.
  fade: 0.0
