# @package env.scenario
# Beyond the paper (issue 24): the compound +-10% plant draws (compound.yaml) measured and
# actuated as in sensors.yaml. The training distribution of the ladder's rung `sensors`
# (conf/ladder_safe.yaml), and a held-out scenario of its own.
defaults:
  - compound
x_noise: 0.002              # m
v_noise: 0.001              # m/s
x_drift: 2.5e-4             # m/s
sensor_latency: 2           # steps
command_delay: 2            # steps
