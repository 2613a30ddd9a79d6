# experiments/ladder.py --config-name ladder_safe_round18: the safe-docking ladder's eighteenth round
# (2026-12-24), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round18, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws:
#   python experiments/ladder.py --config-name ladder_safe_round18 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round18 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round18 stage=evaluate
# Why this round: issue 19's last target that a cheaper update could meet is "<= 5 min per run alone".
# experiment=safe_docking's update (10 epochs x 32 minibatches of three networks) is ~75% of its training, and
# with the critics overlapping the next rollout (2026-12-24, bitwise the same run) a run still took 352-404 s
# alone on this day's machine. Measured before this file was written (seed 0, 300 episodes, alone, back to back,
# 2026-12-24 00:40): the committed setting 27 s of training (update 20.7 s), algo.num_minibatches=16 23 s
# (16.5 s: the arithmetic per sample dominates, 0.85x, not enough), algo.update_epochs=5 18 s (11.3 s: 0.67x the
# training time, 0.55x the update's; the wording corrected 2026-12-24 after the round, the numbers unchanged). Probes: half the epochs as they are, and half the epochs with both networks'
# (and the cost critic's) learning rates doubled, so that the Adam steps of an iteration move the weights about
# as far as ten epochs did. The hope, not measured: the same policies in two thirds of the time.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round18
robustness:                 # held out: the eighteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round18.episodes}
  seed: ${heldout_round18.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-17
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-24, before the probes below were trained): round 11's rule with the training time
# as the gain. Each probe is screened on seeds 0 and 1 against the committed safe_docking_seed0 and _seed1 on the
# same validation draws (nominal 1.119 and 1.127 x the bound, mean 1.123; docked inside the envelope, pooled: x0
# and v0 100%, compound 73.5%, tied 99.5%). It qualifies if both its seeds dock on the nominal plant inside the
# envelope (<= 0.5% of the steps above it, <= 0.5 mm/s over), pooled it loses no more than 2 points docked inside
# the envelope on any of the four scenarios, and its mean nominal recovery is no more than 0.02 x the bound above
# theirs; its gain is the run's time, 0.67x by the measurement above (both probes run the same number of
# minibatch steps). If both qualify, the one with the larger pooled compound share goes on. The one that qualifies
# becomes a rung whose seeds 2-4 are trained before anything else is decided, and experiment=safe_docking becomes
# that rung only if, over its 5 seeds on the validation draws, it meets the same rule against the committed
# policies (mean nominal recovery 1.149; pooled x0 and v0 100%, compound 74.7%, tied 99.6%) and its seed 0 trains
# in at most 300 s alone; the held-out draws are evaluated once, after that choice. If none qualifies, the
# held-out draws are evaluated once, after this is committed.
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_seed0-4: rung standardized_cost_0999 of conf/ladder_safe_round9.yaml), not retrained"
    policies: safe_docking_seed{seed}
    overrides: [experiment=safe_docking]
probes:
  - name: probe_epochs5
    change: "experiment=safe_docking with 5 update epochs instead of 10 (algo.update_epochs=5): half the minibatch steps per iteration"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.update_epochs=5]
  - name: probe_epochs5_lr2x
    change: "experiment=safe_docking with 5 update epochs and the actor's, critic's and cost critic's learning rates doubled (6e-4, 2e-3, 2e-3)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo.update_epochs=5, algo.actor_lr=6.0e-4, algo.critic_lr=2.0e-3, algo.constraint.cost_critic_lr=2.0e-3]
# The probes by the rule (validation.csv, seeds 0 and 1, 2026-12-24), against safe_docking_seed0 and _seed1 (the
# same rows as rounds 9-17): neither qualifies. Both dock on the nominal plant inside the envelope (0% of the steps
# above it). probe_epochs5: nominal 1.271 and 1.180 x the bound (mean 1.225, +0.102: more than the 0.02 allowed),
# x0 100% and 90% (pooled 95%, -5 points), compound 72.0% and 71.0% (71.5%, -2.0), tied 100% and 99.5% (+0.25);
# force TV 3080 and 3179 N, largest step 110 and 82 N. probe_epochs5_lr2x: nominal 1.157 and 1.150 (mean 1.153,
# +0.030: more than the 0.02 allowed), compound 76.0% and 75.5% (75.75%, +2.25: a gain by the 2 points), x0 and v0
# 100%, tied 99.5% and 99.0% (99.25%, -0.25); force TV 3190 and 3243 N, largest step 53 and 75 N. Training, four at a
# time on the 2 cores: 849-854 s each. No rung is added and experiment=safe_docking stays as committed; the
# held-out draws are evaluated once, after this is committed.
