# experiments/train.py: one WSR-E-PPO training run (paper 4.3, Algorithm 1).
#   python experiments/train.py                                  # Table 4 run, in-process rollouts
#   python experiments/train.py experiment=smoke                 # seconds, for tests
#   python experiments/train.py algo=no_pbrs seed=3              # an ablation
#   python experiments/train.py -m seed=0,1,2,3,4                # a seed sweep (multirun)
#   python experiments/train.py resume=outputs/train/<run>       # continue a killed run
# Groups: env/ (simulator preset), algo/ (PPO variant), rollout/ (backend), experiment/ (named
# runs that override any of the above), hparams_search/ (Optuna searches), hydra/launcher/
# (where a multirun's jobs run: joblib here, submitit locally or on SLURM, Ray).
defaults:
  - _self_
  - env: towing
  - scenario: nominal       # per-episode draws of paper 5.3 (conf/scenario/), into env.scenario
  - algo: wsr_e_ppo
  - rollout: in_process
  - experiment: null
  - hparams_search: null    # a search (conf/hparams_search/): Hydra's Optuna sweeper over this config
  - override hydra/job_logging: none

seed: 0                     # fixes init, action noise, minibatch order and scenario draws
total_episodes: 4200        # Table 4 (= 140 iterations of algo.batch_episodes = 30)
total_steps: null           # env.kind gym only (experiment=gym): the budget in env steps
run_dir: null               # null: the Hydra run dir (experiments/train.py) or outputs/train/<time>
resume: null                # a run directory: continue it from checkpoints/last.pt with its saved config
# When run_dir already holds a run: error (default), resume it (its saved config wins), or skip
# it if it finished (summary.json) and resume it otherwise: re-entrant sweeps (make reproduce).
if_exists: error
checkpoint_every: 10        # iterations between checkpoints (and always at the end)
torch_threads: 1            # intra-op threads. 2 made the update only ~7% faster here (small nets), and
                            # they would compete with rollout workers for the 2 cores
# PPO only: 2 runs the critics' epochs of each update in a second process, concurrently with the
# actor's and the next rollout (wsr_ppo/algos/critic_process.py): bitwise the same run, 0.71x the update's time
# (experiment=safe_docking, two critics: 0.87x the training time of critics waited for in each iteration)
# (make bench; for a critic process to pay, the machine must have a free core: two jobs at once on
# the 2 cores, each with 2, trained 600 episodes in 36 s against 34 s with 1). 1: one process.
update_processes: 2
progress: true              # tqdm bar: episodes, batch return, success rate
onnx: false                 # also export policy.onnx at the end (needs the export extra)
# A search's objective (conf/hparams_search/): the deterministic policy is also run, at the end, on
# these validation draws (summary.json "validation"), and experiments/train.py returns the summary
# key optimized_metric names (e.g. validation.docked_in_envelope) to the sweeper. Null: neither.
validation: null            # {scenario, episodes, seed, horizon_s, rest_v_tol}: never the held-out seed
optimized_metric: null

eval:                       # run at the end of training on the training env's scenario
  episodes: 100             # deterministic and stochastic policy, each over this many episodes
  seed: 12345               # scenario draws and action noise of the evaluation (held out from training)

# Hydra writes its .hydra/ (config, overrides) into the directory the run really uses: resume=,
# else run_dir=, else the time-stamped default; a job of a multirun with its own run_dir= too
# (resolvers in wsr_ppo/run/cli.py). No train.log: the console lines are the run's log (job_logging none).
hydra:
  run:
    dir: ${wsr.usable:${wsr.first:${resume},${run_dir},outputs/train/${algo.name}/${now:%Y-%m-%d_%H-%M-%S}_seed${seed}}}
  sweep:
    dir: multirun/train/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${wsr.usable:${wsr.first:${wsr.abs:${resume}},${wsr.abs:${run_dir}},${hydra.job.num}_${algo.name}_seed${seed}}}
  output_subdir: ${wsr.first:${wsr.unless:${resume},.hydra},.hydra/resumed}
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
    report:                 # multirun_report.csv: every job's status, the failed ones named
      _target_: wsr_ppo.run.sweep.MultirunReport
