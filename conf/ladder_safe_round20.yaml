# experiments/ladder.py --config-name ladder_safe_round20: the safe-docking ladder's twentieth round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round20, committed alone
# before anything here was written or trained), beside the rung it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round20 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round20 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round20 stage=evaluate
# Why this round: a diagnostic. "Which compound plants are lost" (docs/reproduction.md, make lost-plants) found
# that every controller fast on the nominal plant loses the plants whose water pushes 100 N or less at the dock
# speed (22.6% of the possible ones; safe_docking keeps 0-9% of them), and that the load-cell tracker held to
# 1.046 x keeps 88.6% of the standing held-out compound draws when told each plant's true push (79.0% as it is).
# The learned policies given the load cell's drift (rounds 5, 6, 8, 11) had only its extrapolated reading. Here
# the policy is told the push exactly (algo.told_push: privileged, no sensor gives it), so the round asks whether
# the constrained PPO of experiment=safe_docking uses the information when it has it, which decides whether the
# learned controller's gap is one of information or of learning. Probes: experiment=safe_docking told the push,
# at the committed cost discount 0.999 and at 0.99 (~10 s; round 11's faster probe). Nothing of this round can
# become experiment=safe_docking, whatever it measures: its input has no sensor to come from.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round20
robustness:                 # held out: the twentieth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round20.episodes}
  seed: ${heldout_round20.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-19
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained): round 11's, read as the answer to the
# round's question. Each probe is screened on seeds 0 and 1 against the committed safe_docking_seed0 and _seed1
# on the same validation draws (nominal 1.119 and 1.127 x the bound, mean 1.123; docked inside the envelope,
# pooled: x0 and v0 100%, compound 73.5%, tied 99.5%). The told push "is used" if both its seeds dock on the
# nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over), pooled it loses no more
# than 2 points docked inside the envelope on any of the four scenarios, its mean nominal recovery is no more
# than 0.02 x the bound above theirs, and it gains on one of the two: its mean nominal recovery below theirs by
# more than 0.02 x the bound, or its pooled compound share above theirs by more than 2 points. No seeds 2-4 are
# trained and no rung is added either way (the input is privileged); the held-out draws are evaluated once,
# after the validation rows and this rule's outcome are committed.
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-19): the told push is not used, by either. probe_told_push_0999: nominal 1.239 and 1.253 x
# the bound (mean 1.246, +0.123: more than the 0.02 allowed), 0% of the steps above the envelope, x0 and v0 100%,
# compound 63.5% and 57.0% (pooled 60.25%, -13.25 points: more than the 2 allowed), tied 100% and 100% (+0.5);
# force TV 3005 and 3226 N, largest step 14 and 37 N. probe_told_push_099: seed 0 stops short on the nominal plant
# (rests at x = 0.195 m: not docked; x0 and v0 0%, compound 5.0%, tied 0%: safe and useless, as round 11's seed 0
# at 0.999), seed 1 1.141 x, compound 72.0%, tied 100%. Where the told policies lose, by push (round20/lost_plants.md,
# after the choice): they keep more of the plants that push 50-150 N than safe_docking and far fewer of those that
# push 300 N and more. Training: 1352-1361 s each, four at a time on the 2 cores. No rung is added; the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
probes:
  - name: probe_told_push_0999
    change: "experiment=safe_docking told each plant's true water force at the dock speed (algo.told_push=true: privileged, a diagnostic)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.told_push=true]
  - name: probe_told_push_099
    change: "probe_told_push_0999 with the cost discounted over ~10 s (algo.constraint.cost_gamma=0.99, round 11's faster probe)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.told_push=true, algo.constraint.cost_gamma=0.99]
