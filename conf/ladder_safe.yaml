# experiments/ladder.py --config-name ladder_safe: from experiment=docking to a learned controller
# that docks *inside* the velocity envelope (make ladder-safe; docs/reproduction.md, "Safe docking").
#   python experiments/ladder.py --config-name ladder_safe stage=train        # train what is missing (2 at a time)
#   python experiments/ladder.py --config-name ladder_safe stage=validation   # choose: nominal + validation draws only
#   python experiments/ladder.py --config-name ladder_safe stage=evaluate     # the held-out draws, once the choice is made
# Protocol (issue 19): the held-out seed (conf/ladder.yaml: heldout) was committed alone before any
# variant here was trained; choices are made on the validation draws below (validation.csv, committed),
# never on the held-out ones; every variant trained is listed (rungs and probes), failures included.
defaults:
  - ladder
  - _self_

runs_dir: outputs/ladder_safe
out_dir: docs/results/safe_docking
horizon_s: 200.0            # every controller is evaluated to 200 s (training keeps 100 s episodes)
rest_v_tol: 0.001           # m/s: docked = in the box from the recovery time on and |v| < 1 mm/s at 200 s
classical: true             # KEDT+PID and the envelope tracker on the same held-out draws
export:                     # stage=export: the committed policies behind the headline numbers (policies/index.md)
  docking: docking
  sensors: safe_sensors     # the safe_docking policies: conf/ladder_safe_round3.yaml (rung initial_spread since 2026-12-17)
validation:                 # what the choices are made on: distinct from training and from the held-out draws
  seed: 4242
  episodes: 200
  scenarios: [compound]
# The third round's held-out seed (2026-12-17), committed alone before any of that round's variants
# was trained or chosen: the round's rungs, the rung they branch from and the classical controllers
# are judged on these draws, which no choice of the first two rounds (or of this one) has seen.
heldout_round3:
  seed: 20261217
  episodes: 1000
# The fourth round's held-out seed (2026-12-17), committed alone before any of that round's variants
# (a policy that reads the plant's recent response) was trained or chosen; as above, no choice of the
# earlier rounds or of this one has seen these draws.
heldout_round4:
  seed: 20261218
  episodes: 1000
# The fifth round's held-out seed (2026-12-17), committed alone before any of that round's variants
# (a policy that reads the cable tension: a load cell) was trained or chosen; no choice of the
# earlier rounds or of this one has seen these draws.
heldout_round5:
  seed: 20261219
  episodes: 1000
# The sixth round's held-out seed (2026-12-17), committed alone before any of that round's variants
# was trained or chosen; no choice of the earlier rounds or of this one has seen these draws.
heldout_round6:
  seed: 20261220
  episodes: 1000
# The seventh round's held-out seed (2026-12-18), committed alone before any of that round's variants
# was trained or chosen; no choice of the earlier rounds or of this one has seen these draws.
heldout_round7:
  seed: 20261231
  episodes: 1000
# The eighth round's held-out seed (2026-12-18), committed alone before any of that round's variants
# was trained or chosen; no choice of the earlier rounds or of this one has seen these draws.
heldout_round8:
  seed: 20270101
  episodes: 1000
# The ninth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round9:
  seed: 20270222
  episodes: 1000
# The tenth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round10:
  seed: 20270310
  episodes: 1000
# The eleventh round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round11:
  seed: 20270415
  episodes: 1000
# The twelfth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round12:
  seed: 20270519
  episodes: 1000
# The thirteenth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round13:
  seed: 20270623
  episodes: 1000
# The fourteenth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was committed or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round14:
  seed: 20270727
  episodes: 1000
# The fifteenth round's held-out seed (2026-12-22), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round15:
  seed: 20270831
  episodes: 1000
# The sixteenth round's held-out seed (2026-12-23), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round16:
  seed: 20271004
  episodes: 1000
# The seventeenth round's held-out seed (2026-12-23), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round17:
  seed: 20271108
  episodes: 1000
# The eighteenth round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round18:
  seed: 20271212
  episodes: 1000
# The nineteenth round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round19:
  seed: 20280116
  episodes: 1000
# The twentieth round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round20:
  seed: 20280220
  episodes: 1000
# The twenty-first round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round21:
  seed: 20280324
  episodes: 1000
# The twenty-second round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round22:
  seed: 20280428
  episodes: 1000
# The twenty-third round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round23:
  seed: 20280602
  episodes: 1000
# The twenty-fourth round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round24:
  seed: 20280707
  episodes: 1000
# The twenty-fifth round's held-out seed (2026-12-24), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round25:
  seed: 20280811
  episodes: 1000
# The twenty-sixth round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round26:
  seed: 20280915
  episodes: 1000
# The twenty-seventh round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round27:
  seed: 20281019
  episodes: 1000
# The twenty-eighth round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round28:
  seed: 20281123
  episodes: 1000
# The twenty-ninth round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round29:
  seed: 20281227
  episodes: 1000
# The thirtieth round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round30:
  seed: 20281331
  episodes: 1000
# The thirty-first round's held-out seed (2026-12-25), committed alone before any of that round's variants
# was written or trained; no choice of the earlier rounds or of this one has seen these draws.
heldout_round31:
  seed: 20281435
  episodes: 1000
robustness:                 # held out: 1000 distinct draws per scenario, the same for every policy and seed
  episodes: ${heldout.episodes}
  seed: ${heldout.seed}
  scenarios: [initial_position, initial_velocity, compound, compound_tied]

rungs:
  - name: docking
    change: "experiment=docking as committed (the top of conf/ladder.yaml), retrained, evaluated to 200 s on the new draws"
    overrides: [experiment=docking]
  - name: capped_stop_point
    change: "the reward's stop point with the speed capped at the envelope (env.reward.stop_speed_cap): a breach buys no stop-point reward"
    overrides: [env.reward.stop_speed_cap=envelope]
  - name: envelope_constraint
    change: "the envelope as a constraint: PPO-Lagrangian on the per-step envelope excess (algo=safe_docking), and 4200 episodes (experiment=safe_docking until 2026-12-16)"
    overrides: [algo=safe_docking, total_episodes=4200]
  - name: sensors
    change: "trained on the sensors and valve of scenario=field (issue 24): the compound draws read with 2 mm / 1 mm/s noise, 0.2 s late, a drift of up to 0.25 mm/s, and the command 0.2 s late at the valve (conf/scenario/field.yaml)"
    overrides: [scenario=field]
  # A branch from envelope_constraint (base), added 2026-12-16 after the probes below were chosen
  # between on the validation draws: probe_cost_margin4 (65.5% of the validation compound draws
  # docked inside the envelope, nominal 1.073 x the bound) beat every other probe and the rung it
  # branches from (51.5%, 1.168); margins of 6 and 8 mm/s no longer dock on the nominal plant.
  - name: cost_margin
    base: envelope_constraint
    change: "envelope_constraint with a 4 mm/s cost margin under the envelope (env.reward.cost_margin=0.004): the constrained policy keeps that much below it, for the plant it does not know"
    overrides: [env.reward.cost_margin=0.004]
  # Second round (2026-12-16), chosen on the validation draws by the rule below: probe_feasible_margin4
  # (66.0% of the validation compound draws docked inside the envelope, nominal 1.067 x the bound) over
  # probe_cost_margin4 (65.5%, 1.073; within 2 points, slower) and every other probe. Both steps are rungs,
  # so the ladder shows what each does: training on the feasible plants alone (probe_feasible: 58.5%,
  # 1.048, the first probe inside 1.05 x the bound), then the margin on top. Seeds 0 are the probes' runs.
  # What experiment=safe_docking becomes (written 2026-12-16 while these rungs trained, before any of
  # their seeds 1-4 was evaluated; the lesson of cost_margin, whose seed 0 was a lucky draw): among
  # envelope_constraint, feasible_plants and feasible_margin, the rung whose 5 seeds all dock on the
  # nominal plant inside the envelope and, pooled, dock the most *validation* compound draws inside
  # the envelope (stage=validation evaluates every seed); ties within 2 points go to the lower median
  # nominal recovery / bound. Only then the held-out draws.
  # Chosen by it (validation.csv, 5 seeds each, pooled over the same 200 draws): envelope_constraint 62.3%
  # (median 1.135), feasible_plants 60.4% (1.048; within 2 points, faster), feasible_margin 54.7% (1.080;
  # its seed 2: 16%). experiment=safe_docking was feasible_plants, and the committed safe_docking policies
  # its seeds, until 2026-12-17; since then it is the third round's initial_spread (conf/ladder_safe_round3.yaml).
  - name: feasible_plants
    base: envelope_constraint
    change: "envelope_constraint trained only on compound plants that can dock inside the envelope (env.scenario.feasible=envelope); evaluated on all plants = experiment=safe_docking"
    overrides: [env.scenario.feasible=envelope]
  - name: feasible_margin
    base: feasible_plants
    change: "feasible_plants with a 4 mm/s cost margin under the envelope (env.reward.cost_margin=0.004)"
    overrides: [env.reward.cost_margin=0.004]

# The choice (written before the held-out draws were evaluated): among the variants whose seed-0
# policy docks on the nominal plant inside the envelope (<= 0.5% of the steps above it, <= 0.5 mm/s
# over), the highest share of validation compound draws docked inside the envelope
# (val_compound_docked_in_envelope in validation.csv); ties within 2 points go to the lower nominal
# recovery / bound.
# Chosen by that rule: probe_lagrangian_4200 (51.5% of the validation compound draws docked inside the
# envelope; the next, probe_lagrangian, 40.0%). experiment=safe_docking is its config, so the rung
# envelope_constraint's seed 0 *is* that probe's run (the same config and code; training is
# deterministic on one machine): it was copied, not trained twice.
probes:                     # seed 0, chosen between on the validation draws (validation.csv)
  - name: probe_lagrangian
    change: "capped stop point + PPO-Lagrangian, OmniSafe's Lagrange (Adam ascent on lambda, lr 0.035)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian]
  - name: probe_pid_lagrangian
    change: "capped stop point + PPO-Lagrangian, PID Lagrangian (Stooke et al. 2020; OmniSafe's CPPO-PID gains 0.1 / 0.01 / 0.01)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=pid_lagrangian]
  - name: probe_lagrangian_limit10
    change: "probe_lagrangian with a cost limit of 10 per episode (the stochastic policy's exploration noise alone breaches a limit of 1)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=10.0]
  - name: probe_lagrangian_limit10_std037
    change: "probe_lagrangian_limit10 with log_std_init -1 (sigma 0.37 at the start): less exploration noise for the constraint to pay for"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=10.0, algo.log_std_init=-1.0]
  - name: probe_lagrangian_limit25_std037
    change: "probe_lagrangian_limit10_std037 with a cost limit of 25 (OmniSafe's usual): on the compound draws the stochastic policy keeps ~20 of cost near the dock, so a limit of 10 winds lambda up for the whole run"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=25.0, algo.log_std_init=-1.0]
  - name: probe_lagrangian_limit10_std037_nominal
    change: "probe_lagrangian_limit10_std037 trained on the nominal plant (no domain randomisation): what the constraint costs where it can always be met"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=10.0, algo.log_std_init=-1.0, scenario=nominal]
  - name: probe_lagrangian_limit25_std037_4200
    change: "probe_lagrangian_limit25_std037 with the paper's 4200 episodes (the penalised advantage is divided by 1 + lambda ~ 2.5: learning is slower)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=25.0, algo.log_std_init=-1.0, total_episodes=4200]
  - name: probe_lagrangian_limit25_std022
    change: "probe_lagrangian_limit25_std037 with log_std_init -1.5 (sigma 0.22)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.constraint.cost_limit=25.0, algo.log_std_init=-1.5]
  - name: probe_lagrangian_4200
    change: "probe_lagrangian (cost limit 1, sigma 1 at the start) with 4200 episodes"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200]
  - name: probe_lagrangian_std037_4200
    change: "probe_lagrangian (cost limit 1) with log_std_init -1 and 4200 episodes"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, algo.log_std_init=-1.0, total_episodes=4200]
  # Added 2026-12-16, after the held-out evaluation of the rungs above: a margin under the envelope
  # for the unknown plant. The compound failures inside the envelope are within ~0.035 m of the dock,
  # where a plant with less drag coasts faster than the nominal stop point says (docs/reproduction.md,
  # the probes); the robust envelope tracker buys its 86% with a margin (0.555 x the envelope). Here
  # the cost counts speeds within cost_margin below the envelope (env.reward.cost_margin), so the
  # constrained policy keeps that much below it. Chosen between on the validation draws, as the others.
  - name: probe_cost_margin2
    change: "experiment=safe_docking with a 2 mm/s cost margin under the envelope (env.reward.cost_margin=0.002)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.cost_margin=0.002]
  - name: probe_cost_margin4
    change: "experiment=safe_docking with a 4 mm/s cost margin under the envelope (env.reward.cost_margin=0.004)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.cost_margin=0.004]
  # Added after the two above were seen on the validation draws (margin 4 beat margin 2 and every
  # earlier probe there): the trend measured one step further, before any choice.
  - name: probe_cost_margin6
    change: "experiment=safe_docking with a 6 mm/s cost margin under the envelope (env.reward.cost_margin=0.006)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.cost_margin=0.006]
  - name: probe_cost_margin8
    change: "experiment=safe_docking with an 8 mm/s cost margin under the envelope (env.reward.cost_margin=0.008)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.cost_margin=0.008]
  # Added 2026-12-16 (second round), from the validation draws only (seed 4242; the held-out draws
  # not looked at): of envelope_constraint seed 0's 97 validation compound failures, 56 docked but left
  # the envelope, every one of them while crossing the dock (x from +0.02 to -0.004 m at 7-19 mm/s
  # against the envelope's 6-18 mm/s there): the reward aims the rest point at the dock itself, where
  # the cable has no braking authority left, so a plant that coasts further than the nominal one
  # crosses it. These aim the stop-point reading inside the box instead (env.reward.stop_aim).
  - name: probe_stop_aim3
    change: "experiment=safe_docking with the stop-point reading aimed 0.03 m short of the dock (env.reward.stop_aim=0.03)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.stop_aim=0.03]
  - name: probe_stop_aim5
    change: "experiment=safe_docking with the stop-point reading aimed 0.05 m short of the dock (env.reward.stop_aim=0.05)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.reward.stop_aim=0.05]
  # Added 2026-12-16 (second round), from the training logs and the corrected ceiling: ~8% of the
  # compound plants cannot dock inside the envelope (a net inward push at the dock that the water
  # does not brake below 6 mm/s); their cost alone (~100 per episode) exceeds the cost limit of 1, so
  # lambda rises for the whole run (1.7-2.0 at the end) and the cost never meets the limit (15-40).
  # These train on the plants that can dock inside the envelope (env.scenario.feasible=envelope);
  # validation and held-out draws stay all plants.
  - name: probe_feasible
    change: "experiment=safe_docking trained only on compound plants that can dock inside the envelope (env.scenario.feasible=envelope)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.scenario.feasible=envelope]
  - name: probe_feasible_margin4
    change: "probe_feasible with probe_cost_margin4's 4 mm/s cost margin under the envelope (env.reward.cost_margin=0.004)"
    seeds: [0]
    overrides: [experiment=docking, env.reward.stop_speed_cap=envelope, algo=safe_docking, algo.constraint.method=lagrangian, total_episodes=4200, env.scenario.feasible=envelope, env.reward.cost_margin=0.004]
