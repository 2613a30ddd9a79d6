# experiments/ladder.py --config-name ladder_safe_round21: the safe-docking ladder's twenty-first round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round21, committed alone
# before anything here was written or trained), beside the rung it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round21 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round21 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round21 stage=evaluate
# Why this round: a diagnostic, round 20's next step. Told each plant's push at the dock speed (round 20), the
# PPO-Lagrangian of experiment=safe_docking kept more of the plants that push little and far fewer of those that
# push hard: under a constraint on the mean episode cost over the training plants, one policy may trade plants
# against each other, where issue 19 counts plants. Sauté RL (round 17) constrains each episode instead: the budget
# left is in the state and the reward is replaced once it is spent. Probes: round 17's two Sauté probes told the
# push as well (algo.told_push=true: privileged): Sauté alone (algo=safe_docking_saute; round 17: 1.046-1.048 x,
# 58.2% of its held-out compound draws) and Sauté on PPO-Lagrangian (round 17: 1.151-1.189 x, 70.2%). Nothing of
# this round can become experiment=safe_docking, whatever it measures: its input has no sensor to come from.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round21
robustness:                 # held out: the twenty-first round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round21.episodes}
  seed: ${heldout_round21.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-20
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained): round 20's. Each probe is screened on
# seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal 1.119
# and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%, tied
# 99.5%). The told push "is used" if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any of
# the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains on one
# of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled compound share
# above theirs by more than 2 points. No seeds 2-4 are trained and no rung is added either way (the input is
# privileged); the held-out draws are evaluated once, after the validation rows and this rule's outcome are
# committed.
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-20). probe_told_saute_lagrangian: **the told push is used**. Both seeds dock on the nominal
# plant at 1.127 x the bound (mean 1.127, +0.004: within the 0.02 allowed), 0% of the steps above the envelope, x0
# and v0 100%, compound 77.5% and 76.5% (pooled 77.0%, +3.5 points: a gain of more than 2), tied 99.5% and 100%
# (99.75%, +0.25); force TV 3067 and 3210 N, largest step 38 and 35 N (the committed 3431 and 3359 N, 55 and 63 N).
# Round 17's probe without the push, for comparison (not part of the rule): 1.189 and 1.151 x, compound 76.0% and
# 72.0%. probe_told_saute (Sauté alone, told): not used; seed 0 stops short (rests at x = 0.104 m, 2.9% of its
# steps above the envelope, 5.8 mm/s over), seed 1 docks at 1.656 x but 15.8% of its steps above the envelope
# (32 mm/s over); compound 28.0% and 7.0%, x0 38% and 0% (round 17 without the push: 1.046-1.048 x). Training:
# 1133-1177 s each, four at a time on the 2 cores. As the rule says, no seeds 2-4 are trained and no rung is added
# (the input is privileged); the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
probes:
  - name: probe_told_saute
    change: "round 17's probe_saute (Sauté alone: algo=safe_docking_saute) told each plant's true water force at the dock speed (algo.told_push=true: privileged, a diagnostic)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_saute, algo.told_push=true]
  - name: probe_told_saute_lagrangian
    change: "round 17's probe_saute_lagrangian (Sauté on PPO-Lagrangian) told the push as well"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.told_push=true]
