"""Valve-controlled hydraulic motor and winch (paper 3.1, Fig 4), one per cable leg.

States: spool position x_v (in amperes of spool current: k_v = 1 is folded into K_q) and load
pressure P_L [Pa]. With the linearised load flow Q_L = K_q x_v - K_c P_L and the motor's
continuity equation (motor leakage C_tm, total volume V_t, bulk modulus beta_e):

    tau_v dx_v/dt = i - x_v
    (V_t / 4 beta_e) dP_L/dt = K_q x_v - (K_c + C_tm) P_L - D_m w / r_d

w [m/s] is the cable speed at the drum (reel-in positive, drum speed w / r_d [rad/s]). The
drum is kinematically tied to the 450 t UUV through the inextensible cable, so the motor's own
inertia, damping and stiffness (J_t, B_m, G of the paper) are negligible beside the vehicle's
and are not integrated. The drive force on the cable at the drum is F_d = eta_m D_m P_L / r_d.

The system is linear and triangular, so over a step h with the current i and the cable speed w
held (zero-order hold) its exact solution is closed-form: this *is* the matrix exponential,
precomputed once per episode as a handful of coefficients (no substeps are needed for the
168 1/s pressure pole). The relief valve clips P_L to +-supply_pressure.

The inner force loop is a static inversion designed on the *nominal* constants: the current
that holds the commanded pressure against leakage plus the flow the moving drum takes,
i = (K_ce P_ref + D_m w / r_d) / K_q, P_ref = F_cmd r_d / (eta_m D_m), clipped to +-current_max.
With perturbed plant constants it is no longer exact, as on a real winch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class HydraulicZOH:
    """Exact zero-order-hold coefficients of the spool/pressure system over a step h.

    With e_x = x_v0 - i and P_ss = (K_q i - D_m w / r_d) / K_ce:
        x_v(h)  = i + e_x E1
        P(h)    = P_ss + (P0 - P_ss) E2 + e_x G
        mean P  = P_ss + (P0 - P_ss) M2 + e_x Gm      (average over [0, h])
    """

    E1: np.ndarray
    E2: np.ndarray
    G: np.ndarray
    M2: np.ndarray
    Gm: np.ndarray
    q_gain: np.ndarray  # K_q / K_ce [Pa/A]
    w_gain: np.ndarray  # D_m / (r_d K_ce) [Pa s/m]

    @classmethod
    def build(cls, h, tau_v, K_q, K_ce, V_t, beta_e, D_m, drum_radius) -> "HydraulicZOH":
        """Coefficients for step h [s] (arrays or floats of plant constants, SI units)."""
        a1 = 1.0 / np.asarray(tau_v, dtype=float)              # spool pole [1/s]
        a2 = 4.0 * beta_e * K_ce / V_t                         # pressure pole [1/s]
        c = 4.0 * beta_e * K_q / V_t                           # [Pa/(A s)]
        E1, E2 = np.exp(-a1 * h), np.exp(-a2 * h)
        M1, M2 = (1.0 - E1) / (a1 * h), (1.0 - E2) / (a2 * h)
        da = a2 - a1
        close = np.abs(da) < 1e-9 * np.maximum(a1, a2)
        safe = np.where(close, 1.0, da)
        # limits for a1 == a2 = a:  c h e^{-ah}  and  c (1 - e^{-ah}(1 + ah)) / (a^2 h)
        G = np.where(close, c * h * E2, c * (E1 - E2) / safe)
        Gm = np.where(close, c * (1.0 - E2 * (1.0 + a2 * h)) / (a2 * a2 * h), c * (M1 - M2) / safe)
        return cls(E1=E1, E2=E2, G=G, M2=M2, Gm=Gm, q_gain=K_q / K_ce, w_gain=D_m / (drum_radius * K_ce))

    def step(self, x_v, P, i, w, p_max):
        """Advance by h with held current i [A] and cable speed w [m/s].
        Returns (x_v, P, mean P) after the step, pressures clipped to +-p_max [Pa]."""
        e_x = x_v - i
        P_ss = self.q_gain * i - self.w_gain * w
        dP = P - P_ss
        P_mean = P_ss + dP * self.M2 + e_x * self.Gm
        P_new = P_ss + dP * self.E2 + e_x * self.G
        x_v_new = i + e_x * self.E1
        return x_v_new, np.clip(P_new, -p_max, p_max), np.clip(P_mean, -p_max, p_max)


def valve_current(force_cmd, w, K_q, K_ce, D_m, eta_m, drum_radius, current_max):
    """Inner-loop current [A] for a commanded drive force [N] at cable speed w [m/s]
    (nominal constants). Static inversion of the steady pressure, clipped to +-current_max."""
    p_ref = force_cmd * (drum_radius / (eta_m * D_m))
    i = (K_ce * p_ref + (D_m / drum_radius) * w) / K_q
    return np.clip(i, -current_max, current_max)


def drive_force(P, D_m, eta_m, drum_radius):
    """Force the motor puts on the cable at the drum [N] for load pressure P [Pa]."""
    return (eta_m * D_m / drum_radius) * P


def steady_pressure(i, w, K_q, K_ce, D_m, drum_radius):
    """Steady load pressure [Pa] for a held current i [A] and cable speed w [m/s]."""
    return (K_q * i - D_m * w / drum_radius) / K_ce
