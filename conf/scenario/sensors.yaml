# @package env.scenario
# Beyond the paper (issue 24): the nominal plant with all four sensor and actuator effects of
# sensor_noise, sensor_latency, command_delay and sensor_drift at once (values and reasons there).
defaults:
  - sensor_noise
x_drift: 2.5e-4             # m/s
sensor_latency: 2           # steps
command_delay: 2            # steps
