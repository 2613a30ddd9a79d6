# experiments/ladder.py --config-name ladder_safe_round11: the safe-docking ladder's eleventh round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round11, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first ten rounds):
#   python experiments/ladder.py --config-name ladder_safe_round11 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round11 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round11 stage=evaluate
# Why this round (from rounds 6, 8, 9 and 10, docs/results/safe_docking/): every learned policy of rounds 3-10
# lies on the robust frontier of a controller that reads (x, v) alone (frontier.md): it buys robustness on the
# compound plants with recovery time, and round 10 showed that round 9's whole-episode cost discount (0.999) is
# what buys it. A controller that reads the plant can leave that frontier: the load-cell tracker keeps 91-92%
# of the compound draws inside the envelope (rounds 6-10). The learned policies that read the load cell's drift
# (rounds 6-8) were all trained with the cost's advantages only centred, where lambda's weight grows with the
# cost's horizon (round 8): at 0.98 they gained nothing (66.0% compound, seed 0), at 0.99 one seed of five held,
# at 0.999 they were too cautious to dock in time (1.722 x). Round 9's standardised cost advantages were never
# given the drift. This round does: experiment=safe_docking as committed (standardised, 0.999) reading the load
# cell's drift over 40 steps as round 6's probe_drift_scaled_40 did, and the same at the cost discount 0.99
# (~10 s), the hope being that a policy that can read how hard its plant brakes needs less caution, so the
# shorter horizon's speed comes without round 10's loss of robustness. Not measured before this round.
# The rung: experiment=safe_docking as committed (policies/safe_docking_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round11
robustness:                 # held out: the eleventh round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round11.episodes}
  seed: ${heldout_round11.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-10
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-22, before either probe below was trained). Each probe is screened on two seeds,
# 0 and 1, against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal 1.119 and
# 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%, tied 99.5%).
# A probe qualifies if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above
# it, <= 0.5 mm/s over), pooled over the two seeds it loses no more than 2 points docked inside the envelope on
# any of the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it
# gains on one of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled
# compound share above theirs by more than 2 points. If both qualify, the one with the larger pooled compound
# share; within 2 points of each other, the faster. The rung then trains seeds 2-4 (its seeds 0 and 1 are the
# probe's runs, copied: the same config and code). experiment=safe_docking becomes that rung only if, over its
# 5 seeds on the validation draws, all 5 dock on the nominal plant inside the envelope and, against the
# committed policies (mean nominal recovery 1.149; pooled x0 and v0 100%, compound 74.7%, tied 99.6%), it loses
# no more than 2 points on any scenario, its mean recovery is no more than 0.02 above, and it gains on one of
# the two by the same margins. The held-out draws are evaluated once, after that. Whatever is chosen, both
# probes' rows are reported.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-22), against safe_docking_seed0 and _seed1
# (nominal 1.119 and 1.127 x the bound; docked inside the envelope: x0 and v0 100%, compound 73.5% and 73.5%,
# tied 99.5% and 99.5%; the same rows as rounds 9 and 10):
# - probe_drift_standardized_0999 does not qualify: seed 0 does not dock on the nominal plant (it comes to rest
#   0.691 m out, never above the envelope: in training its success rate fell to 0 and its cost to 0 and stayed
#   there); seed 1 docks at 1.091 x the bound with compound 61.5% and tied 100%.
# - probe_drift_standardized_099 is faster, 1.096 and 1.090 x the bound (mean 1.093, 0.030 below), but loses
#   robustness: compound 46.0% and 55.5% (pooled 50.75%, -22.75 points) and tied 67.0% and 81.5% (74.25%,
#   -25.25), docked at all on 96.0% and 98.5% of the compound draws: it docks them, above the envelope.
#   Not a rung (loses more than 2 points).
# No rung is added and experiment=safe_docking stays as committed. Given the load cell's drift, round 9's
# algorithm does not leave the robust frontier: at 0.99 the policy spends the information on speed, not on
# staying inside the envelope on the plants that brake harder.
probes:
  - name: probe_drift_standardized_0999
    change: "experiment=safe_docking (the cost's advantages standardised, discounted by 0.999) reading the load cell's drift over 40 steps (round 6's probe_drift_scaled_40)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.history=40, algo.history_pull=true, algo.history_response=false, algo.history_pull_scale=2.5e-4]
  - name: probe_drift_standardized_099
    change: "probe_drift_standardized_0999 with the cost discounted by 0.99 (~10 s) instead of 0.999"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.history=40, algo.history_pull=true, algo.history_response=false, algo.history_pull_scale=2.5e-4,
                algo.constraint.cost_gamma=0.99]
