# experiments/ladder.py --config-name ladder_safe_round13: the safe-docking ladder's thirteenth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round13, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first twelve rounds):
#   python experiments/ladder.py --config-name ladder_safe_round13 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round13 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round13 stage=evaluate
# Why this round: rounds 3-12 moved constrained PPO from scratch (and round 7 from a clone) along one trade of
# recovery time against robustness (frontier.md), 15-20 points below the load-cell tracker's compound share.
# Round 7's clone of that tracker left its robust law under PPO's updates. A residual policy keeps it: the
# actor's output corrects the robust load-cell tracker by at most +-scale in action units (algo.residual,
# wsr_ppo/algos/residual.py; conf/algo/safe_docking_residual.yaml), so the untrained actor is the tracker
# (89.6-92.4% compound inside the envelope on rounds 9-12's held-out draws, 1.153 x the bound on its tuning
# draws) and PPO-Lagrangian (round 9's algorithm: the envelope's cost standardised, discounted by 0.999) learns
# where to leave it, reading the same load cell. The hope, not measured: faster on the plants the drift says are
# easy, the tracker's robustness kept by the bound. Two bounds: 0.25 (+-225 N) and 0.5 (+-450 N).
# The policy itself is safe or not: the base is part of the policy, not a filter on its actions (the tracker
# never overrides the correction; the sum is the command).
# The rung: experiment=safe_docking as committed (policies/safe_docking_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round13
robustness:                 # held out: the thirteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round13.episodes}
  seed: ${heldout_round13.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-12
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-22, before the probes below were trained): round 11's rule. Each probe is screened
# on seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal
# 1.119 and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%,
# tied 99.5%). It qualifies if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any
# of the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains
# on one of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled
# compound share above theirs by more than 2 points. If both qualify, the one with the larger pooled compound
# share goes on. The one that qualifies becomes a rung whose seeds 2-4 are trained before anything else is
# decided, and experiment=safe_docking becomes that rung only if, over its 5 seeds on the validation draws, it
# meets the same rule against the committed policies (mean nominal recovery 1.149; pooled x0 and v0 100%,
# compound 74.7%, tied 99.6%); the held-out draws are evaluated once, after that choice. If none qualifies,
# the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-22), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-12): neither qualifies. Both never leave the envelope on the nominal plant and keep x0 and
# v0 at 100%. probe_residual_025: nominal 1.093 and 1.086 x the bound (mean 1.089, 0.034 below: a gain), compound
# 83.0% and 83.0% (pooled 83.0%, +9.5 points: a gain), but tied 85.0% and 82.5% (83.75%, -15.75): it loses more
# than 2 points on tied. probe_residual_05: nominal 1.180 and 1.100 (mean 1.140, +0.017: within the 0.02 allowed),
# compound 89.0% and 91.0% (pooled 90.0%, +16.5 points, 2.5 below the validation ceiling of 92.5%), tied 100.0% and
# 94.0% (97.0%, -2.5): it too loses more than 2 points on tied. Force quality, not in the rule: TV 7607 and 7641 N,
# largest step 1575 N (0.25); 5219 and 5373 N, 764 and 935 N (0.5); the base tracker alone on the nominal plant
# 6033 N and 1800 N (the zeroed actor flies it exactly: 1.1656 x the bound both); the committed 3431 and 3359 N,
# 55 and 63 N. No rung is added and experiment=safe_docking stays as committed; the held-out draws are evaluated
# once, after this is committed.
probes:
  - name: probe_residual_025
    change: "experiment=safe_docking's algorithm as a residual policy: the actor corrects the robust load-cell envelope tracker by at most +-0.25 in action units (+-225 N), reading its drift estimate (algo=safe_docking_residual)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual]
  - name: probe_residual_05
    change: "probe_residual_025 with the correction bounded by +-0.5 in action units (+-450 N)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5]
