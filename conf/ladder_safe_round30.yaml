# experiments/ladder.py --config-name ladder_safe_round30: the safe-docking ladder's thirtieth round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round30, committed alone in
# c233f99 before this round's config or runs), beside the rungs it branches from and the classical controllers on
# the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round30 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round30 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round30 stage=evaluate
# Why this round: rounds 28 and 29 ruled out the exploration noise and the per-episode budget as what keeps
# experiment=safe_docking_curve at 1.090-1.126 x the bound. Read on safe_curve_seed0's nominal trajectory (the
# validation plant, no draw): the envelope is not what binds in the cruise. The policy peaks at 0.046 m/s, 3.6 mm/s
# under the 0.05 m/s envelope; its closest approach (1.9 mm/s under) is in the last 0.1 m, where the envelope falls.
# And it brakes early and on a pull: at x = 1.0-0.3 m it commands 146-168 N, where the time-optimal brake is the
# slack cable (0 N), so it rides 12-15% under the time-optimal speed at every x. That pull is braking authority kept
# in reserve (dropping it brakes harder), about 10% of the 1450 N thrust, the spread of the compound plants it trains
# on (+-10% on thrust, drag, mass and the rest). Round 28's list left two hypotheses; this round measures both:
#   - the training plants' spread holds the reserve: probe_spread_half trains on every compound constant at +-5%
#     (half the spread; evaluation draws its own +-10%, as for every policy);
#   - the reward pays too little for time: the k1 stop-point penalty (5 per metre of x_s, per step) is what pays for
#     being on the braking curve now (docking itself lies ~800 steps ahead, beyond gamma = 0.98's ~50). probe_k1_10
#     and probe_k1_20 double and quadruple it (the potential's k3 and the overshoot's 20 per metre unchanged).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round30
robustness:                 # held out: the thirtieth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round30.episodes}
  seed: ${heldout_round30.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-29
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the probes below were trained): round 29's, against experiment=safe_docking_curve's
# seeds 0 and 1 on the same validation draws (1.110 and 1.126 x, mean 1.118; docked inside the envelope, pooled: x0,
# v0 and tied 100%, compound 83.5%). A probe "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over), evaluated to 200 s as every run;
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N;
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is at least 0.01 x the bound below 1.118.
# If more than one is used, the one with the lowest mean nominal recovery is the candidate rung; its seeds 2-4 are
# trained before any held-out draw of this round is seen, and it becomes experiment=safe_docking_curve only if its five
# seeds on the validation draws keep every target experiment=safe_docking_curve meets (docked inside the envelope 5/5,
# force quality, x0/v0 >= 99%, tied >= 98%), lose no more than 2 points pooled on compound against its five seeds
# (82.4%), and their mean nominal recovery is at least 0.01 x the bound below theirs (1.108). Whatever is not taken is
# evaluated on the held-out draws once, on its two seeds, after the validation rows and this rule's outcome are
# committed.
# What each probe says, whether used or not (read on the validation rows and the nominal trajectories of seeds 0 and 1):
#   - the spread holds the reserve if probe_spread_half's mean nominal recovery is at least 0.01 x below 1.118 and
#     its mean commanded force at x = 1.0-0.3 m is lower than safe_docking_curve's (the same script for both);
#   - the reward's weight on time holds it if a k1 probe's mean nominal recovery is at least 0.01 x below 1.118.
# The probes by the rule (round30/validation.csv, seeds 0 and 1, 2026-12-25), against safe_docking_curve's seeds 0 and 1:
# **none is used**. All six runs dock on the nominal plant inside the envelope (0% of the steps above it).
#   - probe_spread_half: 1.121 and 1.173 x the bound (mean 1.147, 0.029 *above* 1.118), seed 1's force TV 5832 N (over
#     3528); x0, v0 and tied 100%, compound 85.0% pooled (+1.5).
#   - probe_k1_10: 1.085 and 1.096 x (mean 1.091, 0.027 below), force TV 3477 and 3450 N, largest step 82 and 97 N,
#     x0, v0 and tied 100%, but compound 77.5% and 80.0% (pooled 78.75%, -4.75): more than 2 points lost.
#   - probe_k1_20: 1.126 and 1.072 x (mean 1.099, 0.019 below), compound 89.5% and 74.0% (pooled 81.75%, -1.75), tied
#     100% and 96.0% (98.0%, -2.0), but seed 1's force TV 3600 N (over 3528).
# What each says (the rule's reading above): the spread does **not** hold the reserve (half the spread is slower, not
# faster: mean 1.147); the reward's weight on time does, in part: both k1 probes are faster than 1.118 by more than
# 0.01 (0.027 and 0.019), and bought it with compound draws (k1_10) or force quality (k1_20's seed 1). The mean command
# over 0.3 <= x <= 1.0 m before the box on the nominal 200 s episode (seed 0's in round30/trajectories.csv; seed 1's by the
# same mean over its own episode), safe_docking_curve seeds 0 and 1: 152, 153 N;
# probe_spread_half 144, 119 N; probe_k1_10 111, 119 N; probe_k1_20 169, 79 N (its 1.072 x seed). Training: 2681-2712 s
# each, six at a time. As the rule says, all three are evaluated on the held-out draws once, on their two seeds;
# experiment=safe_docking_curve stays as committed.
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
  - name: probe_spread_half
    change: "experiment=safe_docking_curve trained on the compound plants at +-5% on every constant (half the spread; env.scenario.perturb); evaluated on the +-10% draws as every policy"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, "env.scenario.perturb={friction.mu_s:0.05,friction.mu_c:0.05,friction.v_s:0.05,friction.wrap_angle:0.05,hydro.drag_coeff:0.05,hydro.thrust:0.05,uuv.mass:0.05,drive.K_q:0.05,drive.K_c:0.05,drive.D_m:0.05,drive.V_t:0.05,drive.beta_e:0.05,drive.tau_v:0.05}"]
  - name: probe_k1_10
    change: "experiment=safe_docking_curve with the k1 stop-point penalty doubled: 10 per metre of x_s per step (env.reward.k1=10.0)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, env.reward.k1=10.0]
  - name: probe_k1_20
    change: "experiment=safe_docking_curve with the k1 stop-point penalty quadrupled: 20 per metre of x_s per step (env.reward.k1=20.0)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, env.reward.k1=20.0]
