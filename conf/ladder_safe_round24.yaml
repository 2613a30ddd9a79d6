# experiments/ladder.py --config-name ladder_safe_round24: the safe-docking ladder's twenty-fourth round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round24, committed alone
# before anything here was written or trained), beside the rungs it branches from and the classical controllers
# on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round24 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round24 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round24 stage=evaluate
# Why this round: round 23's rung (curve_exit_saute_lagrangian) keeps 8 points more of the held-out compound
# plants than experiment=safe_docking, faster, but misses issue 19's force-quality target: force TV 5713-6175 N
# and largest step 144-255 N against experiment=docking's 3528 N and 99 N. Read from its committed nominal
# trajectory (round23/trajectories.csv, seed 0): 3919 of its 5713 N of TV come inside the success box, where
# the command chatters between ~600 and 1800 N as the UUV crosses the dock (t = 105-108 s). There the cable has
# no braking authority (g(x) -> 0), so the surrogate leaves the mean free and nothing shapes it; a further
# 1193 N (largest step 131 N) in the first 0.5 m. The two probes add CAPS's temporal term (Mysore et al. 2021)
# on the deterministic command, algo.smooth_temporal (wsr_ppo/algos/smoothness.py), at two weights a decade
# apart fixed before training: 0.1 and 1.0 (per action unit of mean command step, F_max / 2 = 900 N).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round24
robustness:                 # held out: the twenty-fourth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round24.episodes}
  seed: ${heldout_round24.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-23
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-24, before the probes below were trained). Each probe is screened on seeds 0 and 1
# against round 23's rung curve_exit_saute_lagrangian seeds 0 and 1 on the same validation draws (its rows in
# round23/validation.csv: nominal 1.118 and 1.094 x the bound, mean 1.106; docked inside the envelope, pooled:
# x0 and v0 100%, compound 83.25%, tied 100%). A weight "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over);
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N (experiment=docking's
#     worst);
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is no more than 0.02 x the bound above 1.106.
# If both weights are used, the one with the higher pooled validation compound share is the candidate rung (a
# tie: 0.1, the smaller change). The candidate's seeds 2-4 are trained before any held-out draw is seen, and the
# held-out draws judge its five seeds beside the rungs above; a probe that is not used is evaluated on the
# held-out draws once, on its two seeds, after the validation rows and this rule's outcome are committed.
# The probes by the rule (round24/validation.csv, seeds 0 and 1, 2026-12-24), against curve_exit_saute_lagrangian
# seeds 0 and 1 (the same rows as round 23): **neither weight is used**. Every run docks on the nominal plant inside
# the envelope (0% of the steps above it), x0, v0 and tied 100%, but the force is no smoother:
#   probe_smooth_01: 1.104 and 1.107 x (mean 1.105), compound 84.0% and 89.0% (pooled 86.5%, +3.25), force TV 6868
#     and 7861 N, largest step 150 and 254 N: fails force quality;
#   probe_smooth_1: 1.087 and 1.140 x (mean 1.114), compound 78.5% and 78.0% (pooled 78.25%, -5.0: fails), TV 7223
#     and 2596 N, largest step 120 and 56 N: seed 0 fails force quality, seed 1 meets it.
# Why (measured after the rule's outcome, on the runs): the nominal deterministic flight enters the box at ~87 s and
# crosses the dock at ~106 s, after the 100 s training episodes end; on 60 stochastic 100 s compound episodes of
# probe_smooth_01 seed 0, 0.02% of the steps lie within 1 cm of the dock (1 of 60 episodes comes within 5 mm), and
# the median episode ends at x = 0.100 m. The term smooths the command on the states it is trained on; the TV
# inside the box (5039-5864 N of 6868-7861) is on states training never visits. Training: 1459-1472 s each, four at
# a time (round 23's probes without the term: 1188-1219 s).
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
  - name: probe_smooth_01
    change: "round 23's rung with CAPS's temporal smoothness on the deterministic command, weight 0.1 (algo.smooth_temporal=0.1)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit, algo.smooth_temporal=0.1]
  - name: probe_smooth_1
    change: "round 23's rung with CAPS's temporal smoothness on the deterministic command, weight 1.0 (algo.smooth_temporal=1.0)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit, algo.smooth_temporal=1.0]
