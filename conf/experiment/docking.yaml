# @package _global_
# Beyond the paper: a learned controller that docks (docs/reproduction.md, "The docking ladder";
# experiments/ladder.py measures the changes below one rung at a time). Same PPO, networks
# (Table 2) and hyperparameters (Table 4) as the paper run; what changes is what the agent is told:
#   python experiments/train.py experiment=docking seed=0      # 3.6 min alone on 2 cores
defaults:
  - override /scenario: compound   # domain randomisation: every training episode draws the compound
                                   # +-10% plant of paper 5.3 (conf/scenario/compound.yaml)
  - override /algo: docking        # no entropy bonus, the stop-point network input (conf/algo/docking.yaml)
total_episodes: 3000        # 100 iterations of 30 (the paper's 4200 are not needed: docs/results/docking)
env:
  reward:
    # The braking decision comes ~50 s before docking (the coast from 0.05 m/s to rest takes
    # ~76 s and 1.36 m, envs/braking.py), beyond the 5 s horizon of gamma = 0.98. Reading the
    # stop point x_s (where the UUV would rest if the cable went slack now) instead of x makes
    # its consequence immediate: coasting leaves x_s unchanged, pulling too hard moves it past
    # the dock at once.
    penalty_position: stop_point   # k1 |x_s| instead of k1 |x| (deviation from Table 1)
    pbrs_position: stop_point      # Phi(x_s) instead of Phi(x) (still potential-based, gamma = 0.98)
    k_overshoot: 20.0              # + 20 per metre of x_s past the dock: overshoot is paid for before it happens
    k4: 3.0                        # paid per step in the success box: 150 (1 - gamma), so docked for
                                   # good is worth Table 1's one-off 150 (deviation from Table 1)
  episode:
    terminate_on_success: false    # episodes run on after docking, so the policy learns to stay docked
