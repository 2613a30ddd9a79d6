# experiments/ladder.py --config-name ladder_safe_round22: the safe-docking ladder's twenty-second round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round22, committed alone
# before anything here was written or trained), beside the rung it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round22 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round22 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round22 stage=evaluate
# Why this round: rounds 20-21 told the policy each plant's true push at the dock speed (privileged). The
# load-cell tracker reading the push from a least-squares fit of the force balance (envelope_load_cell_fit,
# wsr_ppo/controllers/push_fit.py: deployable) keeps as many of the standing held-out compound draws as the one
# told it (88.9% against 88.6% at 1.046 x; lost_plants.md), so the information is deployable with a load cell.
# Told the push as a number, the learned policy used it little (round 21: 75.8%, against the tracker's 88.6%):
# it must learn what a push means for the braking. These probes are given what the tracker acts on instead, the
# speed the measured plant's in-envelope braking curve allows at x, from the fitted push (algo.braking_curve=true,
# wsr_ppo/rollout/braking_curve.py; deployable: the state and the load cell). Probes: experiment=safe_docking
# with it (PPO-Lagrangian, as committed), and round 21's Sauté on PPO-Lagrangian with it.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round22
robustness:                 # held out: the twenty-second round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round22.episodes}
  seed: ${heldout_round22.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-21
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained): rounds 20-21's. Each probe is screened on
# seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal 1.119
# and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%, tied
# 99.5%). The curve "is used" if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any of
# the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains on one
# of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled compound share
# above theirs by more than 2 points. Unlike rounds 20-21 the input is deployable, so a probe that uses it is a
# candidate rung: its seeds 2-4 are trained before any held-out draw is seen, and the held-out draws then judge
# its five seeds against the committed five; a probe that does not is evaluated on the held-out draws once, on
# its two seeds, after the validation rows and this rule's outcome are committed.
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-21): **neither uses the curve**; three of the four runs stop short of the dock on the nominal
# plant. probe_curve: seed 0 rests at x = 0.135 m (its training success 36% at the end), seed 1 at 1.859 m (it stopped
# docking in training: success 0% over its last 5 iterations); compound 1.0% and 0.0%, x0 and v0 0%.
# probe_curve_saute_lagrangian: seed 0 docks at 1.105 x the bound inside the envelope (0% of the steps above it), x0
# and v0 100%, compound 76.0%, tied 100%, but with a rougher force (TV 4371 N, largest step 324 N, against the
# committed 3431 N and 55 N); seed 1 rests at 0.108 m (training success 1%), compound 11.5%, tied 13.0%. Training:
# 1287-1306 s each, four at a time on the 2 cores. As the rule says, no seeds 2-4 are trained and no rung is added;
# the held-out draws are evaluated once, on the two probes' seeds, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
probes:
  - name: probe_curve
    change: "experiment=safe_docking reading the measured plant's braking curve at x, from the load cell's fitted push (algo.braking_curve=true: deployable)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.braking_curve=true]
  - name: probe_curve_saute_lagrangian
    change: "round 21's Sauté on PPO-Lagrangian reading the braking curve instead of the told push (deployable)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true]
