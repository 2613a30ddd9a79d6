# experiments/ladder.py --config-name ladder_safe_round16: the safe-docking ladder's sixteenth round
# (2026-12-23), judged on its own held-out seed (conf/ladder_safe.yaml: heldout_round16, committed
# alone before anything here was written or trained), beside the rung it branches from and the
# classical controllers on the same draws (make ladder-safe runs it after the first fifteen rounds):
#   python experiments/ladder.py --config-name ladder_safe_round16 stage=train
#   python experiments/ladder.py --config-name ladder_safe_round16 stage=validation
#   python experiments/ladder.py --config-name ladder_safe_round16 stage=evaluate
# Why this round: round 13's +-0.5 residual policy kept 89.0-91.0% of the compound validation plants inside the
# envelope but lost 3 points on the tied ones, every breach within 9.3 mm of the dock, 0.5-7.7 mm/s over at worst
# (docs/reproduction.md, fourteenth round); round 15's cost margin bought the tied plants back with 0.04-0.08 x the
# bound of nominal time. The envelope tapers only within v_max^2 / (2 a_p) = 0.125 m of the dock (50 -> 6 mm/s), and
# the +-450 N correction moves the 450 t UUV by 1 mm/s in a second, the size of the breaches. Here the correction's
# bound falls linearly to 0 at the dock (algo.residual.fade, new, off by default), so the load-cell tracker, which
# docks every tied plant inside the envelope, alone flies the last of the approach: over the whole taper (0.125 m)
# and over 0.03 m (about 3 x the farthest breach measured). Chosen before training, not measured. Round 13's +-0.5
# residual policy otherwise (no cost margin, independent thrust, algo=safe_docking_residual).
# The hope, not measured: the tied plants docked inside the envelope as by the base, the compound gain kept, and no
# nominal time lost beyond the base's own in the last few centimetres.
defaults:
  - ladder_safe
  - _self_

out_dir: docs/results/safe_docking/round16
robustness:                 # held out: the sixteenth round's own seed, 1000 distinct draws per scenario
  episodes: ${heldout_round16.episodes}
  seed: ${heldout_round16.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
validation:                 # what this round's choices are made on: seed 4242 as in rounds 3-15
  seed: 4242
  episodes: 200
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

# The choice (written 2026-12-23, before the probes below were trained): round 11's rule, as in rounds 11-15. Each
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
# same rows as rounds 9-15): neither qualifies. Both dock on the nominal plant without leaving the envelope (0% of the
# steps) and keep x0 and v0 at 100%. probe_residual_05_fade125: nominal 1.180 and 1.069 x the bound (mean 1.125,
# +0.001: within the 0.02 allowed), compound 88.0% and 90.0% (pooled 89.0%, +15.5 points: a gain), but tied 100.0%
# and 92.5% (pooled 96.25%, -3.25 points: more than the 2 allowed); its seed 1 is the fastest residual policy yet and
# commands full-range force steps (largest 1800 N, TV 8413 N). probe_residual_05_fade03: compound 89.0% and 92.0%
# (90.5%, +17.0), tied 100.0% and 100.0% (+0.5), but nominal 1.178 and 1.159 (mean 1.169, +0.046: more than the 0.02
# allowed), on time alone as round 15's margins. Force TV 5674 / 8413 N and 5902 / 5917 N, largest step 1281 / 1800 N
# and 1381 / 1520 N. No rung is added and experiment=safe_docking stays as committed; the held-out draws are evaluated
# once, after this is committed.
probes:
  - name: probe_residual_05_fade125
    change: "round 13's probe_residual_05 (the correction of the load-cell tracker bounded by +-0.5, +-450 N) with the bound falling linearly to 0 over the envelope's taper, the last 0.125 m to the dock (algo.residual.fade=0.125)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5, algo.residual.fade=0.125]
  - name: probe_residual_05_fade03
    change: "probe_residual_05_fade125 with the bound falling to 0 over the last 0.03 m (algo.residual.fade=0.03)"
    seeds: [0, 1]
    overrides: [experiment=safe_docking, algo=safe_docking_residual, algo.residual.scale=0.5, algo.residual.fade=0.03]
