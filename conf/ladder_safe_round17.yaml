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
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-23), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-16): neither qualifies. Both dock on the nominal plant inside the envelope and keep x0 and v0
# at 100%. probe_saute: nominal 1.046 and 1.048 x the bound (mean 1.047, 0.076 faster: a gain; seed 1 above the
# envelope for 0.2% of the steps, 0.07 mm/s over, within the tolerance), but compound 65.0% and 61.5% (pooled 63.25%,
# -10.25 points) and tied 96.5% and 96.0% (96.25%, -3.25): more than the 2 points allowed on both. Force TV 3528 and
# 3731 N, largest step 42 and 184 N. probe_saute_lagrangian: compound 76.0% and 72.0% (74.0%, +0.5), tied 100% and
# 100% (+0.5), but nominal 1.189 and 1.151 (mean 1.170, +0.047: more than the 0.02 allowed) and no gain. Force TV 3238
# and 3235 N, largest step 32 and 62 N. No rung is added and experiment=safe_docking stays as committed; the held-out
# draws are evaluated once, after this is committed.
probes:
  - name: probe_saute
    change: "Sauté RL in place of PPO-Lagrangian: plain PPO (experiment=docking's algorithm) with the safety budget's share left in the observation and -12.5 per step once it is spent (algo=safe_docking_saute: budget 1 cost unit per episode)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_saute]
  - name: probe_saute_lagrangian
    change: "experiment=safe_docking as committed (PPO-Lagrangian, round 9's standardised cost advantages) with Sauté's safety budget added (algo.saute: budget 1 cost unit per episode, -12.5 per step once it is spent)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, "algo.saute={budget:1.0,unsafe_reward:-12.5}"]
