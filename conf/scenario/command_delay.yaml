# @package env.scenario
# Beyond the paper (issue 24): the nominal plant with the force command reaching the valve 2
# steps (0.2 s) after it is issued: a PLC cycle and the valve amplifier's dead time. The spool's
# own lag (drive.tau_v = 0.01 s) is in the plant already. Deterministic (one draw says all).
defaults:
  - sensor_noise
x_noise: 0.0                # m
v_noise: 0.0                # m/s
command_delay: 2            # steps (0.2 s)
