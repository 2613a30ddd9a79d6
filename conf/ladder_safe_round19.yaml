# experiments/ladder.py --config-name ladder_safe_round19: the safe-docking ladder's nineteenth round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round19, committed alone
# before anything here was written or trained), beside the rung it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round19 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round19 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round19 stage=evaluate
# Why this round: the idea "Where the ladder stops" left last, a smooth robust base for a residual policy. The
# residual policies of rounds 13-16 corrected the unshaped load-cell tracker, whose force steps by the full 1800 N
# (their TV 5060-8413 N, steps 719-1800 N); round 13's +-0.25 probe flew the nominal plant 0.08 x the bound faster
# than that base (1.089 against 1.166) and kept more compound validation plants than the committed policies, but
# lost tied-thrust plants; round 15's 1 mm/s cost margin kept every tied plant. The base here is the load-cell
# tracker with its command shaped and tuned under safe_docking's own nominal terms (deviation 49,
# algo=safe_docking_residual_shaped: 1.232 x, TV 3426 N, steps 69 N on the nominal plant; 76.2% of the standing
# held-out compound draws inside the envelope). Probes: the correction bounded by +-0.25 and +-0.5, both with round
# 15's 1 mm/s cost margin. The hope, not measured: a residual faster than its base, with the base's smooth force
# and more of its compound plants than the committed policies.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round19
robustness:                 # held out: the nineteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round19.episodes}
  seed: ${heldout_round19.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-18
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-24, before the probes below were trained): round 11's rule. Each probe is screened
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
# compound 74.7%, tied 99.6%) and its force quality is no worse than theirs on the nominal plant (TV <= 3431 N,
# largest step <= 74 N, their worst seed); the held-out draws are evaluated once, after that choice. If none
# qualifies, the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-18): neither qualifies, on time alone. Both dock on the nominal plant without leaving the
# envelope (0% of the steps) and keep x0 and v0 at 100%. probe_residual_shaped_025: nominal 1.226 and 1.221 x the
# bound (mean 1.224, +0.101: more than the 0.02 allowed), compound 76.0% and 75.5% (pooled 75.75%, +2.25 points: a
# gain), tied 99.0% and 98.0% (98.5%, -1.0: within the 2 allowed). probe_residual_shaped_05: nominal 1.205 and 1.268
# (mean 1.237, +0.114), compound 76.0% and 83.0% (79.5%, +6.0), tied 99.0% and 100.0% (99.5%, +0.0). Force quality,
# unlike rounds 13-16's residuals, as the committed policies': TV 3517 and 3654 N, largest step 74 and 69 N (0.25);
# 3287 and 3424 N, 74 and 73 N (0.5); the committed 3431 and 3359 N, 55 and 63 N. Unlike round 13's residual on the
# unshaped tracker (0.08 x the bound faster than its base), these fly the nominal plant about as their base does
# (1.232 x). Training, four at a time on the 2 cores: 832-841 s each. No rung is added and experiment=safe_docking
# stays as committed; the held-out draws are evaluated once, after this is committed.
probes:
  - name: probe_residual_shaped_025
    change: "experiment=safe_docking's algorithm as a residual policy on the shaped load-cell tracker matched to safe_docking's nominal terms (algo=safe_docking_residual_shaped), the correction bounded by +-0.25 (+-225 N), speeds within 1 mm/s under the envelope counted as cost (env.reward.cost_margin=0.001)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual_shaped, env.reward.cost_margin=0.001]
  - name: probe_residual_shaped_05
    change: "probe_residual_shaped_025 with the correction bounded by +-0.5 (+-450 N)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual_shaped, algo.residual.scale=0.5, env.reward.cost_margin=0.001]
