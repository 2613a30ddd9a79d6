# experiments/ladder.py --config-name ladder_safe_round23: the safe-docking ladder's twenty-third round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round23, committed alone
# before anything here was written or trained), beside the rung it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round23 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round23 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round23 stage=evaluate
# Why this round: round 22's two probes read the measured plant's braking curve (algo.braking_curve=true), whose
# value is 0 inside the success box, where each curve ends (the load-cell tracker's reference). On the validation
# draws three of their four runs stopped at the box's edge, outside it (rest x = 0.108-0.135 m, and one at
# 1.859 m): they tracked the 0. The same two probes with the curve's exit speed held inside the box, capped by the
# envelope (algo.braking_curve_box=exit, wsr_ppo/rollout/braking_curve.py; deployable). Chosen from round 22's
# validation rows alone; round 22's held-out numbers were seen after the rule and did not change it.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round23
robustness:                 # held out: the twenty-third round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round23.episodes}
  seed: ${heldout_round23.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-22
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained): round 22's. Each probe is screened on
# seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws (nominal 1.119
# and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound 73.5%, tied
# 99.5%). The curve "is used" if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any of
# the four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains on one
# of the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled compound share
# above theirs by more than 2 points. The input is deployable, so a probe that uses it is a candidate rung: its
# seeds 2-4 are trained before any held-out draw is seen, and the held-out draws then judge its five seeds against
# the committed five; a probe that does not is evaluated on the held-out draws once, on its two seeds, after the
# validation rows and this rule's outcome are committed.
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-22). probe_curve_exit_saute_lagrangian: **the curve is used**. Both seeds dock on the
# nominal plant inside the envelope (0% of the steps above it) at 1.118 and 1.094 x the bound (mean 1.106, 0.017
# below theirs: within the rule, not a gain by speed), x0 and v0 100%, compound 83.5% and 83.0% (pooled 83.25%,
# +9.75 points: a gain), tied 100% and 100% (+0.5). Its force is rougher: TV 5713 and 5922 N, largest step 144 and
# 190 N (the committed 3431 and 3359 N, 55 and 63 N; issue 19's force-quality target, experiment=docking's 3528 N
# and 99 N, is not in the rule). probe_curve_exit (PPO-Lagrangian): not used; both seeds dock, at 1.089 and 1.038 x
# (mean 1.063: faster by 0.060), but compound 50.5% and 52.0% (pooled 51.25%, -22.25 points) and tied 55.5% and
# 64.0% (-39.75). Round 22's zero inside the box was the stop: every run docks with the exit speed held there.
# Training: 1188-1219 s each, four at a time. As the rule says, probe_curve_exit_saute_lagrangian is a candidate
# rung, curve_exit_saute_lagrangian below: its seeds 0 and 1 are the probe's runs, copied (the same resolved
# config but for run_dir, checked), its seeds 2-4 trained, all before any held-out draw of this round is seen.
# stage=export: the committed policies behind the round's headline numbers (policies/index.md; .pt only: an actor
# that reads the braking curve has no policy.ts)
export:
  curve_exit_saute_lagrangian: safe_curve_round23
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
  - name: curve_exit_saute_lagrangian
    change: "safe_docking with Sauté's per-episode safety budget on its PPO-Lagrangian and the measured plant's braking curve as an input (the load cell's fitted push; the exit speed held inside the success box): probe_curve_exit_saute_lagrangian on 5 seeds"
    base: safe_docking
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit]
probes:
  - name: probe_curve_exit
    change: "round 22's probe_curve with the curve's exit speed held inside the success box, capped by the envelope (algo.braking_curve_box=exit)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.braking_curve=true, algo.braking_curve_box=exit]
  - name: probe_curve_exit_saute_lagrangian
    change: "round 22's probe_curve_saute_lagrangian with the exit speed held inside the box as well"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit]
