# experiments/ladder.py --config-name ladder_safe_round25: the safe-docking ladder's twenty-fifth round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round25, committed alone
# before anything here was written or trained), beside the rungs it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round25 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round25 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round25 stage=evaluate
# Why this round: round 24's smoothness term did not smooth round 23's rung, because most of its force's total
# variation (5039-5864 N of 6868-7861) lies on states training never visits: the nominal flight crosses the dock at
# ~106 s, after the 100 s training episodes end (conf/ladder_safe_round24.yaml). Both probes train on 150 s
# episodes at the same number of transitions per iteration and in all (20 episodes of 1500 steps per iteration,
# 2800 episodes: 140 iterations of 30000 steps, as experiment=safe_docking's 30 x 1000 and 4200), so the run costs
# what the rung costs: probe_horizon150 without the term, probe_horizon150_smooth_01 with round 24's weight 0.1 (the
# weight that kept the compound share on round 24's validation draws; 1.0 lost 5 points). Chosen from round 24's
# validation rows and the runs' own trajectories; round 24's held-out draws had not been evaluated.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round25
robustness:                 # held out: the twenty-fifth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round25.episodes}
  seed: ${heldout_round25.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-24
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained): round 24's. Each probe is screened on seeds
# 0 and 1 against round 23's rung curve_exit_saute_lagrangian seeds 0 and 1 on the same validation draws (nominal
# 1.118 and 1.094 x the bound, mean 1.106; docked inside the envelope, pooled: x0 and v0 100%, compound 83.25%,
# tied 100%). A probe "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over), evaluated to 200 s as every run;
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N (experiment=docking's
#     worst);
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is no more than 0.02 x the bound above 1.106.
# If both are used, the one with the higher pooled validation compound share is the candidate rung (a tie:
# probe_horizon150, the smaller change). The candidate's seeds 2-4 are trained before any held-out draw is seen,
# and the held-out draws judge its five seeds beside the rungs above; a probe that is not used is evaluated on the
# held-out draws once, on its two seeds, after the validation rows and this rule's outcome are committed.
# The probes by the rule (round25/validation.csv, seeds 0 and 1, 2026-12-24), against curve_exit_saute_lagrangian
# seeds 0 and 1: **neither is used**. Every run docks on the nominal plant inside the envelope (0% of the steps
# above it), x0, v0 and tied 100%, but none meets force quality:
#   probe_horizon150: 1.103 and 1.095 x (mean 1.099), compound 80.5% and 79.0% (pooled 79.75%, -3.5: fails), force
#     TV 6271 and 6120 N, largest step 119 and 142 N: fails;
#   probe_horizon150_smooth_01: 1.117 and 1.109 x (mean 1.113), compound 84.5% and 84.5% (pooled 84.5%, +1.25),
#     TV 6332 and 5440 N, largest step 126 and 53 N: fails on TV in both seeds.
# Trained on the crossing, the command still dips where the UUV crosses the dock (seed 1 with the term: 1100 -> 231
# -> 1470 N at 106.6, 108.6 and 127.9 s, steps of 51 N at most): the term keeps each step small, not the path, and TV counts the
# path. Training: 1650-1663 s (without the term) and 1938-1948 s (with it) each, four at a time, beside round 24's
# held-out evaluation.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
  - name: curve_exit_saute_lagrangian
    change: "round 23's rung: safe_docking with Sauté's per-episode safety budget on its PPO-Lagrangian and the measured plant's braking curve as an input (the exit speed held inside the success box); the runs of conf/ladder_safe_round23.yaml"
    base: safe_docking
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit]
probes:
  - name: probe_horizon150
    change: "round 23's rung trained on 150 s episodes at the same transitions (20 x 1500 steps per iteration, 2800 episodes)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit,
                env.episode.max_steps=1500, algo.batch_episodes=20, total_episodes=2800]
  - name: probe_horizon150_smooth_01
    change: "probe_horizon150 with CAPS's temporal smoothness, weight 0.1 (algo.smooth_temporal=0.1)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit,
                env.episode.max_steps=1500, algo.batch_episodes=20, total_episodes=2800, algo.smooth_temporal=0.1]
