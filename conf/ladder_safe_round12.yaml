# experiments/ladder.py --config-name ladder_safe_round12: the safe-docking ladder's twelfth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round12, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first eleven rounds):
#   python experiments/ladder.py --config-name ladder_safe_round12 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round12 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round12 stage=evaluate
# Why this round: is it the budget or the algorithm? Round 7 left "more episodes" as the step not taken, and
# round 9's policies had not converged at 4200 episodes (docs/results/safe_docking/round9/learning_curves.csv,
# 5 seeds, means over blocks of 600 episodes: the return -5265, -5170, -5138 over the last three, the policy's
# std 0.47, 0.34, 0.26, still falling; the episode cost 9.2, 9.0, 8.7 against the limit of 1). No schedule
# depends on total_episodes (no learning-rate annealing, conf/algo/wsr_e_ppo.yaml), so the probe is
# experiment=safe_docking as committed trained for twice as long, 8400 episodes: the committed run continued.
# The hope, not measured: the deterministic policy moves further toward the dock in time as the stochastic
# policy narrows, without losing the robustness the cost buys. It doubles the training time (the issue's
# target of 5 min per run is already unmet at 4200 episodes on today's machine).
# The rung: experiment=safe_docking as committed (policies/safe_docking_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round12
robustness:                 # held out: the twelfth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round12.episodes}
  seed: ${heldout_round12.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-11
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-22, before the probe below was trained): round 11's rule. The probe is screened
# on seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal
# 1.119 and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%,
# tied 99.5%). It qualifies if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any
# of the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains
# on one of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled
# compound share above theirs by more than 2 points. If it qualifies it becomes a rung whose seeds 2-4 are
# trained before anything else is decided, and experiment=safe_docking becomes that rung only if, over its 5
# seeds on the validation draws, it meets the same rule against the committed policies (mean nominal recovery
# 1.149; pooled x0 and v0 100%, compound 74.7%, tied 99.6%); the held-out draws are evaluated once, after
# that choice. If it does not qualify, the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
# The probe by the rule (validation.csv, seeds 0 and 1, 2026-12-22), against safe_docking_seed0 and _seed1
# (the same rows as rounds 9-11): probe_budget_8400 does not qualify. Nominal 1.098 and 1.134 x the bound (mean
# 1.116, 0.007 below: not a gain), never above the envelope; docked inside the envelope x0 and v0 100%,
# compound 68.5% and 72.0% (pooled 70.25%, -3.25 points), tied 94.5% and 99.5% (97.0%, -2.5): it loses more
# than 2 points on two scenarios. Force TV 3493 and 3591 N, largest step 80 and 90 N (3431 and 3359 N, 55 and
# 63 N). In training the return is flat after ~3000 episodes (means over blocks of 600 from episode 3000 on:
# seed 0 -4980 to -5044, seed 1 -5029 to -5119) while the episode cost (block means) stays at 5.9-13.9 against the limit of 1 and lambda keeps rising
# (seed 0: 1.29 at 4200, 1.86 at 8400; seed 1: 1.15, 1.37). No rung is added and experiment=safe_docking stays as committed:
# at twice the budget the policy does not get faster or more robust; the budget is not what limits it.
probes:
  - name: probe_budget_8400
    change: "experiment=safe_docking trained for 8400 episodes instead of 4200 (total_episodes=8400): the committed run continued, no schedule depends on the budget"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, total_episodes=8400]
