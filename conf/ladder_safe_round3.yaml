# experiments/ladder.py --config-name ladder_safe_round3: the safe-docking ladder's third round
# (2026-12-17), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round3, committed
# alone before anything here was trained), beside the rung it branches from and the classical
# controllers on the same draws (make ladder-safe runs it after the first two rounds):
#   python experiments/ladder.py --config-name ladder_safe_round3 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round3 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round3 stage=evaluate
# Why this round (from the second round's held-out evaluation, docs/results/safe_docking/ladder.md):
# experiment=safe_docking (rung feasible_plants) is trained from one start, x0 = 2.5 m at rest, and
# keeps the envelope on only 88.5% of the held-out x0 +-0.2 m draws (target 99%) although it docks
# on all of them. The probes here train on the initial-state spread of the robustness scenarios as
# well (env.scenario.x0_range, v0_range), on top of the feasible compound plants. The validation
# draws now cover all four target scenarios (the second round's chose on compound alone).
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round3
robustness:                 # held out: the third round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round3.episodes}
  seed: ${heldout_round3.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choice is made on: seed 4242 as before, all four scenarios
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
# stage=export: the committed policies behind the headline numbers (policies/index.md)
export:
  initial_spread: safe_docking

# The choice (written 2026-12-17, before any probe below was trained): a probe becomes a rung if its
# seed-0 policy docks on the nominal plant inside the envelope (<= 0.5% of the steps above it,
# <= 0.5 mm/s over) and, on the validation draws, the mean over the four scenarios of the share
# docked inside the envelope beats feasible_plants seed 0's by more than 2 points without losing
# more than 2 points on compound; of two such probes, the higher mean (ties within 2 points: the
# lower nominal recovery / bound). The rung then trains seeds 1-4 (its seed 0 is the probe's run,
# copied: the same config and code), and the held-out draws are evaluated once, after that.
# Chosen by it (validation.csv, 2026-12-17; mean over the four scenarios of the share docked inside the
# envelope, seed 0): feasible_plants 79.1% (compound 58.5%, nominal 1.048 x the bound); probe_initial_spread
# 91.1% (67.0%, 1.063); probe_initial_spread_wide 90.4% (65.5%, 1.053). Both beat feasible_plants by more
# than 2 points and gain on compound; within 2 points of each other, the faster: probe_initial_spread_wide
# becomes the rung initial_spread (its seed 0 is that probe's run, copied).
rungs:
  - name: feasible_plants
    change: "experiment=safe_docking as committed (rung feasible_plants of conf/ladder_safe.yaml, the same runs)"
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope]
  - name: initial_spread
    change: "feasible_plants trained on an initial-state spread as well: x0 +-0.3 m, v0 +-0.03 m/s (1.5 x the robustness scenarios')"
    overrides: [env.scenario.x0_range=0.3, env.scenario.v0_range=0.03]
# What experiment=safe_docking becomes (written 2026-12-17 from validation.csv, 5 seeds each, before any
# held-out draw of this round was evaluated): initial_spread. Pooled over the same 200 validation draws
# per scenario, docked inside the envelope: x0 100% (feasible_plants 87.4%: its seeds 0-2 70-88%),
# v0 100% (100%), compound 63.2% (60.4%), tied thrust 92.0% (85.5%); all 5 seeds dock on the nominal
# plant inside the envelope; its nominal recovery / bound is 1.045-1.078, median 1.053 (feasible_plants
# 1.045-1.109, median 1.048): 2 of 5 seeds within 1.05 against 3 of 5. Its seeds are the committed
# safe_docking policies (export above).
probes:
  - name: probe_initial_spread
    change: "feasible_plants trained on the robustness scenarios' initial-state spread as well: x0 +-0.2 m, v0 +-0.02 m/s"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.2, env.scenario.v0_range=0.02]
  - name: probe_initial_spread_wide
    change: "probe_initial_spread with 1.5 x the spread (x0 +-0.3 m, v0 +-0.03 m/s): the robustness draws' edges inside the training set"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, total_episodes=4200, env.scenario.feasible=envelope,
                env.scenario.x0_range=0.3, env.scenario.v0_range=0.03]
