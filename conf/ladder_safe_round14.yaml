# experiments/ladder.py --config-name ladder_safe_round14: the safe-docking ladder's fourteenth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round14, committed
# alone before any of this round's variants was committed or trained), beside the rung it branches from
# and the classical controllers on the same draws (make ladder-safe runs it after the first thirteen rounds):
#   python experiments/ladder.py --config-name ladder_safe_round14 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round14 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round14 stage=evaluate
# Why this round: round 13's residual policies kept far more of the compound validation plants inside the
# envelope than the committed ones (pooled 83.0% at +-0.25, 90.0% at +-0.5, against 73.5%) but lost the
# tied-thrust ones (83.75% and 97.0% against 99.5%), on which their base alone keeps 100% (round 12's held-out
# draws). They were trained on the compound plants with an independent thrust only (conf/scenario/compound.yaml),
# so the correction learned there is applied to a plant family it never saw. The probes train round 13's two
# residual policies on a mixture of the two families the evaluation holds: each training plant's thrust is tied
# to its perturbed drag with probability 0.5 (env.scenario.tied_share, envs/scenarios.py: draw_plant; chosen
# before training as the two families' equal weight, not measured). The hope, not measured: the tied plants
# kept as the base keeps them, the compound gain kept.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round14
robustness:                 # held out: the fourteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round14.episodes}
  seed: ${heldout_round14.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-13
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
# same rows as rounds 9-13): neither qualifies, and the mixture did not keep the tied plants. Both never leave the
# envelope on the nominal plant and keep x0 and v0 at 100%. probe_residual_025_mixed: nominal 1.086 and 1.084 x
# the bound (mean 1.085, 0.038 below: a gain), but compound 62.0% and 62.0% (pooled 62.0%, -11.5 points) and tied
# 80.0% and 79.5% (79.75%, -19.75). probe_residual_05_mixed: nominal 1.145 and 1.099 (mean 1.122, -0.001), compound
# 72.5% and 80.5% (pooled 76.5%, +3.0: a gain), but tied 100.0% and 91.5% (95.75%, -3.75): it loses more than 2
# points on tied. Against round 13's probes trained on independent thrust only (the same validation draws):
# compound 83.0% -> 62.0% (0.25) and 90.0% -> 76.5% (0.5), tied 83.75% -> 79.75% and 97.0% -> 95.75%. Force TV
# 7643 and 7651 N, largest step 1575 N (0.25); 5243 and 5207 N, 1350 and 848 N (0.5). No rung is added and
# experiment=safe_docking stays as committed; the held-out draws are evaluated once, after this is committed.
probes:
  - name: probe_residual_025_mixed
    change: "round 13's probe_residual_025 trained on a mixture of the compound plants: each one's thrust tied to its perturbed drag with probability 0.5 (env.scenario.tied_share=0.5)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, +env.scenario.tied_share=0.5]
  - name: probe_residual_05_mixed
    change: "round 13's probe_residual_05 (the correction bounded by +-0.5, +-450 N) trained on the same mixture"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5, +env.scenario.tied_share=0.5]
