# @package env.scenario
# Paper 5.3, robustness to the initial velocity ("sudden ocean wave impacts"): v0 uniform in
# 0 +- 0.02 m/s (Fig 16c,d).
x0_range: 0.0               # m
v0_range: 0.02              # m/s
perturb: {}
thrust: independent
