# experiments/ladder.py --config-name ladder_safe_round17: the safe-docking ladder's seventeenth round
# (2026-12-23), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round17, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first sixteen rounds):
#   python experiments/ladder.py --config-name ladder_safe_round17 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round17 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round17 stage=evaluate
# Why this round: issue 19 named four constrained-RL candidates; three were measured (PPO-Lagrangian, the PID
# Lagrangian, the capped stop point), Sauté RL was not. PPO-Lagrangian constrains the *mean* episode cost over the
# training plants, and its multiplier weighs the cost's advantage on every step of every episode; issue 19's
# robustness target counts the plants docked inside the envelope one by one. Sauté RL (algo.saute,
# wsr_ppo/algos/saute.py, new, off by default) constrains each episode: the policy reads the share of its budget
# left, and an episode that spends it is paid -12.5 per step for the rest. Probes: Sauté alone (plain PPO, no cost
# critic, no multiplier: algo=safe_docking_saute), and Sauté on top of experiment=safe_docking's PPO-Lagrangian
# (algo.saute set, the rest as committed). Budget 1 cost unit per episode (the committed cost limit), unsafe reward
# -12.5, chosen before training, not measured; experiment=safe_docking's plants, starts and 4200 episodes.
# The hope, not measured: more of the compound plants docked inside the envelope, each episode held to its budget,
# with no nominal time lost.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round17
robustness:                 # held out: the seventeenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round17.episodes}
  seed: ${heldout_round17.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-16
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-23, before the probes below were trained): round 11's rule, as in rounds 11-16. Each
# probe is screened on seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the same validation draws
# (nominal 1.119 and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0 and v0 100%, compound
# 73.5%, tied 99.5%). It qualifies if both its seeds dock on the nominal plant inside the envelope (<= 0.5% of the
# steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside the envelope on any of the
# four scenarios, its mean nominal recovery is no more than 0.02 x the bound above theirs, and it gains on one of
# the two: its mean nominal recovery below theirs by more than 0.02 x the bound, or its pooled compound share above
# theirs by more than 2 points. If both qualify, the one with the larger pooled compound share goes on. The one that
# qualifies becomes a rung whose seeds 2-4 are trained before anything else is decided, and experiment=safe_docking
# becomes that rung only if, over its 5 seeds on the validation draws, it meets the same rule against the committed
# policies (mean nominal recovery 1.149; pooled x0 and v0 100%, compound 74.7%, tied 99.6%); the held-out draws are
# evaluated once, after that choice. If none qualifies, the held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
probes:
  - name: probe_saute
    change: "Sauté RL in place of PPO-Lagrangian: plain PPO (experiment=docking's algorithm) with the safety budget's share left in the observation and -12.5 per step once it is spent (algo=safe_docking_saute: budget 1 cost unit per episode)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_saute]
  - name: probe_saute_lagrangian
    change: "experiment=safe_docking as committed (PPO-Lagrangian, round 9's standardised cost advantages) with Sauté's safety budget added (algo.saute: budget 1 cost unit per episode, -12.5 per step once it is spent)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}"]
