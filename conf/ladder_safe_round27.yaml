# experiments/ladder.py --config-name ladder_safe_round27: the safe-docking ladder's twenty-seventh round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round27, committed alone in
# e3d964a before this round's switch, config or runs), beside the rungs it branches from and the classical
# controllers on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round27 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round27 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round27 stage=evaluate
# Why this round: round 26's probe_curve_uncapped meets the force TV target in all five seeds (3310-3428 N), keeps
# the rung's compound share and recovery, and misses the largest-step target in two (111 and 113 N against 99 N).
# Those steps lie on a monotone ramp where the command leaves full drive (t ~ 16 s, x ~ 2.1 m, ~1.1 kN/s), read
# from the probe's nominal trajectories after its rule's outcome was committed. CAPS's term, |step| (round 24),
# sums to the ramp's drop however steep the ramp is, so it cannot prefer a gentler one; the squared step (the
# action-rate penalty of legged-robot RL) can, and leaves small steps nearly free. The two probes add it to
# probe_curve_uncapped at two weights a decade apart, fixed before training: 1.0 and 10.0 (per squared action
# unit, F_max / 2 = 900 N: a 111 N step, 0.123 units, gets a gradient of 2 x w x 0.123 = 0.25 w, against CAPS's
# uniform 1.0 at round 24's weight 1.0, which took seed 0's onset step from 131 to 70 N but lost 5 points of the
# compound draws; a 10 N step gets 0.022 w).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round27
robustness:                 # held out: the twenty-seventh round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round27.episodes}
  seed: ${heldout_round27.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-26
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the two probes below were trained): round 24's. Each probe is screened on
# seeds 0 and 1 against round 23's rung curve_exit_saute_lagrangian seeds 0 and 1 on the same validation draws
# (nominal 1.118 and 1.094 x the bound, mean 1.106; docked inside the envelope, pooled: x0 and v0 100%, compound
# 83.25%, tied 100%). A probe "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over), evaluated to 200 s as every run;
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N;
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is no more than 0.02 x the bound above 1.106.
# If both are used, the one with the higher pooled validation compound share is the candidate rung (a tie: the
# smaller weight). The candidate's seeds 2-4 are trained before any held-out draw of this round is seen; a probe
# that is not used is evaluated on the held-out draws once, on its two seeds, after the validation rows and this
# rule's outcome are committed. probe_curve_uncapped (round 26, seeds 0 and 1) is evaluated beside them.
# The probes by the rule (round27/validation.csv, seeds 0 and 1, 2026-12-25), against curve_exit_saute_lagrangian
# seeds 0 and 1. probe_uncapped_rate_10: **used**. Both seeds dock on the nominal plant inside the envelope (0% of
# the steps above it) at 1.110 and 1.126 x (mean 1.118, +0.012: within 0.02), x0, v0 and tied 100%, compound 81.0%
# and 86.0% (pooled 83.5%, +0.25), and both meet force quality: TV 3309 and 3467 N, largest step 74 and 66 N.
# probe_uncapped_rate_1: not used; seed 0's largest step is 132 N (seed 1: 91 N; TV 3355 and 3371 N), at 1.108 and
# 1.095 x, compound 80.5% and 84.0% (pooled 82.25%, -1.0). Training: 2089-2100 s each, four at a time beside round
# 26's held-out evaluation. As the rule says, probe_uncapped_rate_10 is the candidate rung, curve_uncapped_rate_10
# below: its seeds 0 and 1 are the probe's runs, copied (the same resolved config but for run_dir), its seeds 2-4
# trained, all before any held-out draw of this round is seen.
# The candidate's five seeds on the validation draws (round27/validation.csv, 2026-12-25), before any held-out draw:
# every seed docks on the nominal plant inside the envelope (0% of the steps above it) at 1.110, 1.126, 1.123, 1.093,
# 1.090 x the bound (mean 1.108, median 1.111; the rung's 1.110 and 1.109; experiment=safe_docking's 1.149 and 1.127),
# x0, v0 and tied 100%, compound 81.0-86.0% (pooled 82.4%; the rung's 81.5%, safe_docking's 74.7%), and meets force
# quality in every seed: TV 3309-3467 N, largest step 30-74 N (safe_docking's 3228-3431 N, 55-74 N). It keeps more of
# the compound draws than experiment=safe_docking at a mean nominal recovery no slower, so, as round 26's rule set
# for its probe, it is offered as a named experiment of its own, experiment=safe_docking_curve
# (conf/experiment/safe_docking_curve.yaml with conf/algo/safe_docking_curve.yaml: the same resolved config but for
# algo.name, its output folder, so that algo=<other> composes beside it; experiment=safe_docking and its committed
# policies unchanged), its five policies committed (stage=export). Training: 1016-1020 s each, three at a time.
# stage=export: the committed policies behind the round's headline numbers (policies/index.md; .pt only)
export:
  curve_uncapped_rate_10: safe_curve
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
  - name: curve_exit_saute_lagrangian
    change: "round 23's rung: safe_docking with Sauté's per-episode safety budget on its PPO-Lagrangian and the measured plant's braking curve as an input (the exit speed held inside the success box, capped by the envelope); the runs of conf/ladder_safe_round23.yaml"
    base: safe_docking
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit]
  - name: curve_uncapped_rate_10
    change: "round 23's rung with the braking-curve input not capped inside the success box (algo.braking_curve_box=exit_uncapped) and the squared step of the deterministic command in the actor's loss, weight 10 (algo.smooth_temporal=10.0, algo.smooth_temporal_power=2): probe_uncapped_rate_10 on 5 seeds"
    base: safe_docking
    overrides: ["algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped, algo.smooth_temporal=10.0,
                algo.smooth_temporal_power=2]
probes:
  - name: probe_curve_uncapped
    change: "round 26's probe: round 23's rung with the braking-curve input's exit speed not capped by the envelope inside the success box (algo.braking_curve_box=exit_uncapped); its runs of conf/ladder_safe_round26.yaml"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped]
  - name: probe_uncapped_rate_1
    change: "probe_curve_uncapped with the squared step of the deterministic command in the actor's loss, weight 1.0 (algo.smooth_temporal=1.0, algo.smooth_temporal_power=2)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped,
                algo.smooth_temporal=1.0, algo.smooth_temporal_power=2]
  - name: probe_uncapped_rate_10
    change: "probe_curve_uncapped with the squared step of the deterministic command in the actor's loss, weight 10.0 (algo.smooth_temporal=10.0, algo.smooth_temporal_power=2)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}", algo.braking_curve=true, algo.braking_curve_box=exit_uncapped,
                algo.smooth_temporal=10.0, algo.smooth_temporal_power=2]
