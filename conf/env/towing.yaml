# Arresting-gear simulator, "towing" reading of the paper (default).
# Every value gives its source (paper table/section) or, where the paper is silent or
# self-contradictory, the reason for the choice. Deviations are listed in docs/reproduction.md.
uuv:
  mass: 450000.0            # kg, Table 3

hydro:
  # Paper 5.1: "1450 N ... is the steady-state thrust required to overcome hydrodynamic drag
  # and maintain a constant relative velocity difference of 0.25 m/s during the towing phase".
  # So H(v) = F_P + b - c (u_w + v)|u_w + v| with c derived from F_P = c u_w^2. Read literally
  # (constant 1450 N outward, see literal.yaml) no force profile of the paper's size ever docks.
  mode: towing
  thrust: 1450.0            # N, Table 3 (F_prop)
  rel_water_speed: 0.25     # m/s, section 5.1
  drag_coeff: null          # N s^2/m^2; null = derived, thrust / rel_water_speed^2 = 23200
  # Residual outward force at rest (N). Chosen: a retrieved UUV keeps a small thrust margin so
  # the cable stays taut (with b = 0 the vehicle would float neutral and any tension in the
  # stiction band would hold it). ~7% of F_P. NOTE: b also sets the minimum recovery time; it is
  # near the value for which the time-optimal recovery is close to the paper's 80 s, so the
  # paper's recovery time is no independent evidence of reproduction (marked "calibrated").
  bias: 100.0

geometry:
  # L, half the distance between payout points A and B, is not stated. Chosen 1.0 m: the arms
  # of a gear for a 2.5 m run-out; it gives F_arrest / 2F_L = cos(theta) = 0.93 at x = 2.5 m
  # and 0.10 at the 0.1 m success box (the cable pulls almost sideways near the dock).
  half_span: 1.0            # m

friction:
  mu_s: 0.37                # -, Table 3
  mu_c: 0.30                # -, Table 3
  v_s: 0.1                  # m/s, Table 3
  delta: 1.0                # -, Table 3 (Stribeck shape factor p)
  viscous: 0.0              # s/m, chosen: the paper's sigma term is unstated; off
  # Wrap angle of the cable on the bell-shaped outlet, unstated. Chosen so that friction takes
  # ~50% of the drive output while reeling in (Fig 13, abstract): exp(-mu(w) phi) = 0.5 at a
  # typical slip speed w = 0.04 m/s gives phi = ln 2 / 0.347 = 2.0 rad (115 degrees).
  wrap_angle: 2.0           # rad

drive:
  model: hydraulic          # hydraulic | ideal (drive force = command; for analytic checks)
  # Command force at action = +1. Unstated; chosen 1800 N: above the paper's 800 N peak and
  # its KEDT+PID spikes (>1200 N, Fig 23), and below the drive force at which the relief valve
  # (21 MPa) would cut in with this drum: 1800 N -> 19.6 MPa.
  force_max: 1800.0         # N
  D_m: 5.0e-5               # m^3/rad, Table 3 (5.0 x 10^-5; the exponent's sign is lost in the text)
  eta_m: 0.92               # -, Table 3
  # Table 3 gives K_q = 0.05 m^3/(s A): with K_c = 3e-12 a stalled motor then holds
  # P = K_q i / K_c = 8333 MPa at 0.5 A (400x any supply). The paper's own currents
  # (0.51-0.85 A, Fig 14) fit only with K_q = 0.05 L/(s A) = 5e-5 m^3/(s A): deviation.
  K_q: 5.0e-5               # m^3/(s A) (x_v measured in amperes of spool current, k_v = 1)
  K_c: 3.0e-12              # m^3/(s Pa), Table 3 "K_ce" (valve + motor leakage lumped)
  C_tm: 0.0                 # m^3/(s Pa), motor leakage: already lumped into K_ce by Table 3
  V_t: 1.0e-4               # m^3, Table 3 (1.0 x 10^-4); pressure pole 4 beta_e K_ce / V_t = 168 1/s
  beta_e: 1.4e9             # Pa, Table 3
  tau_v: 0.01               # s, servo-valve spool time constant, unstated; chosen (16 Hz valve)
  # Drum radius, unstated. Chosen 0.5 m: drum/cable diameter ratio D/d = 20 for the 0.05 m
  # cable of Table 3 (common minimum 18-25). It also puts 800 N at 0.52 A, the start of the
  # paper's Fig 14 current (so that current range is "calibrated", not evidence).
  drum_radius: 0.5          # m
  supply_pressure: 21.0e6   # Pa, unstated; a common 21 MPa (210 bar) supply, relief at +-P_s
  current_max: 1.5          # A, rated valve current, unstated; chosen above the 1.17 A for F_max

reward:                     # paper 4.2, Table 1
  k1: 5.0                   # position absolute penalty
  k2: 100.0                 # excess velocity penalty
  a_p: 0.010                # m/s^2, passive acceleration boundary
  v_min: 0.006              # m/s, speed-limit bounds
  v_max: 0.05               # m/s  (also the velocity normaliser of the observation, 5.1)
  k3: 200.0                 # maximum potential
  gamma: 0.98               # discount in the PBRS term (Table 1 = Table 4)
  x_max: 2.5                # m, starting distance threshold (also the position normaliser)
  k4: 150.0                 # terminal success bonus
  use_base: true
  use_pbrs: true
  use_terminal: true
  # Potential of the terminal state in gamma Phi(s') - Phi(s). The paper evaluates Phi at the
  # state reached ("state"). Ng et al.'s invariance needs Phi = 0 at terminal states ("zero"),
  # which would cost a successful episode k3 = 200 > k4 = 150; kept as the paper wrote it.
  pbrs_terminal: state
  # Beyond the paper (conf/experiment/docking.yaml): what position the k1 penalty and the
  # potential read. x: the paper. stop_point: where the UUV would come to rest if the cable went
  # slack now (envs/braking.py, nominal constants), so a braking decision ~50 s before docking
  # is paid for in the step that makes it.
  penalty_position: x
  pbrs_position: x
  k_overshoot: 0.0          # beyond the paper: extra penalty per metre past the dock (< 0) of the position the
                            # k1 penalty reads; under stop_point a predicted overshoot costs before it happens (0 = off)
  # Beyond the paper (conf/experiment/safe_docking.yaml): "envelope" computes the reward's stop point
  # with the approach speed capped at v_limit(x). Uncapped, every 1 mm/s above 0.05 m/s moves x_s
  # ~0.05 m closer to the dock, worth ~0.25 per step at k1 = 5 against k2 x 0.001 = 0.1 of envelope
  # penalty, so the shaped reward pays for breaching the envelope; capped, a breach buys nothing.
  stop_speed_cap: none
  # Beyond the paper (a safe_docking probe, conf/ladder_safe.yaml): the aim point [m] of the stop-point
  # reading. The k1 penalty, the overshoot penalty and the potential read x_s - stop_aim, so the reward
  # aims the rest point stop_aim short of the dock, inside the 0.1 m box. Near the dock the cable has no
  # braking authority (g(x) = x / sqrt(L^2 + x^2) -> 0), the UUV coasts on its own drag, and a plant the
  # policy does not know coasts +-several cm further or shorter than the nominal stop point says; aimed
  # at the dock itself, half of those cross it faster than the envelope's 6 mm/s there. 0 = the dock.
  stop_aim: 0.0
  # The envelope as a constraint (Safety-Gymnasium's convention): every step reports
  # info["cost"] = max(0, |v| - v_limit(x) + cost_margin) / cost_unit, the excess over the envelope
  # in mm/s. Reported always; only a constrained algorithm (algo.constraint) reads it.
  cost_unit: 0.001          # m/s per cost unit (1 mm/s)
  cost_margin: 0.0          # m/s: > 0 counts speeds within this margin below the envelope as cost

episode:
  dt: 0.1                   # s, Table 3 sampling time
  max_steps: 1000           # Table 4 (100 s), then truncated
  x0: 2.5                   # m, section 3.1
  v0: 0.0                   # m/s, section 3.1
  success_x_tol: 0.1        # m, Table 1 delta_x
  success_v_tol: 0.01       # m/s, Table 1 delta_v
  # Safe range; leaving it terminates the episode (no extra penalty: the paper has none).
  # Chosen wide enough to show the paper's failure mode ("position diverging beyond 6.0 m",
  # 5.4) and a full overshoot to the mirror point of the start past the dock.
  safe_x_min: -2.5          # m
  safe_x_max: 8.0           # m
  safe_v_max: 0.5           # m/s, 10x the velocity envelope
  substeps: 1               # mechanical substeps per dt (hydraulics are exact per substep)
  # The paper ends an episode at success. The comparison (experiments/compare.py) sets false to
  # run all 100 s and measure whether a controller *stays* docked; info["success"] is the same.
  terminate_on_success: true

scenario:                   # nominal: no draws (paper 5.3 scenarios live in conf/scenario/)
  x0_range: 0.0             # m
  v0_range: 0.0             # m/s
  # Beyond the paper: what the controller measures and when its command acts (envs/sensors.py;
  # conf/scenario/sensor_*.yaml give the values and their reasons). 0 = perfect, instant (the paper).
  x_noise: 0.0              # m, standard deviation of the x reading's noise
  v_noise: 0.0              # m/s, standard deviation of the v reading's noise
  x_drift: 0.0              # m/s, half-width of the per-episode drift rate of the x reading
  sensor_latency: 0         # steps: the controller sees the reading of this many steps ago
  command_delay: 0          # steps: the command reaches the valve this many steps late
  perturb: {}               # dotted name -> relative half-width, e.g. {friction.mu_s: 0.1}
  thrust: independent       # independent | tied (thrust := drag_coeff * rel_water_speed^2)
  # Beyond the paper (a safe_docking probe, conf/ladder_safe.yaml): all | envelope. envelope draws a plant
  # again while it cannot dock inside the velocity envelope (its water no longer brakes it at the
  # envelope's 6 mm/s at the dock, where the cable cannot: envs/scenarios.py). For training only: the
  # constraint's cost limit cannot be met on the ~8% of compound plants that breach whatever the policy
  # does, so their cost keeps the Lagrange multiplier rising. Evaluation always draws "all".
  feasible: all
