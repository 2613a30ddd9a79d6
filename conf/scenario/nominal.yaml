# @package env.scenario
# No draws: every episode starts at x0 = 2.5 m at rest with the nominal constants (paper 5.1).
x0_range: 0.0               # m
v0_range: 0.0               # m/s
perturb: {}
thrust: independent
