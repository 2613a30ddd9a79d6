# experiments/ladder.py --config-name ladder_safe_round29: the safe-docking ladder's twenty-ninth round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round29, committed alone in
# 111997f before this round's config or runs), beside the rungs it branches from and the classical controllers on
# the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round29 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round29 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round29 stage=evaluate
# Why this round: round 28 refuted the noise hypothesis for experiment=safe_docking_curve's cruise margin (0.045 m/s
# under the 0.05 m/s envelope; 1.090-1.126 x the bound). Next on round 28's list: the per-episode budget. Sauté's
# budget and the PPO-Lagrangian's cost limit are 1 cost unit per episode (1 mm/s of excess, summed over the steps).
# Issue 19's envelope target allows 0.5 mm/s over on 0.5% of the steps, i.e. up to 2.5 units in a 100 s training
# episode (1000 steps). The committed budget is 2.5x tighter than that. The probe gives both the target's own
# allowance: algo.saute.budget=2.5, algo.constraint.cost_limit=2.5. The deterministic policy is what the target
# judges, and the rule checks it on the nominal plant and on every validation draw.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round29
robustness:                 # held out: the twenty-ninth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round29.episodes}
  seed: ${heldout_round29.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-28
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the probe below was trained): round 28's, against experiment=safe_docking_curve's
# seeds 0 and 1 on the same validation draws (1.110 and 1.126 x, mean 1.118; docked inside the envelope, pooled: x0,
# v0 and tied 100%, compound 83.5%). The probe "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over), evaluated to 200 s as every run;
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N;
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is at least 0.01 x the bound below 1.118 (the recovery is what it aims at).
# If used, it is the candidate rung budget_25: its seeds 2-4 are trained before any held-out draw of this round is
# seen, and it becomes experiment=safe_docking_curve only if its five seeds on the validation draws keep every target
# experiment=safe_docking_curve meets (docked inside the envelope 5/5, force quality, x0/v0 >= 99%, tied >= 98%), lose
# no more than 2 points pooled on compound against its five seeds (82.4%), and their mean nominal recovery is at least
# 0.01 x the bound below theirs (1.108). If not used, it is evaluated on the held-out draws once, on its two seeds,
# after the validation rows and this rule's outcome are committed.
# The probe by the rule (round29/validation.csv, seeds 0 and 1, 2026-12-25), against safe_docking_curve's seeds 0 and 1:
# **used**. Both seeds dock on the nominal plant inside the envelope (0% of the steps above it, 2.1 and 1.9 mm/s under
# it at the closest) at 1.098 and 1.102 x the bound (mean 1.100: 0.018 below 1.118), x0, v0 and tied 100%, compound 82.0%
# and 83.5% (pooled 82.75%, -0.75), force TV 3404 and 3366 N, largest step 94 and 61 N. Training: 1172-1188 s each, two at
# a time beside a clean-clone test run. As the rule says, it is the candidate rung budget_25: the probe's own seeds 0-4
# (seeds 2-4 added below; the same resolved config, nothing copied), trained before any held-out draw of this round is
# seen.
# The candidate's five seeds on the validation draws (round29/validation.csv, 2026-12-25), before any held-out draw:
# every seed docks on the nominal plant inside the envelope (0% of the steps above it) at 1.098, 1.102, 1.102, 1.099,
# 1.094 x the bound (mean 1.0987, worst 1.102; safe_docking_curve's 1.090-1.126, mean 1.1084, worst 1.126), x0, v0 and
# tied 100%, compound 80.0-83.5% (pooled 81.7%; theirs 82.4%, -0.7), force TV 3339-3405 N, largest step 56-94 N. Every
# target safe_docking_curve meets, and the compound within 2 points, but its mean recovery is 0.0097 x the bound below
# theirs (0.0093 below the 1.108 the rule names), short of the rule's 0.01: **it does not become
# experiment=safe_docking_curve**, which stays as committed. Its seeds 2-4 trained in 1017-1026 s each, three at a time.
# It is evaluated on the held-out draws once, as the rule says for what is not taken (round29/ladder.md).
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
  - name: safe_docking_curve
    change: "experiment=safe_docking_curve as committed (policies/safe_curve_seed0-4: rung curve_uncapped_rate_10 of conf/ladder_safe_round27.yaml), not retrained"
    policies: safe_curve_seed{seed}
    base: safe_docking      # its overrides (round 27's rung's): experiment=safe_docking_curve but for algo.name
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped, algo.smooth_temporal=10.0,
                algo.smooth_temporal_power=2]
probes:
  - name: probe_budget_25
    change: "experiment=safe_docking_curve with Sauté's per-episode budget and the PPO-Lagrangian's cost limit at 2.5 cost units, issue 19's own allowance for a 100 s episode (algo.saute.budget=2.5, algo.constraint.cost_limit=2.5)"
    seeds: [0, 1, 2, 3, 4]  # 0 and 1 the probe's by the rule; 2-4 the candidate rung budget_25's, added after its outcome
    overrides: [experiment=safe_docking_curve, algo.saute.budget=2.5, algo.constraint.cost_limit=2.5]
