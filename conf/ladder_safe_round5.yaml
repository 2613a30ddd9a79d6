# experiments/ladder.py --config-name ladder_safe_round5: the safe-docking ladder's fifth round
# (2026-12-17), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round5, committed
# alone before anything here was trained), beside the rung it branches from and the classical
# controllers on the same draws (make ladder-safe runs it after the first four rounds):
#   python experiments/ladder.py --config-name ladder_safe_round5 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round5 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round5 stage=evaluate
# Why this round (from the fourth, docs/results/safe_docking/round4/ladder.md): the plant's response
# read from (x, v) and the command alone did not help; its drift H(0)/m (what decides how fast a plant
# enters the dock once the cable is slack) is mixed with the drive's and the mass's +-10% while the
# cable pulls. A winch measures its cable tension (a load cell); with the cable's pull F_arrest known,
# dv/dt = (H - F_arrest) / m gives the drift directly: mean acceleration + mean F_arrest / m_nominal
# over the window (algo.history_pull, wsr_ppo/rollout/history.py; only the mass is nominal).
# Measured before this round on the committed safe_docking_seed0 over the 200 validation compound
# draws (seed 4242), 4 s windows: the correlation of that estimate with the plant's H(0)/m is +0.85,
# +0.96, +0.97 at t = 20, 25, 30 s (x = 1.9-1.45 m: while the braking is decided), where the command
# alone gives +0.52, +0.63, +0.74 and the acceleration alone -0.39, -0.35, -0.52 (a one-off script over
# closed_loop.run's series: env._H0 / mass against those windows; the held-out draws were not read).
# The load cell is read exactly: the sensor scenarios perturb x and v only.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round5
robustness:                 # held out: the fifth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round5.episodes}
  seed: ${heldout_round5.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3 and 4
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-17, before any probe below was trained; round 4's rule): a probe becomes
# a rung if its seed-0 policy docks on the nominal plant inside the envelope (<= 0.5% of the steps above
# it, <= 0.5 mm/s over) and, on the validation draws, docks more compound draws inside the envelope than
# initial_spread seed 0 by more than 2 points while losing no more than 2 points on any other of the
# four scenarios; of two such probes, the higher compound share (ties within 2 points: the lower
# nominal recovery / bound). The rung then trains seeds 1-4 (its seed 0 is the probe's run, copied:
# the same config and code). experiment=safe_docking becomes that rung only if, pooled over its 5 seeds
# on the validation draws, it beats initial_spread on compound by more than 2 points, loses no more
# than 2 points on any other scenario, and all 5 seeds dock on the nominal plant inside the envelope;
# and a classical controller given the same load cell is then measured before the learned one is
# called better than the classical ones. The held-out draws are evaluated once, after that.
rungs:
  - name: initial_spread
    change: "experiment=safe_docking as committed (rung initial_spread of conf/ladder_safe_round3.yaml), retrained on round 4's CPU (the same runs as round 4's): other weights than the committed policies"
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03]
probes:
  - name: probe_pull_10
    change: "initial_spread reading the plant's response and a load cell: mean acceleration, mean command and the drift estimate over the last 10 steps (1 s; algo.history=10, algo.history_pull=true)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=10, algo.history_pull=true]
  - name: probe_pull_40
    change: "probe_pull_10 with a 4 s window (algo.history=40): the window of the measured correlations"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true]
# The first pair by the rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung.
# probe_pull_10 breaks the envelope on the nominal plant (5.6% of the steps above it, 1.19 mm/s over) and
# keeps it on 0-1% of the validation draws; probe_pull_40 does not dock on the nominal plant (it ends
# 0.048 m out, still moving: no rest within 1 mm/s) and keeps it on 28.5% of the compound draws
# (initial_spread seed 0: 64.5%). Both trained to 92-96% success on their stochastic rollouts; the
# deterministic policy fails, as round 4's history_40_zero did. The second pair (written before either was
# trained, judged by the same rule): the drift estimate alone (algo.history_response=false), without the
# mean acceleration and command. The command input feeds the policy's own exploring actions (std 0.3-0.4
# of a command range of 2) back to it, so what it reads in training is not what the deterministic policy
# reads; the drift estimate is the plant's (up to the mass's +-10% of the pull).
  - name: probe_drift_10
    change: "initial_spread reading the load cell's drift estimate alone over the last 10 steps (1 s; algo.history=10, algo.history_pull=true, algo.history_response=false)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=10, algo.history_pull=true, algo.history_response=false]
  - name: probe_drift_40
    change: "probe_drift_10 with a 4 s window (algo.history=40)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03, algo.history=40, algo.history_pull=true, algo.history_response=false]
# The second pair by the same rule (validation.csv, seed 0, 2026-12-17): neither becomes a rung, so the
# round adds no rung and experiment=safe_docking stays initial_spread. Both dock on the nominal plant
# inside the envelope (>= 1.2 mm/s below it) and keep it on 100% of the x0 and v0 draws and on 99.5% of the
# tied-thrust draws (initial_spread seed 0: 93.0%), but on the compound draws on 62.0% (1 s) and 60.0% (4 s)
# against 64.5%, at 1.128 and 1.151 x the bound nominally (1.053). Their policy std was still 0.76-0.82
# at the end (initial_spread: 0.27), their training success 82-83% (96%).
