# experiments/ladder.py --config-name ladder_safe_round6: the safe-docking ladder's sixth round
# (2026-12-17), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round6, committed
# alone before anything here was trained), beside the rung it branches from and the classical
# controllers on the same draws (make ladder-safe runs it after the first five rounds):
#   python experiments/ladder.py --config-name ladder_safe_round6 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round6 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round6 stage=evaluate
# Why this round (from the fifth, docs/results/safe_docking/round5/ladder.md): the load cell's drift
# estimate alone (algo.history_pull, history_response false) held the tied-thrust plants (99.5% of the
# validation draws inside the envelope, against 93.0%) but not the compound ones (60-62% against 64.5%),
# with the policy's std still 0.76-0.82 at the end. Two causes, measured in round 5's files:
# - the input is small: the compound plants' drift H(0)/m spreads by 0.25 mm/s^2 (std), a quarter of the
#   input's 1 mm/s^2 unit, beside x / x_max and v / v_max of order 1; Adam moves a first-layer weight by
#   ~lr per step whatever the input's size, so a small input's effect is learned ~4x slower. The probes
#   here read it in units of 0.25 mm/s^2 (algo.history_pull_scale=2.5e-4): order 1, as the others;
# - the constraint is not met in training: the last iterations' mean episode cost is 14-27 (initial_spread)
#   and 19-20 (the drift probes) against the limit of 1, lambda still rising (1.4-1.8) when the run ends
#   (round5/learning_curves.csv): Adam's second moment, filled by the untrained policy's ~500, damps its
#   later steps. The second probe starts lambda at 1.5 (algo.constraint.lambda_init), where the runs end.
# The rung: experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4, round 3's
# initial_spread), evaluated from the committed policies, not retrained (`policies:`).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round6
robustness:                 # held out: the sixth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round6.episodes}
  seed: ${heldout_round6.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-5
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-17, before any probe below was trained; round 5's rule, against the
# committed policy): a probe becomes a rung if its seed-0 policy docks on the nominal plant inside the
# envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over) and, on the validation draws, docks more
# compound draws inside the envelope than safe_docking_seed0 by more than 2 points while losing no more
# than 2 points on any other of the four scenarios; of two such probes, the higher compound share (ties
# within 2 points: the lower nominal recovery / bound). The rung then trains seeds 1-4 (its seed 0 is the
# probe's run, copied: the same config and code). experiment=safe_docking becomes that rung only if,
# pooled over its 5 seeds on the validation draws, it beats the committed policies on compound by more
# than 2 points, loses no more than 2 points on any other scenario, and all 5 seeds dock on the nominal
# plant inside the envelope; and a classical controller given the same load cell is then measured before
# the learned one is called better than the classical ones. The held-out draws are evaluated once, after that.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4: rung initial_spread of conf/ladder_safe_round3.yaml), not retrained"
    policies: safe_docking_round3_seed{seed}
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=center, algo.constraint.cost_gamma=null]   # experiment=safe_docking before round 9
probes:
  - name: probe_drift_scaled_40
    change: "initial_spread reading the load cell's drift estimate alone over the last 40 steps (4 s), in units of 0.25 mm/s^2 (algo.history=40, algo.history_pull=true, algo.history_response=false, algo.history_pull_scale=2.5e-4)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4]
  - name: probe_drift_scaled_40_lambda
    change: "probe_drift_scaled_40 with the Lagrange multiplier starting at 1.5 (algo.constraint.lambda_init=1.5), where round 5's runs ended"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.lambda_init=1.5]
# The first pair by the rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung. Against
# safe_docking_seed0 (nominal 1.053 x the bound; compound 65.5%, tied 96.0%, x0 and v0 100%: round 3's
# numbers for the same policy, reproduced here), probe_drift_scaled_40 docks nominally inside the envelope
# (3.5 mm/s below it at worst) at 1.105 x the bound and keeps it on 100% of the x0, v0 and tied-thrust
# draws, but on 66.0% of the compound draws (+0.5 points, the rule asks for more than 2). Its policy std
# ended at 0.64 (round 5's unscaled drift_40: 0.82). probe_drift_scaled_40_lambda does not dock on the
# nominal plant (too slow: 21.5% compound, 13.5% tied, 0% x0 and v0). The second pair (written before
# either was trained, judged by the same rule): the drift estimate read the way the policy already
# reads the plant, through its stop point. algo.features=stop_point_drift replaces the nominal stop
# point x_s (the feature that made the docking variant dock, conf/ladder.yaml) by the stop point of the
# plant the load cell measures: the coast's net force at rest A = m drift - B s + c s^2 instead of the
# nominal b = 100 N (wsr_ppo/algos/features.py; the drag's shape stays nominal, the mass too). A
# plant with less outward push coasts further: bias 50 N instead of 100 moves x_s 23 cm from 0.05 m/s
# (tests/test_stop_point_drift.py). The same 4 s window, and a 1 s one (the estimate is noisier under
# tension, where the mass's +-10% enters, but later data count sooner).
  - name: probe_stop_drift_40
    change: "probe_drift_scaled_40 with the stop point of the measured plant instead of the nominal one (algo.features=stop_point_drift)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.features=stop_point_drift]
  - name: probe_stop_drift_10
    change: "probe_stop_drift_40 with a 1 s window (algo.history=10)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=10, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.features=stop_point_drift]
# The second pair by the same rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung, so the
# round adds no rung and experiment=safe_docking stays as committed. Both dock on the nominal plant inside
# the envelope (>= 1.1 mm/s below it) and keep it on 100% of the x0 and v0 draws; probe_stop_drift_40 on
# 49.0% of the compound draws (100% tied) at 1.214 x the bound, probe_stop_drift_10 on 60.5% (91.0% tied)
# at 1.083, against safe_docking_seed0's 65.5% (96.0%) at 1.052. The measured plant's stop point does not
# carry the policy past the (x, v) frontier in 4200 episodes either.
