# experiment=safe_docking's algorithm (PPO-Lagrangian, conf/algo/safe_docking.yaml) started from a
# behaviour-cloned copy of a classical controller (algo.pretrain, wsr_ppo/algos/pretrain.py): the
# safe-docking ladder's seventh round (conf/ladder_safe_round7.yaml). The teacher reads the same load
# cell as the actor (the probes set algo.history_pull), so the actor can copy it; PPO then trades
# from there between the hybrid reward and the envelope's cost.
defaults:
  - safe_docking
name: safe_docking_cloned
pretrain:
  # conf/compare.yaml's envelope_tracking_load_cell_robust_feasible, tuned on the tuning draws (seed 31415)
  # only (docs/results/tuning/robust_envelope_tracking_load_cell_feasible.csv, trial 165): 100% of them
  # docked inside the envelope, 1.153 x the bound on them. Copied here (the run's config defines the run).
  teacher:
    kind: envelope_load_cell
    margin: 0.8278771591029189
    k: 0.6019947224721641   # 1/s
    window: 40              # steps (4 s): the actors' window too (algo.history=40)
  # The cloning's settings were chosen on a development check, not on the validation draws: 60 compound
  # draws of seed 777 and the nominal plant, seed 0's actor (2026-12-18; sigma 0.22): 300 episodes with 20
  # passes in minibatches of 1024 at 1e-3 cloned to an MSE of 0.018 but took 117 s (the regressions ~35 s a
  # network); 240 episodes, 8 passes of 512 at 3e-3: the same MSE (0.017, the critic's 184 against the
  # returns' std of ~110^2) in 61 s. That clone docks the nominal plant inside the envelope at 1.18 x the
  # bound (the teacher 1.17) and 78% of the 60 compound draws inside it (the teacher 87%).
  episodes: 240             # teacher episodes (~1000 steps each): 8 PPO iterations' worth, taken from PPO's 4200
  epochs: 8                 # passes over the samples (each network)
  minibatch: 512            # samples
  lr: 3.0e-3                # Adam
  noise: null               # action units; null: the actor's initial sigma exp(log_std_init) (DART)
