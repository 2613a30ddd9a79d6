# @package env.scenario
# The compound perturbation with the thrust tied to the perturbed drag (F_P := c u_w^2: the
# UUV's propulsion is what holds station in the relative flow, paper 5.1), so H(0) = b stays.
defaults:
  - compound
thrust: tied
