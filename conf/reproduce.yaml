# experiments/reproduce.py: collect the reproduction runs (make reproduce trains them into
# runs_dir) into the small result files under out_dir that `make figures` plots.
#   python experiments/reproduce.py                 # -> docs/results/reproduce/
defaults:
  - env: towing
  - _self_
  - override hydra/job_logging: none

stage: all                  # all: collect the runs into out_dir | export: the policies of `export` -> policies/
runs_dir: outputs/runs      # <algo>_seed<k>/ and dr_wsr_e_ppo_seed<k>/, as make reproduce names them
out_dir: docs/results/reproduce
# trained agents: run-name prefix -> seeds (Fig 15 and the ablations over the same 5 seeds;
# SAC and domain randomisation over 3, each SAC run costing ~5 PPO runs here)
agents:
  wsr_e_ppo: [0, 1, 2, 3, 4]
  no_pbrs: [0, 1, 2, 3, 4]
  no_entropy: [0, 1, 2, 3, 4]
  vanilla_ppo: [0, 1, 2, 3, 4]
  sac: [0, 1, 2]
  dr_wsr_e_ppo: [0, 1, 2]
export:                    # stage=export: run-name prefix -> committed policy name (policies/<name>_seed<k>)
  wsr_e_ppo: paper
robustness:                 # Fig 16: Monte Carlo of paper 5.3 on held-out draws
  episodes: 200             # per scenario and policy
  seed: 20261212            # draws no training iteration uses (training: SeedSequence([seed, i]))
  scenarios: [initial_position, initial_velocity, compound, compound_tied]   # conf/scenario/

# the results go to out_dir (committed): Hydra writes nothing of its own there
hydra:
  run:
    dir: ${out_dir}
  output_subdir: null
  job:
    chdir: false
  callbacks:
    run_directory:          # a refused run takes back the folders Hydra made for it (wsr_ppo/run/cli.py)
      _target_: wsr_ppo.run.cli.RunDirectory
