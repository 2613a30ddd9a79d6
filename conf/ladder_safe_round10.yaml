# experiments/ladder.py --config-name ladder_safe_round10: the safe-docking ladder's tenth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round10, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first nine rounds):
#   python experiments/ladder.py --config-name ladder_safe_round10 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round10 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round10 stage=evaluate
# Why this round (from the ninth, docs/results/safe_docking/round9/validation.csv): round 9 changed two keys
# at once, for one hypothesis (the cost's advantages standardised, algo.constraint.cost_advantages=standardize,
# and the cost discounted over the whole episode, cost_gamma=0.999). Together they bought robustness (validation
# compound docked inside the envelope 74.7% against 63.2%, tied 99.6% against 92.0%) and cost recovery time
# (1.119-1.240 x the bound nominally against 1.045-1.078). Neither was measured alone. This round takes each
# back out of experiment=safe_docking as committed, one at a time, to see which buys the robustness and which
# costs the time: standardised at the reward's discount (0.98), and centred at 0.999. The hope read off the
# update, not measured: at 0.98 a breach is credited to the ~5 s before it only, so the policy need not slow
# down the whole approach, while the standardised weight still keeps lambda's pull on the cost at the reward's scale.
# The rung: experiment=safe_docking as committed (policies/safe_docking_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round10
robustness:                 # held out: the tenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round10.episodes}
  seed: ${heldout_round10.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-9
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-22, before either probe below was trained). Each probe is screened on two
# seeds, 0 and 1, against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal
# 1.119 and 1.127 x the bound, mean 1.123). A probe becomes a rung if both its seeds dock on the nominal plant
# inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over) and, pooled over the two seeds, it
# loses no more than 2 points docked inside the envelope on any of the four scenarios while its mean nominal
# recovery is below theirs by more than 0.02 x the bound; if both do, the one with the lower mean recovery.
# The rung then trains seeds 2-4 (its seeds 0 and 1 are the probe's runs, copied: the same config and code).
# experiment=safe_docking becomes that rung only if, over its 5 seeds on the validation draws, all 5 dock on
# the nominal plant inside the envelope, pooled it loses no more than 2 points on any of the four scenarios
# against the committed policies, and its mean nominal recovery is below theirs (1.149) by more than 0.02 x
# the bound. The held-out draws are evaluated once, after that. Whatever is chosen, both probes' rows are the
# ablation of round 9 and are reported.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-22), against safe_docking_seed0 and _seed1
# (nominal 1.119 and 1.127 x the bound; docked inside the envelope: x0 and v0 100%, compound 73.5% and 73.5%,
# tied 99.5% and 99.5%; the same rows as round 9's):
# - probe_standardized_cost_098 is round 3's robustness at round 3's speed: 1.058 and 1.044 x the bound
#   (mean 1.051, 0.072 faster), but compound 65.5% and 62.5% (pooled 64.0%, -9.5 points) and tied 94.0% and
#   91.5% (92.75%, -6.75). Round 3's seeds 0 and 1 had 65.5%, 63.0% and 96.0%, 91.5%: the standardised
#   advantages at the reward's discount change nothing measurable. Not a rung (loses more than 2 points).
# - probe_centered_cost_0999 keeps the robustness and the time of the committed: 1.154 and 1.144 x the bound
#   (mean 1.149, 0.026 slower), compound 75.5% and 71.5% (pooled 73.5%, +0), tied 99.5% and 94.5% (97.0%,
#   -2.5). Not a rung (slower).
# No rung is added and experiment=safe_docking stays as committed. The ablation's reading: the whole-episode
# discount (0.999) buys round 9's robustness and costs its recovery time; standardising the cost's advantages
# adds little beside it (tied +2.5 points pooled, 0.026 x the bound faster, on two seeds).
probes:
  - name: probe_standardized_cost_098
    change: "experiment=safe_docking with the cost discounted by the reward's 0.98 (algo.constraint.cost_gamma=null, ~5 s) instead of 0.999: its advantages still standardised"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.constraint.cost_gamma=null]
  - name: probe_centered_cost_0999
    change: "experiment=safe_docking with the cost's advantages only centred (algo.constraint.cost_advantages=center, OmniSafe's) instead of standardised: still discounted over the whole episode (0.999)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=center]
