# experiments/ladder.py --config-name ladder_safe_round4: the safe-docking ladder's fourth round
# (2026-12-17), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round4, committed
# alone before anything here was trained), beside the rung it branches from and the classical
# controllers on the same draws (make ladder-safe runs it after the first three rounds):
#   python experiments/ladder.py --config-name ladder_safe_round4 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round4 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round4 stage=evaluate
# Why this round (from the third round, docs/results/safe_docking/round3/ladder.md): experiment=safe_docking
# (rung initial_spread) docks 95.7% of the held-out compound draws but only 58.2% inside the envelope,
# against a ceiling of 92.5%. On the 200 validation compound draws (seed 0, the committed policy:
#   python experiments/evaluate.py checkpoint=safe_docking_seed0 scenario_draws=compound episodes=200 seed=4242 horizon_s=200
# episodes.csv) it leaves the envelope on 69, each time within 2 mm of the dock (x = -0.5 to +1.8 mm,
# t = 69-92 s), 0.5-19.8 mm/s over the envelope's 6 mm/s there; the plants that leave it are those whose
# thrust-drag balance pushes them into the dock (leaving correlates +0.56 with the drag coefficient,
# -0.52 with the thrust; |r| <= 0.17 for every other constant). A policy of (x, v) alone
# cannot tell those plants from the others until it is too late to end the braking earlier. The probes
# read the plant's recent response as well: the mean acceleration and the mean command over the last
# W steps (algo.history, wsr_ppo/rollout/history.py), a window of 1 s and of 4 s.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round4
robustness:                 # held out: the fourth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round4.episodes}
  seed: ${heldout_round4.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in round 3, all four scenarios
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-17, before any probe below was trained): a probe becomes a rung if its
# seed-0 policy docks on the nominal plant inside the envelope (<= 0.5% of the steps above it,
# <= 0.5 mm/s over) and, on the validation draws, docks more compound draws inside the envelope than
# initial_spread seed 0 by more than 2 points while losing no more than 2 points on any other of the
# four scenarios; of two such probes, the higher compound share (ties within 2 points: the lower
# nominal recovery / bound). The rung then trains seeds 1-4 (its seed 0 is the probe's run, copied:
# the same config and code). experiment=safe_docking becomes that rung only if, pooled over its 5 seeds
# on the validation draws, it beats initial_spread on compound by more than 2 points, loses no more
# than 2 points on any other scenario, and all 5 seeds dock on the nominal plant inside the envelope.
# The held-out draws are evaluated once, after that.
rungs:
  - name: initial_spread
    change: "experiment=safe_docking as committed (rung initial_spread of conf/ladder_safe_round3.yaml), retrained on this round's CPU: other weights than the committed policies"
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03]
probes:
  - name: probe_history_10
    change: "initial_spread reading the plant's response too: mean acceleration and mean command over the last 10 steps (1 s; algo.history=10)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=10]
  - name: probe_history_40
    change: "probe_history_10 with a 4 s window (algo.history=40): the drift averaged over longer, read later"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40]
# The first two probes by the rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung.
# probe_history_10 breaks the envelope on the nominal plant (2.9% of the steps above it) and keeps it
# on none of the validation draws; probe_history_40 keeps it on the nominal plant (1.063 x the bound)
# but docks fewer validation draws inside the envelope than initial_spread seed 0 in three scenarios:
# x0 84.5% (100%), compound 40.0% (64.5%), tied thrust 66.5% (93.0%). The second pair (written before
# either was trained, judged by the same rule): a 10 s window, the drift averaged over longer still
# (the 4 s window did better than the 1 s one); and the 4 s window with the networks starting blind to
# the response (algo.history_zero_init: 0 first-layer weights on the two inputs), so that reading it
# is learned only where it pays instead of starting as noise in front of every network.
  - name: probe_history_100
    change: "probe_history_10 with a 10 s window (algo.history=100)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=100]
  - name: probe_history_40_zero
    change: "probe_history_40 with the networks' first layers starting at 0 weight on the response inputs (algo.history_zero_init=true)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_zero_init=true]
# The second pair by the same rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung, so the
# round adds no rung and experiment=safe_docking stays initial_spread. probe_history_100 keeps the envelope
# on the nominal plant but takes 1.265 x the bound and keeps it on 41.5% of the validation compound draws
# (initial_spread seed 0: 64.5%); probe_history_40_zero does not dock on the nominal plant. Why the
# response does not help (measured on probe_history_40 seed 0, the validation compound draws): its
# acceleration input tracks the drift H(0)/m (r = +0.89) only once the cable is slack (t >= 50 s,
# x < 0.7 m), when the cable can no longer brake; while the braking is decided (t = 20-30 s, x = 1.9-1.4 m)
# r is -0.36 to -0.56, the drive's and the mass's +-10% mixed in with the drift.
