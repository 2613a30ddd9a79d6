# @package env.scenario
# Beyond the paper (issue 24): the nominal plant, read 2 steps (0.2 s) late: the group delay of
# the speed estimator's filter plus one fieldbus/PLC cycle. Deterministic (one draw says all).
defaults:
  - sensor_noise
x_noise: 0.0                # m
v_noise: 0.0                # m/s
sensor_latency: 2           # steps (0.2 s)
