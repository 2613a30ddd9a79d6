# @package env.scenario
# Beyond the paper (issue 24): the nominal plant measured by sensors with noise. Each draw is
# one noise stream (envs/sensors.py; white, Gaussian, one pair per 0.1 s reading).
# x: the cable payout from an absolute encoder on the 0.5 m drum (4096 counts/rev = 0.77 mm a
# count, quantisation sd 0.22 mm), mapped to x through the cable geometry, plus the hook's play
# and the cable's elastic stretch under 0.4-1.6 kN: 2 mm sd, about 10x the quantisation alone.
# v: the speed from the encoder's count differences over 0.1 s (sd sqrt(2) x 0.22 mm / 0.1 s =
# 3.1 mm/s) through a ~1 s low-pass: ~1 mm/s sd (2% of the 0.05 m/s envelope; the filter's lag
# is what sensor_latency.yaml models).
x0_range: 0.0               # m
v0_range: 0.0               # m/s
perturb: {}
thrust: independent
x_noise: 0.002              # m
v_noise: 0.001              # m/s
x_drift: 0.0
sensor_latency: 0
command_delay: 0
