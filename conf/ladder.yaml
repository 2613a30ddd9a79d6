# experiments/ladder.py: from the paper's configuration to a learned controller that docks, one
# change at a time (make ladder; docs/reproduction.md, "The docking ladder").
#   python experiments/ladder.py                   # train what is missing (2 at a time), evaluate, tabulate
#   python experiments/ladder.py stage=evaluate    # only evaluate the finished runs
#   python experiments/ladder.py stage=train hydra/launcher=slurm hydra.launcher.partition=<p>   # the trainings on a cluster
# The trainings are one Hydra multirun of this script (stage=train job=<variant>_seed<k>,...),
# launched by stage=train through the launcher named on the command line (default: joblib, two at
# a time; conf/hydra/launcher/); its multirun_report.csv is rewritten as the jobs start and end.
# The rungs are cumulative: a rung trains with the overrides of every rung above it plus its own
# (a rung with `base: <rung>` branches: that rung's overrides plus its own).
# The last rung is experiment=docking (tests/test_docking.py checks that they compose to the same
# config). Probes are the other variants tried while choosing, kept with their full overrides so
# that the choice can be checked: nothing that was run is left out of variants.csv.
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

stage: all                  # all | train | evaluate
runs_dir: outputs/ladder    # <name>_seed<k>/ (ignored by git)
out_dir: docs/results/docking
job: null                   # one training of the multirun that stage=train launches (set by it, not by hand)
seeds: [0, 1, 2, 3, 4]      # training seeds of every rung
stochastic_episodes: 100    # nominal episodes of the stochastic policy per run
stochastic_seed: 1          # its action noise
robustness:                 # held out: no training iteration and no choice of the ladder used these draws
  episodes: 200             # per scenario and run
  seed: 20261212            # the draws of docs/results/reproduce (Fig 16)
  scenarios: [initial_position, initial_velocity, compound, compound_tied]
horizon_s: null             # evaluation horizon [s]; null: the training episode's 100 s (this ladder's results)
rest_v_tol: null            # m/s: docked also needs |v| below it at the end; null: not (this ladder's results)
validation: null            # draws that choices are made on (conf/ladder_safe.yaml); stage=validation evaluates only those
classical: false            # true: the classical controllers of conf/compare.yaml on the same held-out draws
export: {}                  # stage=export: {rung: name}: its seeds' final actors -> policies/<name>_seed<k>.pt, .ts
# Issue 19's held-out set, fixed in its own commit before any safe-docking variant was trained:
# 1000 distinct plant draws per scenario (the same draws for every policy and training seed),
# never used for a choice. Choices are made on the validation draws (a separate seed, committed
# with their results in variants.csv).
heldout:
  seed: 20261216
  episodes: 1000

rungs:
  - name: paper_3000
    change: "Table 4 as is, at the ladder's budget of 3000 episodes (at the paper's 4200: 0/5, docs/results/reproduce)"
    overrides: [experiment=paper, total_episodes=3000]
  - name: stop_penalty
    change: "k1 penalty on the stop point, k1 abs(x_s) instead of k1 abs(x) (env.reward.penalty_position)"
    overrides: [env.reward.penalty_position=stop_point]
  - name: stop_potential
    change: "PBRS potential of the stop point (env.reward.pbrs_position)"
    overrides: [env.reward.pbrs_position=stop_point]
  - name: run_on_docked
    change: "episodes run on after docking, k4 paid per step in the box: 3 = 150 (1 - gamma), so docked for good is worth Table 1's 150"
    overrides: [env.episode.terminate_on_success=false, env.reward.k4=3.0]
  - name: no_entropy
    change: "no entropy bonus (algo.ent_coef = 0)"
    overrides: [algo.ent_coef=0.0]
  - name: overshoot_penalty
    change: "+ 20 per metre of stop point past the dock (env.reward.k_overshoot)"
    overrides: [env.reward.k_overshoot=20.0]
  - name: domain_randomization
    change: "trained on the compound +-10% draws (scenario=compound)"
    overrides: [scenario=compound]
  - name: stop_point_feature
    change: "the stop point x_s / x_max as a third input of both networks (algo.features): = experiment=docking"
    overrides: [algo.features=stop_point]

probes:                     # seeds and full overrides of everything else that was trained
  - name: probe_all4_4200
    change: "stop-point penalty + potential, run on after docking (k4 = 3), no entropy; 4200 episodes"
    seeds: [0]
    overrides: [experiment=paper, env.reward.penalty_position=stop_point, env.reward.pbrs_position=stop_point,
                env.episode.terminate_on_success=false, algo.ent_coef=0.0, env.reward.k4=3.0]
  - name: probe_all4_gamma0995_4200
    change: "as probe_all4_4200 with gamma = 0.995 (both) and k4 = 0.75 = 150 (1 - gamma)"
    seeds: [0]
    overrides: [experiment=paper, env.reward.penalty_position=stop_point, env.reward.pbrs_position=stop_point,
                env.episode.terminate_on_success=false, algo.ent_coef=0.0, env.reward.k4=0.75, algo.gamma=0.995, env.reward.gamma=0.995]
  - name: probe_all4_dr
    change: "probe_all4 at 3000 episodes, trained on the compound draws"
    seeds: [0]
    overrides: [experiment=paper, env.reward.penalty_position=stop_point, env.reward.pbrs_position=stop_point,
                env.episode.terminate_on_success=false, algo.ent_coef=0.0, env.reward.k4=3.0, total_episodes=3000, scenario=compound]
  - name: probe_all4_anneal
    change: "probe_all4 at 3000 episodes with learning-rate annealing (algo.anneal_lr)"
    seeds: [0]
    overrides: [experiment=paper, env.reward.penalty_position=stop_point, env.reward.pbrs_position=stop_point,
                env.episode.terminate_on_success=false, algo.ent_coef=0.0, env.reward.k4=3.0, total_episodes=3000, algo.anneal_lr=true]

# the results go to out_dir (committed): Hydra writes nothing of its own there
  # Three more probes, run with seed 0 while choosing, had exactly the configs of rungs above and
  # are those rungs' seed-0 runs (training is deterministic: the same config and seed give the same
  # run): overshoot_penalty (nominal), domain_randomization, stop_point_feature.
  - name: probe_overshoot_dr_anneal
    change: "probe_overshoot_dr with learning-rate annealing (algo.anneal_lr)"
    seeds: [0]
    overrides: [experiment=paper, env.reward.penalty_position=stop_point, env.reward.pbrs_position=stop_point,
                env.episode.terminate_on_success=false, algo.ent_coef=0.0, env.reward.k4=3.0, total_episodes=3000, env.reward.k_overshoot=20.0,
                scenario=compound, algo.anneal_lr=true]
# Not listed because they never finished: two runs with the overshoot penalty read on the true x
# instead of the stop point (one with the feature), stopped after a few iterations when that code
# variant was dropped in favour of the stop-point reading above; nothing of them was evaluated.

hydra:
  run:
    dir: ${out_dir}
  sweep:                    # the training multirun: its report, console and one (empty) folder per job
    dir: ${runs_dir}/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${job}
  output_subdir: null
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
    report:                 # multirun_report.csv (wsr_ppo/run/sweep.py)
      _target_: wsr_ppo.run.sweep.MultirunReport
