# experiments/frontier.py: the robust frontier of controllers that see only (x, v) on the compound
# draws (wsr_ppo/analysis/frontier.py), with every controller of the robustness table placed on it.
#   python experiments/frontier.py        # = make frontier (after make robustness) -> docs/results/safe_docking/frontier.*
defaults:
  - robustness               # the same held-out draws, horizon, classical controllers and learned groups
  - _self_

out_dir: docs/results/safe_docking
plants: compound             # the scenario whose plants are compared (one start): compound or compound_tied
                             # (not `scenario`: that name is the config group conf/scenario/)
robustness_csv: docs/results/robustness/robustness.csv   # where each controller's compound rate is read (make robustness)
# target shares q of the plants whose dock-crossing curve is kept (the pointwise (1 - q) quantile)
shares: [0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.875, 0.9, 0.91, 0.92]
grid: 2000                   # positions of the dock-crossing curves between the start and the dock
