# experiments/ladder.py --config-name ladder_safe_round15: the safe-docking ladder's fifteenth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round15, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first fourteen rounds):
#   python experiments/ladder.py --config-name ladder_safe_round15 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round15 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round15 stage=evaluate
# Why this round: round 13's +-0.5 residual policy kept 89.0-91.0% of the compound validation plants inside the
# envelope but lost 2.5 points on the tied ones, and round 14 measured where (docs/reproduction.md, fourteenth
# round): every breach of the residual policies lies within 1 cm of the dock, where they cross 1-3 mm/s above
# the envelope's floor (6 mm/s) for 7-9 steps; a limit of 1 on the mean episode cost lets a few percent of the
# plants do that. The probes charge the speeds just under the envelope as cost too (env.reward.cost_margin, the
# existing switch of the ladder's cost_margin rung, there 4 mm/s without a base): 1 and 2 mm/s, chosen before
# training as the median excesses measured (1.6-3.5 mm/s) bracketed from below; the base's reference is at most 0.83 of the
# envelope, 1 mm/s under its floor at the dock and 8.5 mm/s under its 50 mm/s cruise, so the margin bites near
# the dock only. Round 13's +-0.5 residual policy otherwise (independent thrust, algo=safe_docking_residual).
# The hope, not measured: the dock crossed inside the envelope on the plants it was lost on, the compound gain kept.
# (Corrected after the round, the rest above unchanged: re-measured on round 13's four runs, the breaches exceed the
# envelope by 0.5-7.7 mm/s at worst, medians 1.4-3.5 mm/s, for 6-14 steps; docs/reproduction.md, fourteenth round.)
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round15
robustness:                 # held out: the fifteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round15.episodes}
  seed: ${heldout_round15.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-14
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
# same rows as rounds 9-14): neither qualifies, on time alone. Both never leave the envelope on the nominal plant
# and keep x0, v0 and now tied at 100%. probe_residual_05_margin1: compound 88.5% and 92.5% (pooled 90.5%, +17.0
# points: a gain), tied 100.0% and 100.0% (+0.5), but nominal 1.181 and 1.177 x the bound (mean 1.179, +0.056:
# more than the 0.02 allowed). probe_residual_05_margin2: compound 89.0% and 92.5% (90.75%, +17.25), tied 100.0%
# and 100.0%, nominal 1.181 and 1.185 (mean 1.183, +0.060). Against round 13's probe_residual_05 (no margin, the
# same draws): tied 97.0% -> 100.0%, compound 90.0% -> 90.5% and 90.75%, nominal 1.140 -> 1.179 and 1.183. Force
# TV 5182 and 5060 N, largest step 719 N (1 mm/s); 5184 and 5157 N, 1281 and 802 N (2 mm/s). No rung is added and
# experiment=safe_docking stays as committed; the held-out draws are evaluated once, after this is committed.
probes:
  - name: probe_residual_05_margin1
    change: "round 13's probe_residual_05 (the correction of the load-cell tracker bounded by +-0.5, +-450 N) with speeds within 1 mm/s under the envelope counted as cost (env.reward.cost_margin=0.001)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5, env.reward.cost_margin=0.001]
  - name: probe_residual_05_margin2
    change: "probe_residual_05_margin1 with a 2 mm/s cost margin (env.reward.cost_margin=0.002)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5, env.reward.cost_margin=0.002]
