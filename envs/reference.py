"""A slow, independent fine-step reference of the same continuous-time model (one environment).

Used only to check the batched simulator's discretisation: classical RK4 on the full state
(x, v, x_v, P_L) with step ``h_fine``, the cable speed entering the hydraulics continuously
(the batched simulator holds it per step), and stick/slip decided at every fine step. The
valve current is the digital inner loop's, held over each control step dt exactly as in the
batched simulator: it is part of the system, not of the integrator.
"""

from __future__ import annotations

import math

import numpy as np

from envs.params import EnvParams


def simulate(p: EnvParams, forces, x0: float | None = None, v0: float = 0.0, h_fine: float = 1e-3):
    """Integrate under a sequence of command forces [N], one per control step.
    Returns arrays x [m], v [m/s] at the end of each control step."""
    d, f, hy = p.drive, p.friction, p.hydro
    m, L = p.uuv.mass, p.geometry.half_span
    c_drag, u_w, towing = p.drag_coeff, hy.rel_water_speed, hy.mode == "towing"
    K_ce = d.K_c + d.C_tm
    hydraulic = d.model == "hydraulic"
    k_s = math.exp(f.mu_s * f.wrap_angle)

    def hydro(v):
        u = u_w + v if towing else v
        return hy.thrust + (hy.bias if towing else 0.0) - c_drag * u * abs(u)

    def mu(w):
        return f.mu_c + (f.mu_s - f.mu_c) * math.exp(-((abs(w) / f.v_s) ** f.delta)) + f.viscous * abs(w)

    def f_drive(P, F_cmd):
        return max(d.eta_m * d.D_m * P / d.drum_radius, 0.0) if hydraulic else F_cmd

    def deriv(s, i, F_cmd, slip_dir):
        x, v, xv, P = s
        g = x / math.sqrt(L * L + x * x)
        w = -g * v
        Fd = f_drive(P, F_cmd)
        # slip_dir: sign of w fixed over the fine step (0: stuck, v held at 0)
        T = Fd * math.exp(-slip_dir * mu(w) * f.wrap_angle)
        a = 0.0 if slip_dir == 0 else (hydro(v) - 2.0 * g * T) / m
        dxv = (i - xv) / d.tau_v
        dP = 4.0 * d.beta_e / d.V_t * (d.K_q * xv - K_ce * P - d.D_m * w / d.drum_radius)
        return (v if slip_dir != 0 else 0.0, a, dxv if hydraulic else 0.0, dP if hydraulic else 0.0)

    x = p.episode.x0 if x0 is None else x0
    s = [x, v0, 0.0, 0.0]
    n_fine = int(round(p.episode.dt / h_fine))
    xs, vs = [], []
    for F_cmd in forces:
        g0 = s[0] / math.sqrt(L * L + s[0] ** 2)
        w0 = -g0 * s[1]
        p_ref = F_cmd * d.drum_radius / (d.eta_m * d.D_m)
        i = min(max((K_ce * p_ref + d.D_m / d.drum_radius * w0) / d.K_q, -d.current_max), d.current_max)
        for _ in range(n_fine):
            x, v = s[0], s[1]
            g = x / math.sqrt(L * L + x * x)
            if v == 0.0:
                Fd = f_drive(s[3], F_cmd)
                H0 = hydro(0.0)
                f_lo, f_hi = H0 - 2 * g * Fd / k_s, H0 - 2 * g * Fd * k_s
                if f_lo * f_hi <= 0.0:
                    slip_dir = 0
                else:
                    slip_dir = -int(np.sign(g * np.sign(f_lo)))  # w = -g v
            else:
                slip_dir = int(np.sign(-g * v))
            k1 = deriv(s, i, F_cmd, slip_dir)
            k2 = deriv([a + 0.5 * h_fine * b for a, b in zip(s, k1)], i, F_cmd, slip_dir)
            k3 = deriv([a + 0.5 * h_fine * b for a, b in zip(s, k2)], i, F_cmd, slip_dir)
            k4 = deriv([a + h_fine * b for a, b in zip(s, k3)], i, F_cmd, slip_dir)
            new = [a + h_fine / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4)]
            if v != 0.0 and new[1] * v <= 0.0:  # came to rest inside the fine step
                new[1] = 0.0
            new[3] = min(max(new[3], -d.supply_pressure), d.supply_pressure)
            s = new
        xs.append(s[0])
        vs.append(s[1])
    return np.array(xs), np.array(vs)
