# WSR-E-PPO (paper 4.3, Algorithm 1, Tables 2 and 4): PBRS (env.reward.use_pbrs) + entropy bonus.
name: wsr_e_ppo
kind: ppo                   # ppo | sac: which trainer (and which keys below are valid)
batch_episodes: 30          # Table 4 "batch episodes (update frequency)": complete episodes per iteration
gamma: 0.98                 # Table 4 (must equal env.reward.gamma, the PBRS discount)
gae_lambda: 0.90            # Table 4
update_epochs: 10           # Table 4 "grad update (epochs)" K
# Not in the paper. Algorithm 1 takes one Adam step per epoch on the whole batch (10 steps per
# 30 episodes). We split each epoch into 32 shuffled minibatches (~700-940 transitions each),
# the SB3/CleanRL practice: measured in docs/reproduction.md, the literal full-batch reading
# (num_minibatches: 1) learns far more slowly with the same episode budget.
num_minibatches: 32
clip_coef: 0.2              # Table 4 epsilon
ent_coef: 0.01              # Table 4 entropy coefficient c
actor_lr: 3.0e-4            # Table 4
critic_lr: 1.0e-3           # Table 4
adam_eps: 1.0e-5            # not in the paper; CleanRL/SB3 PPO value
normalize_advantages: true  # Algorithm 1 line 17, once over the whole batch
clip_value: null            # not in the paper; Algorithm 1's critic loss is the plain squared error
max_grad_norm: 0.5          # not in the paper; CleanRL/SB3 default, guards the first updates against
                            # returns of order 1e3 (the critic starts at 0)
# Critic target. Algorithm 1 line 15 writes the one-step TD target r + gamma V(s') ("td"); we
# use the GAE lambda-return A + V ("gae"), the target of PPO as published (Schulman et al. 2017)
# and of CleanRL/SB3: with lambda = 0.9 it propagates the terminal bonus ~10x faster.
value_target: gae
target_kl: null             # not in the paper: no early stopping
log_std_init: 0.0           # not in the paper; sigma = 1 on the normalised action
actor_hidden: [128, 128]    # Table 2
critic_hidden: [128, 64]    # Table 2
# Beyond the paper, off here (conf/experiment/docking.yaml turns them on):
features: null              # null | stop_point: append the nominal stop point x_s / x_max (envs/braking.py)
                            # to the observation inside both networks (wsr_ppo/algos/features.py)
                            # | stop_point_drift: the stop point of the plant the load cell measures instead, its net
                            # force at rest read from the drift estimate (needs history_pull)
history: null               # null | W steps: append the plant's recent response, the mean acceleration and the
                            # mean command over the last W steps, to the observation (wsr_ppo/rollout/history.py)
history_zero_init: false    # true: the first layers start with 0 weights on those inputs (the networks start by ignoring them)
history_pull: false         # true (with history): + a third input from a load cell on the cable, the drift H/m the UUV would
                            # have without it: mean acceleration + mean arresting force / nominal mass over the window
                            # (a disturbance observer; wsr_ppo/rollout/history.py). Beyond the paper, whose state is (x, v).
history_response: true      # false (with history_pull): without the mean acceleration and command, the drift estimate alone
history_pull_scale: 1.0e-3  # m/s^2: the drift estimate's unit as an input (with history_pull). 1 mm/s^2 as the mean
                            # acceleration's; the compound draws' drift H(0)/m spreads by 0.25 mm/s^2 (std), a quarter of it
anneal_lr: false            # true: both learning rates fall linearly to 0 over the run (CleanRL's anneal_lr)
constraint: null            # null | a cost constraint on info["cost"] (PPO-Lagrangian, wsr_ppo/algos/lagrange.py;
                            # conf/algo/safe_docking.yaml documents every key)
pretrain: null              # null | behaviour cloning of a controller before PPO (wsr_ppo/algos/pretrain.py;
                            # conf/algo/safe_docking_cloned.yaml documents every key)
residual: null              # null | the actor corrects a classical controller within a bound (wsr_ppo/algos/residual.py;
                            # conf/algo/safe_docking_residual.yaml documents every key)
saute: null                 # null | Sauté RL: the safety budget's share left in the observation, the reward replaced
                            # once it is spent (wsr_ppo/algos/saute.py; conf/algo/safe_docking_saute.yaml documents every key)
told_push: false            # true: a diagnostic, not a deployable controller: the observation's third input is the plant's
                            # TRUE water force at the dock speed over the nominal plant's (169 N; envs.scenarios.dock_push), which
                            # no sensor gives (privileged; docs/reproduction.md, "Which compound plants are lost"); not with
                            # history, residual or pretrain (with saute: [x, v, push, budget left]); no policy.ts (the input
                            # has no reading to come from)
braking_curve: false        # true: the observation's third input is the speed [/ v_max] that the in-envelope braking curve of
                            # the MEASURED plant allows at x: its push at the dock speed fitted by least squares from the load
                            # cell and the state since the episode began (wsr_ppo/rollout/braking_curve.py, push_fit.py:
                            # deployable, a load cell on the cable); not with history, residual, pretrain or told_push (with
                            # saute: [x, v, curve, budget left]); no policy.ts (the fit is numpy, kept step by step)
braking_curve_box: zero     # the input inside the success box, where each braking curve ends: zero (the load-cell tracker's
                            # reference, round 22) | exit (each curve's speed at its exit, capped by the envelope: round 22's
                            # policies tracked the zero and stopped at the box's edge, outside it) | exit_uncapped (the
                            # exit speed without the cap, which binds only within ~2 mm of the dock and notches the input
                            # there: round 23's rung's command followed the notch, 1785 -> 612 -> 1800 N; round 26)
smooth_temporal: 0.0        # >= 0: CAPS's temporal weight lambda_T (Mysore et al. 2021): the actor's loss gains lambda_T x the
                            # mean |clip(mu(s_t)) - clip(mu(s_t+1))| over consecutive states of an episode, the deterministic
                            # command's step [action units, F_max / 2 = 900 N each] (wsr_ppo/algos/smoothness.py). On the
                            # policy's mean only: reward, exploration and critics untouched. 0: off (the paper); not with residual.
                            # Measured on round 23's safe-docking rung at 0.1 and 1.0 (conf/ladder_safe_round24.yaml, _round25.yaml):
                            # it did not bring the force within the force-quality target
smooth_temporal_power: 1    # 1: the step's size |.| (CAPS) | 2: its square (the action-rate penalty of legged-robot RL): on a
                            # monotone ramp |.| sums to the drop however steep, the square prefers a gentler ramp (round 27)
smooth_temporal_neighbours: live  # live: the mean network runs over the states and the states they reached, both with
                            # gradient | frozen: each state's mean against its two neighbours' in the episode, frozen at the
                            # update's start (the rollout policy's): the same gradient an epoch sums at the update's start,
                            # the pass over half the rows; but it charges a shift of the mean the live term is blind to, and
                            # anchors the mean to the rollout policy's: round 28's probes docked at 1.64-1.67 x, above the
                            # envelope (conf/ladder_safe_round28.yaml). Measured, not used
# Conventions of CleanRL / Stable-Baselines3 (conf/algo/cleanrl.yaml sets them, for the matched
# validation of make validate); the values here are the paper trainer's own:
adv_norm_scope: batch       # batch: normalise the advantages once over the batch | minibatch: per minibatch
grad_clip: per_network      # per_network: clip each network's gradient norm (two optimisers, Table 4)
                            # | joint: one norm over both networks (one optimiser, as CleanRL/SB3)
vf_coef: 1.0                # weight of the value loss (with two optimisers it only matters for joint clipping)
adv_norm_std: population    # population: the std the advantages are divided by (Algorithm 1 line 17 does not say
                            # which; this trainer's own) | unbiased: torch's n - 1 std (CleanRL, SB3)
value_clip: max             # with clip_value: max of clipped and unclipped squared errors (PPO2, CleanRL)
                            # | clipped_prediction: the clipped prediction only (SB3's clip_range_vf)
ortho_init: true            # orthogonal weights (gain sqrt 2, 0.01 on the policy head, 1 on the value head), zero
                            # biases (CleanRL, SB3's default) | false: PyTorch's default init (SB3's ortho_init=False)
