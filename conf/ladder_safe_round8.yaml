# experiments/ladder.py --config-name ladder_safe_round8: the safe-docking ladder's eighth round
# (2026-12-18), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round8, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first seven rounds):
#   python experiments/ladder.py --config-name ladder_safe_round8 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round8 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round8 stage=evaluate
# Why this round (from the seventh, docs/results/safe_docking/round7/ladder.md): with the cost discounted
# by the reward's 0.98 (a ~5 s horizon) no run of any round met the cost limit in training; with
# algo.constraint.cost_gamma=0.999 (~100 s, the whole episode) both runs met it, but the policies became
# too cautious (from a random actor: nominal 1.722 x the bound, compound 54.0% docked inside the envelope,
# 56.5% docked at all, against the committed 65.5% and 100%). A reason read off the update
# (wsr_ppo/algos/ppo.py), not measured: the reward's advantages are normalised to unit std, the cost's are
# only centred (OmniSafe, safety-starter-agents), so lambda weighs them in cost units, and their spread
# grows with the cost's horizon ~1 / (1 - cost_gamma): 50 steps at 0.98, 1000 at 0.999. The same lambda
# then weighs the cost ~20x harder against the reward at 0.999 than at 0.98. This round measures the
# horizons between: 0.99 (~10 s) and 0.995 (~20 s), from a random actor (round 6's probe_drift_scaled_40,
# round 7's probe_drift_scaled_40_cost_gamma at 0.999), 4200 episodes as every rung.
# The rung: experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round8
robustness:                 # held out: the eighth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round8.episodes}
  seed: ${heldout_round8.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-7
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-18, before any probe below was trained; rounds 6 and 7's rule, against the
# committed policy): a probe becomes a rung if its seed-0 policy docks on the nominal plant inside the
# envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over) and, on the validation draws, docks more
# compound draws inside the envelope than safe_docking_seed0 by more than 2 points while losing no more
# than 2 points on any other of the four scenarios; of two such probes, the higher compound share (ties
# within 2 points: the lower nominal recovery / bound). The rung then trains seeds 1-4 (its seed 0 is the
# probe's run, copied: the same config and code). experiment=safe_docking becomes that rung only if,
# pooled over its 5 seeds on the validation draws, it beats the committed policies on compound by more
# than 2 points, loses no more than 2 points on any other scenario, and all 5 seeds dock on the nominal
# plant inside the envelope. It is called better than the classical controllers only against the
# load-cell tracker (the same information) on the held-out draws, which are evaluated once, after that.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4: rung initial_spread of conf/ladder_safe_round3.yaml), not retrained"
    policies: safe_docking_round3_seed{seed}
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=center, algo.constraint.cost_gamma=null]   # experiment=safe_docking before round 9
  # The first pair by the rule (validation.csv, seed 0, 2026-12-18), against safe_docking_seed0 (nominal
  # 1.053 x the bound; docked inside the envelope: x0 and v0 100%, compound 65.5%, tied 96.0%):
  # probe_drift_scaled_40_cost_gamma_099 docks nominally inside the envelope at 1.323 x the bound, x0 and v0
  # 100%, compound 76.0% (docked 98.5%), tied 100%; probe_drift_scaled_40_cost_gamma_0995 at 1.469: 100%,
  # 100%, 78.0% (docked 82.5%), 100%. Both qualify (+10.5 and +12.5 points on compound, no loss elsewhere);
  # within 2 points of each other, the faster: probe_drift_scaled_40_cost_gamma_099 becomes the rung
  # cost_gamma_099 (its seed 0 is that probe's run, copied: the same resolved config, checked with Hydra's
  # compose). Seed 0 along the cost's discount (round 6's probe_drift_scaled_40 at the reward's 0.98, round
  # 7's at 0.999): compound 66.0% / 76.0% / 78.0% / 54.0% at 0.98 / 0.99 / 0.995 / 0.999, at a nominal
  # recovery of 1.105 / 1.323 / 1.469 / 1.722 x the bound: the safety it buys is paid in time. The rung
  # adds two changes to the committed policies' initial_spread, the load cell's drift input (round 6's
  # probe_drift_scaled_40: compound 66.0% at seed 0 against initial_spread's 65.5%) and the discount.
  - name: cost_gamma_099
    change: "initial_spread (the committed safe_docking) reading the load cell's drift over 40 steps (round 6's probe_drift_scaled_40), the cost discounted by 0.99 (~10 s) instead of the reward's 0.98"
    base: safe_docking
    overrides: [algo.history=40, algo.history_pull=true, algo.history_response=false, algo.history_pull_scale=2.5e-4, algo.constraint.cost_gamma=0.99]
# The rung by the rule (validation.csv, 5 seeds, 2026-12-18, before any held-out draw of this round was
# evaluated): experiment=safe_docking stays as committed. Pooled over the 200 validation draws per scenario,
# docked inside the envelope, cost_gamma_099 against the committed policies: x0 80.0% (100%), v0 80.0%
# (100%), compound 50.6% (63.2%), tied 79.8% (92.0%); seed 1 does not dock on the nominal plant (it stops
# short: x0 and v0 0%, compound 14.5%), and seeds 2-4 keep 70.0%, 52.5% and 40.0% of the compound draws
# against seed 0's 76.0%, at 1.208-1.467 x the bound nominally. Seed 0, the probe, was the lucky draw of
# five: the cost's discount does not reliably buy robustness at this budget.
# The held-out draws (heldout_round8) were not evaluated: no variant was chosen (2026-12-18). They stay
# unseen; stage=evaluate evaluates them.
probes:
  - name: probe_drift_scaled_40_cost_gamma_099
    change: "round 6's probe_drift_scaled_40 (no cloning) with the cost discounted by 0.99 (algo.constraint.cost_gamma=0.99, ~10 s)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.cost_gamma=0.99]
  - name: probe_drift_scaled_40_cost_gamma_0995
    change: "round 6's probe_drift_scaled_40 (no cloning) with the cost discounted by 0.995 (algo.constraint.cost_gamma=0.995, ~20 s)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.cost_gamma=0.995]
