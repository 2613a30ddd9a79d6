# @package env.scenario
# Paper 5.3, compound perturbation: "+-10% on friction, drag and system constants" (Fig 16e,f).
# The paper does not list the constants; we draw every friction constant, the drag coefficient
# and the thrust (independently: the reading that the UUV's propulsion is its own constant), the
# vehicle mass and the valve/motor constants, each uniformly in [0.9, 1.1] x nominal. The cable
# geometry (L, our choice) and the reward are not perturbed. compound_tied.yaml is the other
# reading: thrust tied to the perturbed drag (station keeping, F_P = c u_w^2).
x0_range: 0.0
v0_range: 0.0
thrust: independent
perturb:
  friction.mu_s: 0.1
  friction.mu_c: 0.1
  friction.v_s: 0.1
  friction.wrap_angle: 0.1
  hydro.drag_coeff: 0.1
  hydro.thrust: 0.1
  uuv.mass: 0.1
  drive.K_q: 0.1
  drive.K_c: 0.1
  drive.D_m: 0.1
  drive.V_t: 0.1
  drive.beta_e: 0.1
  drive.tau_v: 0.1
