# @package env.scenario
# Paper 5.3, robustness to the initial position: x0 uniform in 2.5 +- 0.2 m (Fig 16a,b).
x0_range: 0.2               # m
v0_range: 0.0               # m/s
perturb: {}
thrust: independent
