# experiments/ladder.py --config-name ladder_safe_round9: the safe-docking ladder's ninth round
# (2026-12-22), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round9, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first eight rounds):
#   python experiments/ladder.py --config-name ladder_safe_round9 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round9 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round9 stage=evaluate
# Why this round (from the seventh and eighth, docs/results/safe_docking/round8/validation.csv): the cost
# discounted over the whole episode (cost_gamma 0.999) met the cost limit in training but made the policy
# too cautious; 0.99 and 0.995 sat between, trading recovery time for robustness, and over 5 seeds 0.99 lost
# robustness (compound 50.6% docked inside the envelope against the committed 63.2%). The reason given there,
# read off the update and not measured: the reward's advantages are normalised to unit std, the cost's only
# centred (OmniSafe, safety-starter-agents), so lambda weighs the cost in cost units and its weight against
# the reward grows with the cost's horizon ~1 / (1 - cost_gamma). This round tests that reason with the new
# switch algo.constraint.cost_advantages=standardize (wsr_ppo/algos/ppo.py: A_c divided by its std over the
# batch, as A_r): the whole-episode cost horizon (0.999) without the growth of its weight, from
# experiment=safe_docking as committed (the two changes are one hypothesis), 4200 episodes as every rung.
# The rung: experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round9
robustness:                 # held out: the ninth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round9.episodes}
  seed: ${heldout_round9.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-8
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-22, before the probe below was trained). Round 8 showed that one seed's
# screen is a winner's curse (its seed 0 was 25.4 points above its 5 seeds' pooled rate), so the probe is
# screened on two seeds, 0 and 1, against the committed safe_docking_seed0 and _seed1 on the same
# validation draws: it becomes a rung if both its seeds dock on the nominal plant inside the envelope
# (<= 0.5% of the steps above it, <= 0.5 mm/s over) and, pooled over the two seeds, it docks more compound
# draws inside the envelope than the committed two by more than 2 points while losing no more than 2 points
# on any other of the four scenarios. The rung then trains seeds 2-4 (its seeds 0 and 1 are the probe's
# runs, copied: the same config and code). experiment=safe_docking becomes that rung only if, pooled over
# its 5 seeds on the validation draws, it beats the committed policies on compound by more than 2 points,
# loses no more than 2 points on any other scenario, and all 5 seeds dock on the nominal plant inside the
# envelope. It is called better than the classical controllers only against the load-cell tracker (the same
# information) on the held-out draws, which are evaluated once, after that.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4: rung initial_spread of conf/ladder_safe_round3.yaml), not retrained"
    policies: safe_docking_round3_seed{seed}
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=center, algo.constraint.cost_gamma=null]   # experiment=safe_docking before round 9
  # The probe by the rule (validation.csv, seeds 0 and 1, 2026-12-22), against safe_docking_seed0 and _seed1
  # (nominal 1.053 and 1.055 x the bound; docked inside the envelope: x0 and v0 100%, compound 65.5% and
  # 63.0%, tied 96.0% and 91.5%): probe_standardized_cost_0999 docks nominally inside the envelope (0% of
  # the steps above it) at 1.119 and 1.127 x the bound, x0 and v0 100%, compound 73.5% and 73.5% (docked 100%
  # and 98.0%), tied 99.5% and 99.5%. Pooled over the two seeds: compound 73.5% against 64.25% (+9.25
  # points), tied 99.5% against 93.75%, nothing lost: it becomes the rung standardized_cost_0999 (its seeds 0
  # and 1 are the probe's runs, copied: the same resolved config, checked with Hydra's compose). The cost
  # of it is time: 1.119-1.127 x the bound nominally against 1.053-1.055.
  - name: standardized_cost_0999
    change: "initial_spread (the committed safe_docking) with the cost's advantages standardised as the reward's and discounted over the whole episode (0.999, ~100 s) instead of the reward's 0.98"
    base: safe_docking
    overrides: [algo.constraint.cost_advantages=standardize, algo.constraint.cost_gamma=0.999]
# The rung by the rule (validation.csv, 5 seeds, 2026-12-22, before any held-out draw of this round was
# evaluated): experiment=safe_docking becomes standardized_cost_0999. Pooled over the 200 validation draws per
# scenario, docked inside the envelope, against the committed policies: x0 100% (100%), v0 100% (100%),
# compound 74.7% (63.2%, +11.5 points; seeds 73.5-79.0% against 61.0-65.5%), tied 99.6% (92.0%); all 5 seeds
# dock on the nominal plant inside the envelope (0% of the steps above it), force TV 3228-3431 N (3183-3571),
# at 1.119-1.240 x the bound nominally (1.045-1.078): the robustness it buys is paid in recovery time.
export:                     # stage=export: the committed policies (policies/index.md)
  standardized_cost_0999: safe_docking
probes:
  - name: probe_standardized_cost_0999
    change: "experiment=safe_docking with the cost's advantages standardised as the reward's (algo.constraint.cost_advantages=standardize) and discounted over the whole episode (algo.constraint.cost_gamma=0.999, ~100 s)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=standardize, algo.constraint.cost_gamma=0.999]
