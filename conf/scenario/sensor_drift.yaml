# @package env.scenario
# Beyond the paper (issue 24): the nominal plant with a slow bias of the x reading, b(t) = r t,
# the rate r drawn per episode in [-2.5e-4, 2.5e-4] m/s: up to 2 cm (a fifth of the 0.1 m
# docking box) after the ~80 s retrieval, as cable creep or slip on the drum would make it.
defaults:
  - sensor_noise
x_noise: 0.0                # m
v_noise: 0.0                # m/s
x_drift: 2.5e-4             # m/s
