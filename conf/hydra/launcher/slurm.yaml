# Optional (pip install -e '.[launchers]'): submit each job of a multirun to SLURM.
# python experiments/train.py -m hydra/launcher=slurm seed=0,1,2,3,4 hydra.launcher.partition=<p>
defaults:
  - submitit_slurm
timeout_min: 60
cpus_per_task: 2
mem_gb: 4
nodes: 1
tasks_per_node: 1
