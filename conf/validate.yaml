# experiments/validate.py (make validate): our PPO and Stable-Baselines3's PPO with matched
# settings, the same budget and seeds, on standard Gymnasium tasks. Each task's hyperparameters
# are written once here and mapped onto both (ours: experiment=gym overrides; SB3: PPO kwargs).
#   python experiments/validate.py                       # every task, both algorithms, every task's seeds
#   python experiments/validate.py tasks=[pendulum]      # one task
#   python experiments/validate.py hydra/launcher=slurm hydra.launcher.partition=<p>   # the trainings on a cluster
#   python experiments/validate.py stage=collect         # only the tables and figures, from the committed runs
# Re-entrant across sessions: each finished run's small results (summary.json, curve.csv) are
# written to out_dir/runs/<task>/<algo>_seed<k>/ (committed) as it ends, and a run found there is
# never trained again; a killed run of ours resumes from outputs/. The trainings are one Hydra
# multirun (job=<task>/<algo>_seed<k>,...) through the launcher named on the command line (default:
# joblib, two at a time), task by task in the order of `tasks`, seed by seed, ours then SB3's, so
# that a stopped job leaves whole seed pairs: every table is consistent, partial ones say so.
runs_dir: outputs/validate                # trained runs (ignored by git)
out_dir: docs/results/validation          # runs/, runs.csv, table.md, equivalence.md, aggregate.md, learning_curves.csv, figures
stage: all                                # all: train what is missing, then collect | collect: only tables and figures
                                          # | timing: each side alone, one run after another, timing_steps each -> timing.csv
timing_steps: 40960                       # stage=timing: env steps per run (10 iterations of Pendulum's 4 x 1024, 20 of Hopper's 2048)
seeds: null                               # null: each task's own `seeds`; a list (e.g. [0]) replaces them for every task
algos: [ours, sb3]
job: null                                 # one training of the multirun validate.py launches (set by it, not by hand)
tasks: [pendulum, pendulum_sb3_actions, mountaincar, mountaincar_explore, hopper, halfcheetah]
eval_episodes: 10                         # deterministic episodes after training, seeds eval_seed + k
eval_seed: 12345
curve_bins: 40                            # learning curves: mean training return per bin of env steps (AUC: their mean)
# The equivalence test, fixed before the runs of issue 23 (commit history): two one-sided paired
# t-tests (TOST, statsmodels' ttost_paired; seeds paired by the env's reset seed) of ours - SB3's
# on the final deterministic return and on the area under the learning curve, with the margin
# +-margin x |SB3's mean| of that measure; equivalent when the TOST p-value < alpha (= the 90%
# interval of the mean difference inside the margin). Only tasks with `tost: true` and all their
# seed pairs done get a verdict.
equivalence:
  margin: 0.10
  alpha: 0.05
bootstrap:                                # rliable: stratified bootstrap intervals of IQM and P(ours > SB3)
  reps: 2000
  seed: 20261216

task_settings:
  pendulum:
    # rl-baselines3-zoo hyperparams/ppo.yml "Pendulum-v1" without gSDE (use_sde, sde_sample_freq
    # dropped: gSDE is not implemented here), at 2x its 100k budget.
    id: Pendulum-v1
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    tost: true
    ortho_init: true
    total_steps: 200000
    num_envs: 4
    num_steps: 1024
    minibatch_size: 64                    # SB3 default batch_size
    update_epochs: 10
    gamma: 0.9
    gae_lambda: 0.95
    lr: 1.0e-3
    anneal_lr: false
    clip_coef: 0.2
    clip_value: null
    ent_coef: 0.0
    vf_coef: 0.5                          # SB3 default
    max_grad_norm: 0.5
    normalize: false
    log_std_init: 0.0                     # of the action in the env's units (SB3 acts in them)
    hidden: [64, 64]
    published:
      value: -172.2
      spread: 104.2
      what: "rl-zoo PPO, 100k steps with gSDE, 1 run: mean +- std over 750 evaluation episodes"
      source: "DLR-RM/rl-baselines3-zoo benchmark.md (commit 0088472)"
  pendulum_sb3_actions:
    # A diagnostic, not one of the tasks fixed before the runs: added after 4 of pendulum's 10 pairs
    # had been seen (ours 12.6 below SB3's, the 90% interval [-29.7, 4.4] beyond the margin 16.5), to
    # measure one candidate cause. Ours acts in Pendulum's units, clipped to +-2 (SB3's convention,
    # env.action_map: clip; pendulum maps [-1, 1] onto +-2, so a step of the mean's weights moves the
    # torque twice as far), with SB3's sigma (log_std_init 0, no -ln 2 shift). Paired with pendulum's
    # SB3 runs (sb3_from: the same settings and seeds, not trained again). Its verdict does not replace pendulum's.
    base: pendulum
    label: "Pendulum-v1, ours acting in env units (diagnostic)"
    action_map: clip
    sb3_from: pendulum
  mountaincar:
    # rl-baselines3-zoo hyperparams/ppo.yml "MountainCarContinuous-v0" without gSDE. Its
    # log_std_init -3.29 was tuned for gSDE's exploration matrix; as a plain Gaussian std it gives
    # sigma = 0.037, which rarely reaches the flag: a hard exploration test for both. rl-zoo's
    # ortho_init: False (PyTorch's default init) on both sides (V13). No verdict, 3 seeds: fixed before
    # the runs as degenerate (the 3-seed table, with orthogonal init: both ~0, a margin of +-0.001);
    # with ortho_init False both reach the flag in 2 of 3 seeds (bimodal: a mean test says nothing).
    id: MountainCarContinuous-v0
    seeds: [0, 1, 2]
    tost: false
    ortho_init: false
    total_steps: 20000
    num_envs: 1
    num_steps: 8
    minibatch_size: 256                   # > the 8-step batch: SB3 then uses the whole batch
    update_epochs: 10
    gamma: 0.9999
    gae_lambda: 0.9
    lr: 7.77e-5
    anneal_lr: false
    clip_coef: 0.1
    clip_value: null
    ent_coef: 0.00429
    vf_coef: 0.19
    max_grad_norm: 5.0
    normalize: true
    log_std_init: -3.29
    hidden: [64, 64]
    published:
      value: 88.3
      spread: 2.6
      what: "rl-zoo PPO, 20k steps with gSDE, 1 run: mean +- std over 633 evaluation episodes"
      source: "DLR-RM/rl-baselines3-zoo benchmark.md (commit 0088472)"
  mountaincar_explore:
    # The same task and settings with sigma = 1 (log_std_init 0, the SB3 default): does exploration
    # alone decide the outcome, and do the two implementations then still agree? Not a published setting.
    label: "MountainCarContinuous-v0, sigma = 1"   # optional: the name in the table and figure (default: id)
    id: MountainCarContinuous-v0
    seeds: [0, 1, 2]
    tost: false                           # bimodal outcomes (the flag found or not): no mean to test
    ortho_init: false
    total_steps: 20000
    num_envs: 1
    num_steps: 8
    minibatch_size: 256
    update_epochs: 10
    gamma: 0.9999
    gae_lambda: 0.9
    lr: 7.77e-5
    anneal_lr: false
    clip_coef: 0.1
    clip_value: null
    ent_coef: 0.00429
    vf_coef: 0.19
    max_grad_norm: 5.0
    normalize: true
    log_std_init: 0.0
    hidden: [64, 64]
    published:
      value: 88.3
      spread: 2.6
      what: "rl-zoo PPO, 20k steps with gSDE (log_std_init -3.29), 1 run: mean +- std over 633 evaluation episodes"
      source: "DLR-RM/rl-baselines3-zoo benchmark.md (commit 0088472)"
  hopper:
    # CleanRL ppo_continuous_action.py defaults (Hopper-v4 in its benchmark; v5 here).
    id: Hopper-v5
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    tost: true
    ortho_init: true
    total_steps: 1000000
    num_envs: 1
    num_steps: 2048
    minibatch_size: 64
    update_epochs: 10
    gamma: 0.99
    gae_lambda: 0.95
    lr: 3.0e-4
    anneal_lr: true
    clip_coef: 0.2
    clip_value: 0.2                       # CleanRL clip_vloss
    ent_coef: 0.0
    vf_coef: 0.25                         # CleanRL's 0.5 x 0.5 (V - R)^2; SB3 gets the same 0.25
    max_grad_norm: 0.5
    normalize: true
    log_std_init: 0.0
    hidden: [64, 64]
    published:
      value: 2382.9
      spread: 271.7
      what: "CleanRL ppo_continuous_action, Hopper-v4, 1M steps: mean +- std over seeds of the final episodic return"
      source: "docs.cleanrl.dev/rl-algorithms/ppo/ (openrlbenchmark tag pr-424)"
  halfcheetah:
    # CleanRL ppo_continuous_action.py defaults, as Hopper (HalfCheetah-v4 in its benchmark; v5 here).
    id: HalfCheetah-v5
    seeds: [0, 1, 2, 3, 4]
    tost: true
    ortho_init: true
    total_steps: 1000000
    num_envs: 1
    num_steps: 2048
    minibatch_size: 64
    update_epochs: 10
    gamma: 0.99
    gae_lambda: 0.95
    lr: 3.0e-4
    anneal_lr: true
    clip_coef: 0.2
    clip_value: 0.2
    ent_coef: 0.0
    vf_coef: 0.25
    max_grad_norm: 0.5
    normalize: true
    log_std_init: 0.0
    hidden: [64, 64]
    published:
      value: 1442.6
      spread: 46.0
      what: "CleanRL ppo_continuous_action, HalfCheetah-v4, 1M steps: mean +- std over seeds of the final episodic return"
      source: "docs.cleanrl.dev/rl-algorithms/ppo/ (openrlbenchmark tag pr-424)"

hydra:
  run:
    dir: ${wsr.scratch:validate}
  sweep:                                  # the training multirun: report, console, an (empty) folder per job
    dir: ${runs_dir}/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${job}
  output_subdir: null
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
    report:                               # multirun_report.csv (wsr_ppo/run/sweep.py)
      _target_: wsr_ppo.run.sweep.MultirunReport
defaults:
  - _self_
  - override hydra/job_logging: none
