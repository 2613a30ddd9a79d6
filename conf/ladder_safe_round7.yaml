# experiments/ladder.py --config-name ladder_safe_round7: the safe-docking ladder's seventh round
# (2026-12-18), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round7, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first six rounds):
#   python experiments/ladder.py --config-name ladder_safe_round7 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round7 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round7 stage=evaluate
# Why this round (from the sixth, docs/results/safe_docking/round6/ladder.md): a classical controller
# given the load cell (envelope_tracking_load_cell_robust_feasible) keeps 90.6% of round 6's held-out
# compound draws inside the envelope (the ceiling: 91.9%), so the information suffices; no learned
# policy reading the same load cell passed 63.4% in 4200 episodes, with its training cost at 11-20 per
# episode against the limit of 1 and lambda still rising when the runs ended. The search from a
# random actor does not find the robust law within the budget. The probes here start from it instead:
# the actor cloned from that controller (algo=safe_docking_cloned, algo.pretrain: DART behaviour
# cloning, the critics fitted to its returns; wsr_ppo/algos/pretrain.py), then the same PPO-Lagrangian.
# The budget stays 4200 episodes: the teacher's 240 plus 3960 of PPO.
# The rung: experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4), not retrained.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round7
robustness:                 # held out: the seventh round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round7.episodes}
  seed: ${heldout_round7.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-6
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-18, before any probe below was trained; round 6's rule, against the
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
# Its nominal recovery / bound is reported beside it either way (the teacher's is 1.166).
rungs:
  - name: safe_docking
    change: "experiment=safe_docking as committed (policies/safe_docking_round3_seed0-4: rung initial_spread of conf/ladder_safe_round3.yaml), not retrained"
    policies: safe_docking_round3_seed{seed}
    overrides: [experiment=safe_docking, algo.constraint.cost_advantages=center, algo.constraint.cost_gamma=null]   # experiment=safe_docking before round 9
probes:
  # The first pair: the exploration noise the cloned actor starts with. sigma = 1 (log_std_init 0, as
  # every rung so far) is +-900 N of noise on each step's command: the stochastic policy of the first
  # iterations leaves the teacher's envelope, lambda rises from its cost, and PPO may drift from the
  # clone before it improves on it; sigma = 0.22 (log_std_init -1.5; from a random actor, round 1's
  # probe_lagrangian_limit25_std022 kept 26% of the compound draws) keeps the first iterations near the teacher. The DART noise of the teacher's
  # rollouts is the same sigma (algo.pretrain.noise null).
  - name: probe_cloned_40
    change: "drift_scaled_40 (round 6) started from the load-cell tracker, cloned (algo=safe_docking_cloned: 240 teacher episodes, then 3960 of PPO-Lagrangian)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=3960, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4]
  - name: probe_cloned_40_std022
    change: "probe_cloned_40 with sigma 0.22 at the start (algo.log_std_init=-1.5) and in the teacher's rollouts"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=3960, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.log_std_init=-1.5]
# The first pair by the rule (validation.csv, seed 0, 2026-12-18): neither becomes a rung. Against
# safe_docking_seed0 (nominal 1.053 x the bound; compound 65.5%, tied 96.0%, x0 and v0 100%),
# probe_cloned_40 docks nominally inside the envelope at 1.089 x the bound, keeps it on 100% of the x0 and
# v0 draws, 63.0% of the compound ones (-2.5 points) and 89.5% of the tied ones; probe_cloned_40_std022
# at 1.077: 56.0% and 88.0% (compound docked 69.5%). PPO undid the clone: the development check's clone
# kept ~78% of its compound draws (the teacher 87%). In training, the batches' mean episode cost rose
# from the clone's (0-5 at sigma 0.22; 60-115 at sigma 1, its noise alone) to 15-20 and stayed there
# while lambda climbed at Adam's ~0.035 an iteration to 3.1 (sigma 1) and 4.3 (sigma 0.22) at the end: the
# reward's pull toward speed moved the policy off the teacher's margin faster than the multiplier answered.
# The second pair (written before either was trained, judged by the same rule), from probe_cloned_40 (the
# better of the two): the multiplier made to answer. The PID Lagrangian (Stooke et al. 2020; the gains of
# conf/algo/safe_docking.yaml) wound up to ~70 from a random actor's cost of ~500 in round 1 and never
# docked; from the clone, whose cost is that of its noise, its proportional term answers a rise within an
# iteration. And the plain Lagrangian started at lambda 3, where probe_cloned_40 ended. A third, cheap run
# measures what PPO starts from: the clone after a single PPO iteration (270 of the 4200 episodes).
  - name: probe_cloned_40_pid
    change: "probe_cloned_40 with the PID Lagrangian (algo.constraint.method=pid_lagrangian; kp 0.1, ki 0.01, kd 0.01)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=3960, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.method=pid_lagrangian]
  - name: probe_cloned_40_lambda3
    change: "probe_cloned_40 with the Lagrange multiplier starting at 3 (algo.constraint.lambda_init=3.0), where probe_cloned_40 ended"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=3960, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.lambda_init=3.0]
  - name: probe_cloned_40_first_iteration
    change: "probe_cloned_40 stopped after one PPO iteration (total_episodes=30): the clone PPO starts from"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=30, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4]
# The second pair by the rule (validation.csv, seed 0, 2026-12-18): none becomes a rung. probe_cloned_40_pid
# docks nominally inside the envelope at 1.210 x the bound: compound 59.5% (docked 74.5%), tied 100%;
# probe_cloned_40_lambda3 at 1.097: 55.0% and 77.5%; the clone after one PPO iteration
# (probe_cloned_40_first_iteration, sigma 1 in its teacher's rollouts) at 1.142: 58.5% (docked 81.5%) and
# 97.0%. So the sigma-1 clone is itself short of the teacher (the development check's sigma-0.22 clone kept
# ~78% of its 60 draws): a plant it does not bring to rest inside the box (|x| < 0.1 m) is not docked.
# And in training no multiplier brought the batches' mean episode cost down: with lambda at 25 (PID) it
# stayed at 14-27, as at 3-6 (Adam). The third pair (written before it was trained, judged by the same
# rule): the cost's discount. The multiplier weighs the undiscounted episode cost, but the cost critic and
# the cost advantages discount it by the reward's gamma of 0.98: a cost counts for the last ~50 steps
# (5 s) before it only. The excess comes near the dock, where the cable has no authority left; what
# decides it (how much speed is left when the braking ends) happens 10-30 s earlier. With
# algo.constraint.cost_gamma=0.999 (~1000 steps, the whole 100 s episode) the cost advantages reach back
# to those decisions. Measured from the clone and, to tell the two apart, from a random actor (round 6's
# probe_drift_scaled_40, 4200 episodes of PPO).
  - name: probe_cloned_40_cost_gamma
    change: "probe_cloned_40 with the cost discounted by 0.999 instead of the reward's 0.98 (algo.constraint.cost_gamma=0.999)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking_cloned, total_episodes=3960, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.cost_gamma=0.999]
  - name: probe_drift_scaled_40_cost_gamma
    change: "round 6's probe_drift_scaled_40 (no cloning) with the cost discounted by 0.999 (algo.constraint.cost_gamma=0.999)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false,
                algo.history_pull_scale=2.5e-4, algo.constraint.cost_gamma=0.999]
# The third pair by the rule (validation.csv, seed 0, 2026-12-18): neither becomes a rung, so the round adds
# no rung and experiment=safe_docking stays as committed. The cost's discount did what it was for in
# training: the batches' mean episode cost fell to 0-7 (the limit 1) in the last iterations of both runs,
# the first runs of any round to meet the limit in training, lambda settling at 2.4 (clone) and 0.9. But
# the deterministic policies became too cautious to dock in time: probe_cloned_40_cost_gamma does not
# dock on the nominal plant (x0 6%, v0 0%, compound 29.5%, tied 41.0% inside the envelope);
# probe_drift_scaled_40_cost_gamma docks nominally at 1.722 x the bound, x0 and v0 100%, compound 54.0%
# (docked 56.5%), tied 99.0%.
# (The "10-30 s earlier" of the third pair's reasoning was an estimate, not a measurement.)
