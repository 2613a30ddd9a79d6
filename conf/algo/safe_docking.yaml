# The algorithm side of experiment=safe_docking (conf/experiment/safe_docking.yaml): the docking
# variant's PPO (conf/algo/docking.yaml) with the velocity envelope as a *constraint*:
# PPO-Lagrangian (wsr_ppo/algos/lagrange.py, the PPO update in wsr_ppo/algos/ppo.py). A cost
# critic learns the discounted envelope excess; the actor maximises (A_r - lambda A_c) / (1 + lambda);
# lambda rises while the batch's mean episode cost exceeds cost_limit and falls (to 0 at most) below it.
defaults:
  - docking
name: safe_docking
constraint:
  # lagrangian (OmniSafe's Lagrange: Adam ascent on lambda) | pid_lagrangian (Stooke et al. 2020). Chosen on the
  # validation draws (docs/results/safe_docking/validation.csv): the PID Lagrangian with OmniSafe's gains winds
  # lambda up to ~70 within 20 iterations (the untrained policy's cost is ~500 against a limit of 1) and the
  # policy never docks on the nominal plant; Adam's step of ~lambda_lr per iteration does not overshoot.
  method: lagrangian
  # Per episode, in cost units (env.reward.cost_unit = 1 mm/s of excess over the envelope, summed
  # over the steps). 1.0 = e.g. 2 steps at 0.5 mm/s over: the target allows at most 0.5 mm/s above
  # and 0.5% of the steps. Limits of 10 and 25 were measured too (validation.csv): less robust inside
  # the envelope on the validation draws (33-36% against 51.5% at 4200 episodes).
  cost_limit: 1.0
  lambda_init: 0.0
  lambda_lr: 0.035          # lagrangian: OmniSafe's PPOLag default
  lambda_max: 100.0         # cap: the penalised advantage is divided by 1 + lambda, so beyond ~100 the reward is ignored
  # pid_lagrangian (Stooke et al. 2020; OmniSafe's CPPOPID defaults are kp 0.1, ki 0.01, kd 0.01 for costs
  # of ~25 per episode). Ours start near 500 (the untrained policy): ki 0.01 would reach lambda ~ 1
  # within ~2 iterations, which is the responsiveness wanted; kp damps the overshoot of the integral.
  pid_kp: 0.1
  pid_ki: 0.01
  pid_kd: 0.01
  pid_d_delay: 10           # iterations
  pid_delta_p_ema_alpha: 0.95
  pid_delta_d_ema_alpha: 0.95
  cost_critic_lr: 1.0e-3    # = critic_lr (Table 4)
  # The cost's discount (null: algo.gamma, 0.98, the paper's for the reward). The multiplier weighs the
  # undiscounted episode cost; a gamma of 0.98 credits a cost to the last ~50 steps (5 s) before it only.
  cost_gamma: null
  # center: A_c - mean A_c, in cost units (OmniSafe, safety-starter-agents) | standardize: also divided by
  # its std over the batch, as the reward's advantages (a switch of the ninth ladder round,
  # conf/ladder_safe_round9.yaml): lambda then weighs two advantages of unit spread, so the cost's weight
  # against the reward no longer grows with its horizon ~1 / (1 - cost_gamma).
  cost_advantages: center
