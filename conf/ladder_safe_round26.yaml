# experiments/ladder.py --config-name ladder_safe_round26: the safe-docking ladder's twenty-sixth round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round26, committed alone in
# 743f8d2 before anything here was written or trained), beside the rungs it branches from and the classical
# controllers on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round26 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round26 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round26 stage=evaluate
# Why this round: rounds 24-25 found round 23's rung's command dipping where the UUV crosses the dock (most of its
# force's total variation) and smoothed the policy; the dip stayed. Its cause is the input, not the policy: with
# algo.braking_curve_box=exit the braking-curve input inside the success box is min(exit speed, v_limit(x)), and
# v_limit(x) = max(v_min, sqrt(2 a_p |x|)) falls below the ~10 mm/s exit speed within ~2 mm of the dock on either
# side, so the input notches 0.20 -> 0.12 -> 0.20 (x v_max) across the crossing and the command follows it
# (the nominal plant: seed 0 1785 -> 612 -> 1800 N over 104.7-108.3 s). Measured (2026-12-25, before this config, on the
# nominal plant only: no validation or held-out draw): the same trained actors of the rung, seeds 0 and 1, with the
# input's cap removed (algo.braking_curve_box=exit_uncapped, wsr_ppo/rollout/braking_curve.py) dock as before at
# the same recovery (1.118, 1.094 x the bound, to 4 digits, 0% of the steps above the envelope) with a force TV of
# 3365 and 3408 N (5713, 5922 with the cap) and a largest step of 131 and 71 N (144, 190). The probe trains the rung
# with the uncapped input from the start, as experiment=safe_docking's budget (4200 episodes of 100 s), on all five
# seeds at once (the rule below reads all five on the validation draws; none of them sees a held-out draw).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round26
robustness:                 # held out: the twenty-sixth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round26.episodes}
  seed: ${heldout_round26.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-25
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the probe below was trained). probe_curve_uncapped's five seeds are judged on
# the validation draws against the rung curve_exit_saute_lagrangian's five seeds (round 23's runs) on the same draws.
# It "is used" if
#   - every seed docks on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over),
#     evaluated to 200 s as every run;
#   - every seed meets issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N
#     (experiment=docking's worst);
#   - pooled over the five seeds, it loses no more than 2 points docked inside the envelope on any of the four
#     scenarios;
#   - its mean nominal recovery is no more than 0.02 x the bound above the rung's.
# If it is used it is the round's rung: it is then set beside experiment=safe_docking on the same validation rows,
# and if it keeps more of the compound draws inside the envelope (pooled) at a mean nominal recovery no slower, it
# is offered as a named experiment of its own (conf/experiment/safe_docking_curve.yaml), experiment=safe_docking and
# its committed policies unchanged. The held-out draws judge it once, after the validation rows and this rule's
# outcome are committed, whatever the outcome.
# The probe by the rule (round26/validation.csv, 2026-12-25), against curve_exit_saute_lagrangian's five seeds:
# **not used**, on the largest step alone. Every seed docks on the nominal plant inside the envelope (0% of the steps
# above it), x0, v0 and tied 100%; recovery 1.103, 1.110, 1.122, 1.108, 1.091 x (mean 1.107; the rung's 1.110);
# pooled compound 81.1% (the rung's 81.5%, -0.4); force TV 3411, 3351, 3339, 3310, 3428 N (<= 3528 N in every seed;
# the rung's 5713-6175 N), but largest step 111, 113, 91, 98, 85 N: seeds 0 and 1 above 99 N. Those steps come where
# the command leaves full drive (t = 16.1-16.4 s, x = 2.10-2.12 m, a monotone ramp of ~1.1 kN/s), not at the dock:
# within 100-112 s the probe's TV is 0-215 N against the rung's ~2700 N. Training: 2204-2222 s each, five at a time.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
  - name: curve_exit_saute_lagrangian
    change: "round 23's rung: safe_docking with Sauté's per-episode safety budget on its PPO-Lagrangian and the measured plant's braking curve as an input (the exit speed held inside the success box, capped by the envelope); the runs of conf/ladder_safe_round23.yaml"
    base: safe_docking
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit]
probes:
  - name: probe_curve_uncapped
    change: "round 23's rung with the braking-curve input's exit speed not capped by the envelope inside the success box (algo.braking_curve_box=exit_uncapped): no notch at the dock"
    seeds: [0, 1, 2, 3, 4]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped]
