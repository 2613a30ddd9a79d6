# experiments/ladder.py --config-name ladder_safe_round28: the safe-docking ladder's twenty-eighth round
# (2026-12-25), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round28, committed alone in
# 85e734d before this round's switch, config or runs), beside the rungs it branches from and the classical
# controllers on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round28 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round28 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round28 stage=evaluate
# Why this round: two of experiment=safe_docking_curve's unmet targets (round 27).
#  - The 5-minute run: 360 s of training alone. Measured before this config (2026-12-25, 600-episode runs of seed 2,
#    TensorBoard's time/ tags): the update takes 2.4 s an iteration with the squared-step term against 1.2 s without
#    it, its rollout 0.4 s; the term's pass runs the mean network over the states and the states they reached, twice
#    the rows. algo.smooth_temporal_neighbours=frozen (wsr_ppo/algos/smoothness.py) holds each state's mean against
#    its two neighbours' means frozen at the update's start: at the start an epoch sums the live form's gradient
#    (tests/test_smoothness.py, by hand), over the minibatch's rows alone (600-episode runs: 42-43 s of training,
#    against 33-48 s without the term and 58 s with the live form).
#  - The recovery, 1.090-1.126 x the bound. Read from the committed policy's nominal trajectory (seed 0, 2026-12-25,
#    before this config; no validation or held-out draw): it cruises at 0.045 m/s under the 0.05 m/s envelope and
#    brakes 12-15% under the time-optimal speed at each x. The stochastic policy it is trained as ends at sigma 0.29
#    (action units, ~260 N a step; seed 4's last iteration), and under a budget of 1 cost unit (1 mm/s of excess,
#    summed over the steps) a random walk of the speed that noise drives (~0.7 mm/s over the ~10 s the policy takes
#    to correct it, a rough estimate) costs more than the budget wherever the mean rides the envelope. The second
#    probe starts sigma at 0.37 instead of 1 (algo.log_std_init=-1.0): less noise to keep a margin against.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round28
robustness:                 # held out: the twenty-eighth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round28.episodes}
  seed: ${heldout_round28.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-27
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The rule (written 2026-12-25, before the two probes below were trained): round 27's, against
# experiment=safe_docking_curve's seeds 0 and 1 (the committed policies/safe_curve_seed0-1) on the same validation
# draws (nominal 1.110 and 1.126 x the bound, mean 1.118; docked inside the envelope, pooled: x0, v0 and tied 100%,
# compound 83.5%). A probe "is used" if
#   - both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
#     over), evaluated to 200 s as every run;
#   - both meet issue 19's force-quality target: force TV <= 3528 N and largest step <= 99 N;
#   - pooled, it loses no more than 2 points docked inside the envelope on any of the four scenarios;
#   - its mean nominal recovery is no more than 0.02 x the bound above 1.118.
# If probe_frozen is used, it is the candidate rung, frozen_rate_10; if probe_frozen_std is used as well and its
# mean nominal recovery is at least 0.01 x the bound below probe_frozen's, probe_frozen_std is the candidate
# instead (the recovery is the target it aims at). The candidate's seeds 2-4 are trained before any held-out draw of
# this round is seen, and one of its seeds is trained alone on the 2 cores for the 5-minute target. A candidate
# whose five seeds keep, on the validation draws, every target experiment=safe_docking_curve meets (docked inside
# the envelope 5/5, force quality, x0/v0 >= 99%, tied >= 98%) with a pooled compound share no more than 2 points
# below its five seeds' (82.4%) becomes experiment=safe_docking_curve (its policies committed in place of round 27's,
# which stay as policies/safe_curve_round27_seed0-4). A probe that is not used is evaluated on the held-out draws
# once, on its two seeds, after the validation rows and this rule's outcome are committed.
# The probes by the rule (round28/validation.csv, seeds 0 and 1, 2026-12-25), against safe_docking_curve's seeds 0 and
# 1 (re-evaluated here: 1.110 and 1.126 x, compound 81.0% and 86.0%, as in round 27). Neither is used.
# probe_frozen: 1.641 and 1.673 x the bound, both above the envelope on 0.55% and 0.50% of the steps (4.8 and 4.2 mm/s
# over), x0 and v0 0% inside the envelope, compound 23.5% and 17.5%. probe_frozen_std: 1.526 and 1.652 x, seed 1 above
# the envelope (0.45% of the steps, 2.7 mm/s over), compound 30.5% and 24.5%. Why (read from the runs' iterations.csv
# after the outcome): the frozen form is not the live one away from the update's start. The live term is blind to a
# shift of the mean shared by a pair's two states; the frozen one charges it, w x 2 x 2 c per state for a shift c
# (~2 for c = 0.05 at w = 10, beside a surrogate gradient of order 1), so it anchors the mean to the rollout policy's:
# approx_kl a median 0.0003-0.0004 an iteration (iterations 10-139; the live form's runs, seeds 0 and 1, 0.004) and
# training success 0-0.3% over the last 10 iterations (the live form's 86-91%). Training: 1302-1317 s each, four at a time (round 23's rung without the term 1188-1219 s).
#
# The second pair (written 2026-12-25 after the first pair's validation rows and outcome above, before it was trained;
# no held-out draw of this round seen): the noise hypothesis on the committed, live form. probe_std and probe_std_15
# start experiment=safe_docking_curve's exploration noise at sigma 0.37 and 0.22 (algo.log_std_init -1.0 and -1.5)
# instead of 1. The same rule against safe_docking_curve's seeds 0 and 1; if both are used, the one with the lower
# mean nominal recovery is the candidate rung (a tie: the larger sigma). The candidate's seeds 2-4 are trained before
# any held-out draw of this round is seen; it becomes experiment=safe_docking_curve only if its five seeds on the
# validation draws keep every target experiment=safe_docking_curve meets (docked inside the envelope 5/5, force
# quality, x0/v0 >= 99%, tied >= 98%), lose no more than 2 points pooled on compound against its five seeds (82.4%),
# and their mean nominal recovery is at least 0.01 x the bound below theirs (1.108). Every probe not used is
# evaluated on the held-out draws once, on its two seeds, after the validation rows and the outcome are committed.
# The second pair by the rule (round28/validation.csv, 2026-12-25): neither is used, and the noise hypothesis is
# refuted: less noise made the policies slower, not faster. probe_std: 1.126 and 1.144 x (mean 1.135, +0.017: within
# 0.02), 0% above the envelope, x0, v0 and tied 100%, compound 80.5% and 82.0% (pooled 81.25%, -2.25: more than 2),
# seed 1's force TV 3634 N (over 3528 N; steps 59 and 38 N); its sigma ends at 0.157 and 0.174 (safe_docking_curve's
# 0.25-0.29). probe_std_15: 1.198 and 1.244 x (mean 1.221, +0.103), 0% above, x0, v0 and tied 100%, compound 86.0% and
# 83.0% (pooled 84.5%, +1.0), TV 3418 and 3277 N, steps 28 and 33 N, sigma 0.153 and 0.160 at the end. Training:
# 1416-1425 s each, four at a time. No candidate: the round's four probes go to the held-out draws once.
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
  - name: probe_frozen
    change: "experiment=safe_docking_curve with the squared-step term's neighbours' means frozen at the update's start (algo.smooth_temporal_neighbours=frozen): the mean network over the minibatch's rows alone"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, algo.smooth_temporal_neighbours=frozen]
  - name: probe_frozen_std
    change: "probe_frozen with the exploration noise started at sigma 0.37 instead of 1 (algo.log_std_init=-1.0)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, algo.smooth_temporal_neighbours=frozen, algo.log_std_init=-1.0]
  - name: probe_std
    change: "experiment=safe_docking_curve with the exploration noise started at sigma 0.37 instead of 1 (algo.log_std_init=-1.0)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, algo.log_std_init=-1.0]
  - name: probe_std_15
    change: "experiment=safe_docking_curve with the exploration noise started at sigma 0.22 instead of 1 (algo.log_std_init=-1.5)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking_curve, algo.log_std_init=-1.5]
