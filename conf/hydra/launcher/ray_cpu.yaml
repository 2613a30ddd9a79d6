# Optional (pip install -e '.[launchers]'): each job of a multirun as a Ray task, one CPU each.
# By default Ray starts on this machine (two jobs at a time on 2 cores); on a Ray cluster, the one
# override hydra.launcher.ray.init.address=<head>:6379 (or auto, from a node of the cluster).
#   python experiments/train.py -m hydra/launcher=ray_cpu seed=0,1,2,3,4
defaults:
  - ray
ray:
  init:
    address: null           # null: a local Ray instance for this sweep
    num_cpus: null          # null: every core of this machine (local instance only)
    include_dashboard: false
  remote:
    num_cpus: 1             # each job one CPU (rollout.num_workers=0, torch_threads=1); its critic process
                            # (update_processes: 2) shares it: 2 here, or update_processes=1, for a core each
