"""Post-arrest retrieval of a 450 t UUV by a hydraulic arresting gear: the batched simulator.

Description
    A UUV hooked on the arresting cable at its maximum run-out (x0 = 2.5 m, at rest) must be
    towed back to the dock (x = 0) and stopped there. Two cable legs, each reeled by a
    valve-controlled hydraulic winch and slipping over a bell-shaped outlet with capstan +
    Stribeck friction, pull the hook; the UUV's own propulsion and the hydrodynamic resistance
    act along x. See docs/model.md for the equations and every parameter.

State (per environment): x [m], v [m/s], spool x_v [A], load pressure P_L [Pa].
    x > 0 on the run-out side, dock at x = 0; v > 0 moving away from the dock.

Observation: Box(2,) float32, [x / x_max, v / v_max] (paper 5.1; x_max = 2.5 m, v_max = 0.05 m/s),
    unbounded: the step that leaves the safe range reports the state reached past it. With the
    sensor switches of ``scenario`` (envs/sensors.py: noise, drift, latency) it is the *measured*
    state ``x_meas``, ``v_meas``; the reward, the cost and the info keep the true state.

Action: Box(1,) in [-1, 1], the command force F_cmd = (a + 1) / 2 * F_max [N] (a cable cannot
    push, so -1 is zero force). Out-of-range actions are clipped; non-finite ones raise. With
    ``scenario.command_delay`` D > 0 the valve receives the command of D steps earlier (info
    "force_cmd" is the command the valve acts on).

Reward: paper 4.2, see envs/reward.py; per-term breakdown in info.

Cost: info["cost"], the excess of |v| over the velocity envelope per step [mm/s by default,
    reward.cost_unit] (Safety-Gymnasium's convention); a constrained agent (algo.constraint) reads it.

Starting state: x0 = 2.5 m, v0 = 0 (plus the scenario's draws), spool and pressure at rest.

Episode end: terminated on success (|x| < 0.1 m and |v| < 0.01 m/s; unless
    episode.terminate_on_success is false) or on leaving the safe range (episode.safe_x_min/max,
    safe_v_max); truncated after max_steps (1000 x 0.1 s).

Vector API: ``ArrestingGearVectorEnv`` follows gymnasium.vector.VectorEnv with all N
    environments stepped in NumPy array operations (no Python loop over environments).
    Autoreset mode SAME_STEP (default): a finished environment is reset inside the same
    ``step``; its last observation is in ``info["final_obs"]`` (mask ``info["_final_obs"]``)
    and its last info in ``info["final_info"]``. Mode DISABLED: finished environments are left
    as they are until ``reset(options={"reset_mask": mask})``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from envs import friction, geometry, hydraulics, hydrodynamics, reward, scenarios, sensors
from envs.braking import CoastModel
from envs.params import EnvParams, load_preset

#: per-step info keys (arrays of shape (N,)); units in docs/model.md
INFO_KEYS = (
    "x", "v", "force_cmd", "drive_force", "exit_tension", "arresting_force", "friction_force",
    "friction_power", "valve_current", "load_pressure", "success", "r_base", "r_pbrs", "r_final", "cost",
)


def _autoreset_mode(mode: AutoresetMode | str) -> AutoresetMode:
    if isinstance(mode, str):
        names = {"same_step": AutoresetMode.SAME_STEP, "disabled": AutoresetMode.DISABLED}
        mode = names.get(mode.lower()) or AutoresetMode(mode)
    if mode not in (AutoresetMode.SAME_STEP, AutoresetMode.DISABLED):
        raise ValueError(f"autoreset_mode {mode} is not supported; use SAME_STEP or DISABLED")
    return mode


def _params(params: EnvParams | str | None) -> EnvParams:
    if params is None:
        return load_preset("towing")
    if isinstance(params, str):
        return load_preset(params)
    if not isinstance(params, EnvParams):
        raise TypeError(f"params must be EnvParams, a preset name or None, got {type(params).__name__}")
    return params


class ArrestingGearVectorEnv(VectorEnv):
    """N arresting-gear simulations stepped together. See the module docstring."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        params: EnvParams | str | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
        env_index_offset: int = 0,
        render_mode: str | None = None,
    ):
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self.params = _params(params)
        self.autoreset_mode = _autoreset_mode(autoreset_mode)
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = render_mode
        self.env_index_offset = int(env_index_offset)
        p = self.params
        r, e = p.reward, p.episode

        # unbounded: the step that leaves the safe range reports the state past it (by up to one
        # step's travel), and the observation is not clipped (docs/reproduction.md, row 10)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=(2,), dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

        n = self.num_envs
        self.x = np.zeros(n)
        self.v = np.zeros(n)
        self.x_v = np.zeros(n)
        self.P = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)
        self._phi = np.zeros(n)
        self._h = e.dt / e.substeps
        # per-environment plant constants (perturbed per episode at reset), by dotted name
        self.values: dict[str, np.ndarray] = {k: np.full(n, v) for k, v in scenarios.nominal_values(p).items()}
        self._towing = p.hydro.mode == "towing"
        self._mu_s, self._k_s, self._H0, self._F_gain = (np.zeros(n) for _ in range(4))
        self._zoh = hydraulics.HydraulicZOH.build(self._h, *(np.ones(n) for _ in range(7)))
        self._refresh_derived(np.ones(n, dtype=bool))
        # nominal inner-loop constants (the controller does not know the perturbations)
        d = p.drive
        self._loop = dict(K_q=d.K_q, K_ce=d.K_c + d.C_tm, D_m=d.D_m, eta_m=d.eta_m, drum_radius=d.drum_radius, current_max=d.current_max)
        self._rngs = scenarios.env_generators(None, self._indices())
        self._sensors = sensors.Sensors(p.scenario, n, e.max_steps, e.dt) if sensors.active(p.scenario) else None
        self.x_meas, self.v_meas = self.x, self.v  # what the controller sees [m], [m/s]
        self._needs_reset = True
        reads_stop = "stop_point" in (r.penalty_position, r.pbrs_position)
        self._coast = CoastModel.nominal(p) if reads_stop else None  # the reward's stop point (nominal plant)

    # ------------------------------------------------------------------ setup helpers
    def _indices(self) -> np.ndarray:
        return np.arange(self.num_envs) + self.env_index_offset

    def _refresh_derived(self, mask: np.ndarray) -> None:
        """Recompute per-environment derived constants for the environments in mask."""
        V, m = self.values, mask
        # a perturbed mu_s below mu_c would turn the Stribeck peak into a dip: hold mu_s >= mu_c
        self._mu_s[m] = np.maximum(V["friction.mu_s"][m], V["friction.mu_c"][m])
        self._k_s[m] = np.exp(self._mu_s[m] * V["friction.wrap_angle"][m])  # stiction band half-width (ratio)
        self._H0[m] = hydrodynamics.net_hydro_force(0.0, V["hydro.thrust"][m], V["hydro.drag_coeff"][m], V["hydro.rel_water_speed"][m], V["hydro.bias"][m], self._towing)
        delta = V["friction.delta"]
        self._delta = 1.0 if np.all(delta == 1.0) else delta  # scalar 1.0: no pow in the hot path
        self._F_gain[m] = V["drive.eta_m"][m] * V["drive.D_m"][m] / V["drive.drum_radius"][m]
        K_ce = V["drive.K_c"][m] + V["drive.C_tm"][m]
        z = hydraulics.HydraulicZOH.build(self._h, V["drive.tau_v"][m], V["drive.K_q"][m], K_ce, V["drive.V_t"][m], V["drive.beta_e"][m], V["drive.D_m"][m], V["drive.drum_radius"][m])
        for name in ("E1", "E2", "G", "M2", "Gm", "q_gain", "w_gain"):
            getattr(self._zoh, name)[m] = getattr(z, name)

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset all environments, or those in ``options["reset_mask"]``.

        seed: re-seeds every environment's stream (SeedSequence(seed, spawn_key=(global index,))).
        options["state"]: optional {"x": array, "v": array} initial states overriding the draws
        for the environments reset.
        """
        options = options or {}
        if seed is not None:
            self._rngs = scenarios.env_generators(seed, self._indices())
        mask = options.get("reset_mask")
        mask = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if mask.shape != (self.num_envs,):
            raise ValueError(f"reset_mask must have shape ({self.num_envs},), got {mask.shape}")
        self._reset_envs(mask, options.get("state"))
        self._needs_reset = False
        return self._obs(), {}

    def _reset_envs(self, mask: np.ndarray, state: dict | None = None) -> None:
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        s = self.params.scenario
        perturbed = bool(s.perturb) or s.thrust == "tied" or s.tied_share > 0.0
        for i in idx:  # only at resets, never in the step
            x0, v0, vals = scenarios.draw_plant(self.params, self._rngs[i])
            self.x[i], self.v[i] = x0, v0
            if perturbed:
                for name, val in vals.items():
                    self.values[name][i] = val
        if perturbed:
            self._refresh_derived(mask)
        if state is not None:
            for key, arr in (("x", self.x), ("v", self.v)):
                if key in state:
                    arr[idx] = np.broadcast_to(np.asarray(state[key], dtype=float), (self.num_envs,))[idx]
        self.x_v[idx] = 0.0
        self.P[idx] = 0.0
        self.steps[idx] = 0
        if self._sensors is not None:
            self._sensors.reset(idx, self._rngs, self.x, self.v)
        r = self.params.reward
        x_pot = self._stop_point(self.x[idx], self.v[idx]) if r.pbrs_position == "stop_point" else self.x[idx]
        self._phi[idx] = reward.potential(x_pot, r)

    def _stop_point(self, x, v):
        """The reward's stop point [m] (nominal constants; speed capped at the envelope under
        ``reward.stop_speed_cap: envelope``), measured from the aim point ``reward.stop_aim``."""
        r = self.params.reward
        return self._coast.stop_point(x, v, reward.velocity_limit(x, r) if r.stop_speed_cap == "envelope" else None) - r.stop_aim

    def _obs(self) -> np.ndarray:
        """The normalised measured state; sets ``x_meas``, ``v_meas`` (the true state when no
        sensor switch is on)."""
        r = self.params.reward
        self.x_meas, self.v_meas = (self.x, self.v) if self._sensors is None else self._sensors.read(self.steps)
        return np.stack((self.x_meas / r.x_max, self.v_meas / r.v_max), axis=1).astype(np.float32)

    def step(self, actions):
        if self._needs_reset:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs)
        if not np.isfinite(a).all():
            bad = np.flatnonzero(~np.isfinite(a))
            raise ValueError(f"non-finite action in environments {bad[:10].tolist()}: {a[bad[:10]].tolist()}")
        p = self.params
        force_cmd = (np.clip(a, -1.0, 1.0) + 1.0) * (0.5 * p.drive.force_max)
        if self._sensors is not None:
            force_cmd = self._sensors.command(force_cmd)
        x_prev = self.x
        out = self._physics(force_cmd)
        self.steps += 1
        if self._sensors is not None:
            self._sensors.push(self.x, self.v)
        x, v = self.x, self.v
        e = p.episode
        success = (np.abs(x) < e.success_x_tol) & (np.abs(v) < e.success_v_tol)
        unsafe = (x < e.safe_x_min) | (x > e.safe_x_max) | (np.abs(v) > e.safe_v_max)
        terminated = (success & e.terminate_on_success) | unsafe
        truncated = (self.steps >= e.max_steps) & ~terminated
        x_stop = self._stop_point(x, v) if self._coast is not None else None
        excess = reward.envelope_excess(x, v, p.reward)  # read by the k2 penalty and by the cost
        r_base, r_pbrs, r_final, rew, self._phi = reward.reward_terms(self._phi, x, v, success, terminated, p.reward, x_stop, excess)
        info = dict(out, x=x, v=v, force_cmd=force_cmd, success=success,
                    r_base=r_base, r_pbrs=r_pbrs, r_final=r_final, cost=reward.envelope_cost(x, v, p.reward, excess))
        self._check_finite(x_prev, a)
        done = terminated | truncated
        obs = self._obs()
        if done.any():
            if self.autoreset_mode is AutoresetMode.SAME_STEP:
                info["final_obs"] = obs.copy()
                info["_final_obs"] = done
                info["final_info"] = {k: v_.copy() for k, v_ in info.items() if k in INFO_KEYS}
                # the info arrays alias the state: detach them before resetting in place
                self.x, self.v, self.P = self.x.copy(), self.v.copy(), self.P.copy()
                self._reset_envs(done)
                obs = self._obs()
        return obs, rew, terminated, truncated, info

    def _check_finite(self, x_prev, a) -> None:
        if not np.isfinite(self.x.sum() + self.v.sum() + self.P.sum()):
            bad = np.flatnonzero(~(np.isfinite(self.x) & np.isfinite(self.v) & np.isfinite(self.P)))
            i = int(bad[0])
            raise FloatingPointError(
                f"non-finite simulator state in environments {bad[:10].tolist()} at step {int(self.steps[i])}: "
                f"x={self.x[i]}, v={self.v[i]}, P_L={self.P[i]} (from x={x_prev[i]}, action={a[i]}); "
                f"parameters of env {i}: { {k: float(v[i]) for k, v in self.values.items()} }"
            )

    # ------------------------------------------------------------------ physics
    def _physics(self, force_cmd: np.ndarray) -> dict[str, np.ndarray]:
        """Advance x, v, x_v, P by dt under the command force [N]; returns step diagnostics."""
        p, V = self.params, self.values
        L = V["geometry.half_span"]
        hydraulic = p.drive.model == "hydraulic"
        x, v = self.x, self.v
        g = geometry.direction_cosine(x, L)
        w = -g * v  # cable speed, reel-in positive [m/s]
        # the digital inner loop samples the cable speed once per control step (ZOH current)
        current = hydraulics.valve_current(force_cmd, w, **self._loop) if hydraulic else np.zeros_like(x)
        f_arrest = 0.0
        for _ in range(p.episode.substeps):
            if hydraulic:
                self.x_v, self.P, P_mean = self._zoh.step(self.x_v, self.P, current, w, p.drive.supply_pressure)
                f_drive = np.maximum(self._F_gain * P_mean, 0.0)  # a cable cannot push: slack below 0
            else:
                f_drive = force_cmd
            x, v, tension, slip, f_sub = self._mechanics(x, v, g, w, f_drive, self._h)
            f_arrest = f_arrest + f_sub / p.episode.substeps
            g = geometry.direction_cosine(x, L)
            w = -g * v
        self.x, self.v = x, v
        fric = f_drive - tension
        return dict(
            drive_force=f_drive, exit_tension=tension, arresting_force=f_arrest,
            friction_force=fric, friction_power=fric * slip, valve_current=current,
            load_pressure=self.P if hydraulic else f_drive / self._F_gain,
        )

    def _mechanics(self, x, v, g, w, f_drive, h):
        """One step h of m dv/dt = H(v) - 2 g(x) T with capstan + Stribeck friction and true
        stiction; g = g(x), w = -g v the cable speed. The drive force [N] is held over the
        step. Returns (x, v, exit tension [N], slip speed [m/s] the friction law used, the
        arresting force 2 g T [N] the step applied, its step mean)."""
        V = self.values
        m = V["uuv.mass"]
        H = hydrodynamics.net_hydro_force(v, V["hydro.thrust"], V["hydro.drag_coeff"], V["hydro.rel_water_speed"], V["hydro.bias"], self._towing)
        # --- sliding: friction opposes the slip; exit tension by the capstan law
        # Heun (trapezoidal) in v with the slip direction of the step's start; the drive force
        # is the exact hydraulic mean over the step
        two_g = 2.0 * g
        t_slide = self._exit_tension(w, f_drive)
        a0 = (H - two_g * t_slide) / m
        v_pred = v + a0 * h
        g1 = geometry.direction_cosine(x + v * h, V["geometry.half_span"])
        H1 = hydrodynamics.net_hydro_force(v_pred, V["hydro.thrust"], V["hydro.drag_coeff"], V["hydro.rel_water_speed"], V["hydro.bias"], self._towing)
        t1 = self._exit_tension(np.copysign(g1 * v_pred, w), f_drive)  # slip speed at the predictor, direction held
        v_slide = v + 0.5 * h * (a0 + (H1 - 2.0 * g1 * t1) / m)
        f_arrest = 0.5 * (two_g * t_slide + 2.0 * g1 * t1)  # what the trapezoid applied
        t_slide = 0.5 * (t_slide + t1)
        x_new = x + 0.5 * (v + v_slide) * h
        # slip speed the friction law was applied at (sign of the step's start: a dock crossing
        # inside the step, where g changes sign, flips it only from the next step on)
        slip = np.copysign(0.5 * (np.abs(w) + np.abs(g1 * v_slide)), w)
        rest = np.flatnonzero(v * v_slide <= 0.0)  # at rest, or came to rest inside the step
        if rest.size == 0:  # the common case: everything slides through the whole step
            return x_new, v_slide, t_slide, slip, f_arrest
        # --- at rest (computed on those environments only): stick if the holding tension
        # T_req = H(0) / 2g lies in the band [F_d e^{-mu_s phi}, F_d e^{+mu_s phi}]
        vr, vs, gr, fd, k_s, H0 = v[rest], v_slide[rest], g[rest], f_drive[rest], self._k_s[rest], self._H0[rest]
        lo, hi = fd / k_s, fd * k_s
        f_lo, f_hi = H0 - 2.0 * gr * lo, H0 - 2.0 * gr * hi
        stick = f_lo * f_hi <= 0.0
        reel_in = gr * f_lo < 0.0  # breaking away toward the dock (sign(f_lo) = direction of motion)
        moving = vr != 0.0
        tau = np.where(moving, vr / np.where(moving, vr - vs, 1.0), 0.0)  # fraction of h to rest
        rem = (1.0 - tau) * h
        v_rest = np.where(stick, 0.0, np.where(reel_in, f_lo, f_hi) * (rem / m[rest]))
        t_hold = np.clip(H0 / np.where(gr == 0.0, np.inf, 2.0 * gr), lo, hi)
        x_new[rest] = x[rest] + 0.5 * (vr * tau * h + v_rest * rem)
        v_new = v_slide.copy()
        v_new[rest] = v_rest
        tension = t_slide.copy()
        tension[rest] = np.where(stick, t_hold, np.where(reel_in, lo, hi))
        slip[rest] = -gr * v_rest
        f_arrest = f_arrest.copy()  # the sliding part of the step (tau h), then held or breaking away
        f_arrest[rest] = tau * f_arrest[rest] + (1.0 - tau) * 2.0 * gr * tension[rest]
        return x_new, v_new, tension, slip, f_arrest

    def _exit_tension(self, w, f_drive):
        """Exit tension [N] of a slipping cable at slip speed w [m/s] (capstan + Stribeck)."""
        V = self.values
        mu = friction.stribeck_mu(w, self._mu_s, V["friction.mu_c"], V["friction.v_s"], self._delta, V["friction.viscous"])
        return f_drive * friction.capstan_ratio(w, mu, V["friction.wrap_angle"])


class ArrestingGearEnv(gym.Env):
    """The single Gymnasium environment: the batched simulator at N = 1 (no second copy of
    the equations). Same observation, action, reward and info (as scalars)."""

    metadata = {"render_modes": []}

    def __init__(self, params: EnvParams | str | None = None, render_mode: str | None = None):
        self._vec = ArrestingGearVectorEnv(1, params, autoreset_mode=AutoresetMode.DISABLED)
        self.params = self._vec.params
        self.observation_space = self._vec.single_observation_space
        self.action_space = self._vec.single_action_space
        self.render_mode = render_mode

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        obs, _ = self._vec.reset(seed=seed, options=options)
        return obs[0], {}

    def step(self, action):
        obs, rew, term, trunc, info = self._vec.step(np.asarray(action, dtype=np.float64).reshape(1, 1))
        return obs[0], float(rew[0]), bool(term[0]), bool(trunc[0]), {k: v[0].item() for k, v in info.items() if k in INFO_KEYS}
