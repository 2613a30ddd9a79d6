# experiments/ladder.py --config-name ladder_safe_round31: the safe-docking ladder's thirty-first round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round31, committed alone in
# 1149f5b before this round's config or runs), beside the rungs it branches from and the classical controllers on
# the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round31 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round31 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round31 stage=evaluate
# Why this round: round 30's probe_k1_10 (the k1 stop-point penalty doubled) flew the nominal plant at 1.085 and
# 1.096 x the bound, 0.027 x faster than experiment=safe_docking_curve's seeds 0 and 1, inside the envelope and the
# force-quality target, but it lost 4.75 points of the compound validation draws (conf/ladder_safe_round30.yaml).
# Doubling k1 changed two things. It doubled the reward's weight on being on the braking curve now. And it made an
# overshoot relatively cheaper: the stop point x_s past the dock costs k1 + k_overshoot per metre (5 + 20 = 25,
# 5x the 5 short of it, as committed); at k1 = 10 it costs 30, 3x the 10 short of it. The compound plants it lost
# are where an overshoot is what a fast flight risks. The probe doubles the whole stop-point term, keeping its
# asymmetry: k1 = 10 and k_overshoot = 40 (50 past the dock, 5x the 10 short). Four seeds, not two: round 30's
# pairs spread by up to 0.054 x the bound within a probe, so the rule pools more of them.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round31
robustness:                 # held out: the thirty-first round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round31.episodes}
  seed: ${heldout_round31.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-30
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the probe below was trained): round 30's, against experiment=safe_docking_curve's
# seeds 0-3 on the same validation draws (1.110, 1.126, 1.123, 1.093 x, mean 1.113; docked inside the envelope, pooled:
# x0, v0 and tied 100%, compound 83.6%). The probe "is used" if
#   - all four seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over),
#     evaluated to 200 s as every run;
#   - all four meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N;
#   - pooled over the four, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is at least 0.01 x the bound below 1.113.
# If used, it is the candidate rung stop_term_x2: its seed 4 is trained before any held-out draw of this round is
# seen, and it becomes experiment=safe_docking_curve only if its five seeds on the validation draws keep every target
# experiment=safe_docking_curve meets (docked inside the envelope 5/5, force quality, x0/v0 >= 99%, tied >= 98%), lose
# no more than 2 points pooled on compound against its five seeds (82.4%), and their mean nominal recovery is at least
# 0.01 x the bound below theirs (1.108). If not used, it is evaluated on the held-out draws once, on its four seeds,
# after the validation rows and this rule's outcome are committed.
# What it says, used or not: the asymmetry explains probe_k1_10's compound loss if the probe loses no more than 2
# points pooled on compound while it is at least 0.01 x faster.
# The probe by the rule (round31/validation.csv, seeds 0-3, 2026-12-25), against safe_docking_curve's seeds 0-3:
# **not used**. All four seeds dock on the nominal plant inside the envelope (0% of the steps above it, 1.8-2.8 mm/s
# under it at the closest) at 1.094, 1.099, 1.112, 1.091 x the bound (mean 1.099: 0.014 below 1.113), x0, v0 and tied
# 100%, but compound 77.5-80.5% (pooled 78.75%, -4.9 against 83.6%: more than 2 points lost) and seed 3's force TV
# 3542 N (over 3528; largest steps 52-87 N). Training: 2420-2456 s each, four at a time beside round 30's held-out
# draws. What it says: the asymmetry does not explain probe_k1_10's compound loss; doubled with it kept, the term
# loses the same 4.75-4.9 points for the same gain in time. The mean command at x = 1.0-0.3 m on the nominal plant:
# 120, 126, 142, 113 N (safe_docking_curve's seeds 0 and 1: 152, 153 N). As the rule says, it is evaluated on the
# held-out draws once, on its four seeds; experiment=safe_docking_curve stays as committed.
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
  - name: probe_stop_term_x2
    change: "experiment=safe_docking_curve with the whole stop-point term doubled, its asymmetry kept: k1 = 10 per metre of x_s short of the dock, k1 + k_overshoot = 50 past it (env.reward.k1=10.0, env.reward.k_overshoot=40.0)"
    seeds: [0, 1, 2, 3]
    overrides: [experiment=safe_docking_curve, env.reward.k1=10.0, env.reward.k_overshoot=40.0]
