"""Typed, validated parameters of the arresting-gear simulator.

The values live in ``conf/env/<preset>.yaml`` (each with its source or reason); this module
only says what each one *is* (type, unit, allowed range) and refuses anything else with an
error that names the offending key, before any simulation work starts.

``EnvParams`` is frozen and nested by subsystem. Every physical float can be perturbed per
episode by its dotted name (``"friction.mu_s"``); see :data:`PERTURBABLE` and ``envs.scenarios``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Mapping

from omegaconf import OmegaConf

CONF_ENV_DIR = Path(__file__).resolve().parent.parent / "conf" / "env"


class ConfigError(ValueError):
    """A configuration value is invalid; the message names the key."""


# --------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class UUVParams:
    """The vehicle. mass [kg]."""

    mass: float


@dataclass(frozen=True)
class HydroParams:
    """Propulsion minus hydrodynamic resistance, H(v) [N], positive outward (+x).

    mode: ``towing`` -- H = F_P + b - c (u_w + v)|u_w + v|, the UUV holding station in a
          relative water flow u_w (paper 5.1); ``literal`` -- H = F_P - c v|v|.
    thrust F_P [N]; rel_water_speed u_w [m/s]; drag_coeff c [N s^2/m^2] (None: derived as
    F_P / u_w^2, so that thrust balances drag at v = 0 in towing mode); bias b [N] (towing only).
    """

    mode: str
    thrust: float
    rel_water_speed: float
    drag_coeff: float | None
    bias: float


@dataclass(frozen=True)
class GeometryParams:
    """Two-pulley cable geometry. half_span L [m]: half the distance between payout points."""

    half_span: float


@dataclass(frozen=True)
class FrictionParams:
    """Capstan friction at the bell-shaped outlet with a Stribeck coefficient.

    mu(w) = mu_c + (mu_s - mu_c) exp(-(|w|/v_s)^delta) + viscous |w|, w the cable slip speed [m/s].
    mu_s, mu_c [-]; v_s [m/s]; delta [-]; viscous [s/m]; wrap_angle phi [rad].
    """

    mu_s: float
    mu_c: float
    v_s: float
    delta: float
    viscous: float
    wrap_angle: float


@dataclass(frozen=True)
class DriveParams:
    """Valve-controlled hydraulic motor and winch, one per cable leg.

    model: ``hydraulic`` (spool lag + pressure dynamics) or ``ideal`` (drive force = command).
    force_max F_max [N]: command force at action +1. D_m [m^3/rad]; eta_m [-]; K_q [m^3/(s A)];
    K_c [m^3/(s Pa)] (valve flow-pressure coefficient); C_tm [m^3/(s Pa)] (motor leakage);
    V_t [m^3]; beta_e [Pa]; tau_v [s]; drum_radius [m]; supply_pressure [Pa]; current_max [A].
    """

    model: str
    force_max: float
    D_m: float
    eta_m: float
    K_q: float
    K_c: float
    C_tm: float
    V_t: float
    beta_e: float
    tau_v: float
    drum_radius: float
    supply_pressure: float
    current_max: float


@dataclass(frozen=True)
class RewardParams:
    """Hybrid reward of paper 4.2 (Table 1). Lengths [m], speeds [m/s], a_p [m/s^2]."""

    k1: float
    k2: float
    a_p: float
    v_min: float
    v_max: float
    k3: float
    gamma: float
    x_max: float
    k4: float
    use_base: bool
    use_pbrs: bool
    use_terminal: bool
    pbrs_terminal: str  # "state": Phi of the terminal state (paper); "zero": Phi = 0 there
    # what position the |x| penalty and the potential read: "x" (paper) or "stop_point", the rest
    # position if the cable went slack now (envs.braking, nominal constants; beyond the paper)
    penalty_position: str = "x"
    pbrs_position: str = "x"
    # extra penalty per metre past the dock (< 0) of the position the k1 penalty reads (beyond the paper; 0 = off)
    k_overshoot: float = 0.0
    # "envelope": the reward's stop point is computed with the approach speed capped at v_limit(x), so
    # speed above the envelope buys no stop-point reward (beyond the paper; "none" = off)
    stop_speed_cap: str = "none"
    # aim point [m] of the stop-point reading: the k1 penalty, the overshoot penalty and the potential read
    # x_s - stop_aim, so the reward's target is stop_aim short of the dock, inside the success box (beyond
    # the paper; 0 = the dock itself)
    stop_aim: float = 0.0
    # the per-step cost info["cost"] = max(0, |v| - v_limit(x) + cost_margin) / cost_unit (Safety-Gymnasium's
    # convention: a cost per step beside the reward); cost_unit [m/s] per cost unit, cost_margin [m/s]
    cost_unit: float = 0.001
    cost_margin: float = 0.0


@dataclass(frozen=True)
class EpisodeParams:
    """Start, time step and end of an episode. dt [s]; x [m]; v [m/s]."""

    dt: float
    max_steps: int
    x0: float
    v0: float
    success_x_tol: float
    success_v_tol: float
    safe_x_min: float
    safe_x_max: float
    safe_v_max: float
    substeps: int
    terminate_on_success: bool = True  # False: run on after docking (to see whether it stays docked)


@dataclass(frozen=True)
class ScenarioParams:
    """Per-episode draws (paper 5.3). x0_range [m], v0_range [m/s]: half-widths of uniform
    draws around episode.x0, v0; perturb: dotted name -> relative half-width r (the value is
    multiplied by U(1-r, 1+r)); thrust: ``independent`` or ``tied`` (thrust := c u_w^2);
    tied_share: with thrust ``independent``, the probability that an episode's thrust is tied instead
    (a training mixture of the two plant families; 0 = off, no extra draw).
    What the controller measures and when its command acts (envs.sensors, off at 0): x_noise [m]
    and v_noise [m/s] reading noise (standard deviations), x_drift [m/s] half-width of the
    per-episode drift rate of the x reading, sensor_latency and command_delay [steps]."""

    x0_range: float
    v0_range: float
    perturb: Mapping[str, float] = field(default_factory=dict)
    thrust: str = "independent"
    # "envelope": plants that cannot dock inside the velocity envelope (envs.scenarios.dockable_in_envelope)
    # are drawn again (beyond the paper; a training switch of the safe_docking probes; "all" = off)
    feasible: str = "all"
    tied_share: float = 0.0
    x_noise: float = 0.0
    v_noise: float = 0.0
    x_drift: float = 0.0
    sensor_latency: int = 0
    command_delay: int = 0


@dataclass(frozen=True)
class EnvParams:
    uuv: UUVParams
    hydro: HydroParams
    geometry: GeometryParams
    friction: FrictionParams
    drive: DriveParams
    reward: RewardParams
    episode: EpisodeParams
    scenario: ScenarioParams

    def __post_init__(self) -> None:
        validate(self)

    # ---------------------------------------------------------------- convenience
    @property
    def drag_coeff(self) -> float:
        """The drag coefficient in use [N s^2/m^2] (derived when the config leaves it null)."""
        h = self.hydro
        return h.drag_coeff if h.drag_coeff is not None else h.thrust / h.rel_water_speed**2

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def replace(self, **dotted: Any) -> "EnvParams":
        """A copy with values changed by dotted name: ``p.replace(**{"friction.mu_s": 0.4})``."""
        d = self.to_dict()
        for key, value in dotted.items():
            section, _, name = key.partition(".")
            if section not in d or name not in d[section]:
                raise ConfigError(f"env.{key}: unknown parameter")
            d[section][name] = value
        return from_dict(d)

    def get(self, dotted: str) -> Any:
        section, _, name = dotted.partition(".")
        return getattr(getattr(self, section), name)


_SECTIONS = {f.name: f.type for f in fields(EnvParams)}
_SECTION_CLASSES = {
    "uuv": UUVParams,
    "hydro": HydroParams,
    "geometry": GeometryParams,
    "friction": FrictionParams,
    "drive": DriveParams,
    "reward": RewardParams,
    "episode": EpisodeParams,
    "scenario": ScenarioParams,
}

#: Physical floats that may be perturbed per episode (dotted names).
PERTURBABLE: tuple[str, ...] = (
    "uuv.mass",
    "hydro.thrust", "hydro.rel_water_speed", "hydro.drag_coeff", "hydro.bias",
    "geometry.half_span",
    "friction.mu_s", "friction.mu_c", "friction.v_s", "friction.delta", "friction.viscous",
    "friction.wrap_angle",
    "drive.D_m", "drive.eta_m", "drive.K_q", "drive.K_c", "drive.C_tm", "drive.V_t",
    "drive.beta_e", "drive.tau_v", "drive.drum_radius",
)


# --------------------------------------------------------------------------- building
def _coerce(key: str, value: Any, typ: Any) -> Any:
    """Check and convert one leaf value to its declared type, naming the key on failure."""
    typ = str(typ)
    if typ == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"env.{key}: expected true/false, got {value!r}")
        return value
    if typ == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"env.{key}: expected an integer, got {value!r}")
        return value
    if typ == "str":
        if not isinstance(value, str):
            raise ConfigError(f"env.{key}: expected a string, got {value!r}")
        return value
    if typ in ("float", "float | None"):
        if value is None and typ == "float | None":
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"env.{key}: expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(f"env.{key}: must be finite, got {value!r}")
        return value
    if typ.startswith("Mapping"):
        if value is None:
            return {}
        if not isinstance(value, Mapping):
            raise ConfigError(f"env.{key}: expected a mapping, got {value!r}")
        return {str(k): _coerce(f"{key}.{k}", v, "float") for k, v in value.items()}
    raise TypeError(f"unhandled type {typ} for {key}")  # programming error


def from_dict(d: Mapping[str, Any]) -> EnvParams:
    """Build validated parameters from a nested mapping (e.g. a Hydra ``cfg.env``)."""
    d = {k: v for k, v in dict(d).items() if k not in ("defaults", "name")}
    unknown = set(d) - set(_SECTION_CLASSES)
    if unknown:
        raise ConfigError(f"env.{sorted(unknown)[0]}: unknown section (known: {sorted(_SECTION_CLASSES)})")
    sections = {}
    for name, cls in _SECTION_CLASSES.items():
        raw = d.get(name)
        if raw is None:
            raise ConfigError(f"env.{name}: missing section")
        raw = dict(raw)
        flds = {f.name: f for f in fields(cls)}
        extra = set(raw) - set(flds)
        if extra:
            raise ConfigError(f"env.{name}.{sorted(extra)[0]}: unknown key (known: {sorted(flds)})")
        kwargs = {}
        for fname, f in flds.items():
            if fname not in raw:
                if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
                    continue
                raise ConfigError(f"env.{name}.{fname}: missing")
            kwargs[fname] = _coerce(f"{name}.{fname}", raw[fname], f.type)
        sections[name] = cls(**kwargs)
    return EnvParams(**sections)


def _deep_merge(base: dict, over: Mapping) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), dict) else v
    return out


def preset_dict(name: str) -> dict[str, Any]:
    """The raw mapping of ``conf/env/<name>.yaml``, with its ``defaults: [other]`` resolved
    the way Hydra resolves them inside one group (base first, then this file)."""
    path = CONF_ENV_DIR / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in CONF_ENV_DIR.glob("*.yaml"))
        raise ConfigError(f"env: unknown preset {name!r} (known: {known})")
    raw = OmegaConf.to_container(OmegaConf.load(path)) or {}  # Hydra's YAML rules (1e9 is a float)
    merged: dict[str, Any] = {}
    for item in raw.pop("defaults", []) or []:
        if item != "_self_":
            merged = _deep_merge(merged, preset_dict(item))
    return _deep_merge(merged, raw)


def load_preset(name: str = "towing", **overrides: Any) -> EnvParams:
    """Validated parameters of a preset, with optional dotted overrides."""
    p = from_dict(preset_dict(name))
    return p.replace(**overrides) if overrides else p


# --------------------------------------------------------------------------- validation
def _require(cond: bool, key: str, msg: str) -> None:
    if not cond:
        raise ConfigError(f"env.{key}: {msg}")


def validate(p: EnvParams) -> None:
    """Physical and logical consistency; raises ConfigError naming the first bad key."""
    pos = [
        ("uuv.mass", p.uuv.mass), ("hydro.rel_water_speed", p.hydro.rel_water_speed),
        ("geometry.half_span", p.geometry.half_span), ("friction.v_s", p.friction.v_s),
        ("friction.delta", p.friction.delta), ("friction.wrap_angle", p.friction.wrap_angle),
        ("drive.force_max", p.drive.force_max), ("drive.D_m", p.drive.D_m), ("drive.eta_m", p.drive.eta_m),
        ("drive.K_q", p.drive.K_q), ("drive.V_t", p.drive.V_t), ("drive.beta_e", p.drive.beta_e),
        ("drive.tau_v", p.drive.tau_v), ("drive.drum_radius", p.drive.drum_radius),
        ("drive.supply_pressure", p.drive.supply_pressure), ("drive.current_max", p.drive.current_max),
        ("reward.a_p", p.reward.a_p), ("reward.v_min", p.reward.v_min), ("reward.v_max", p.reward.v_max),
        ("reward.x_max", p.reward.x_max), ("reward.cost_unit", p.reward.cost_unit), ("episode.dt", p.episode.dt),
        ("episode.success_x_tol", p.episode.success_x_tol), ("episode.success_v_tol", p.episode.success_v_tol),
        ("episode.safe_v_max", p.episode.safe_v_max),
    ]
    for key, val in pos:
        _require(val > 0, key, f"must be > 0, got {val}")
    nonneg = [
        ("hydro.thrust", p.hydro.thrust), ("friction.mu_c", p.friction.mu_c),
        ("friction.viscous", p.friction.viscous), ("drive.K_c", p.drive.K_c), ("drive.C_tm", p.drive.C_tm),
        ("reward.k1", p.reward.k1), ("reward.k2", p.reward.k2), ("reward.k3", p.reward.k3),
        ("reward.k4", p.reward.k4), ("reward.k_overshoot", p.reward.k_overshoot), ("reward.cost_margin", p.reward.cost_margin),
        ("scenario.x0_range", p.scenario.x0_range),
        ("scenario.v0_range", p.scenario.v0_range),
        ("scenario.x_noise", p.scenario.x_noise), ("scenario.v_noise", p.scenario.v_noise),
        ("scenario.x_drift", p.scenario.x_drift), ("scenario.sensor_latency", p.scenario.sensor_latency),
        ("scenario.command_delay", p.scenario.command_delay),
    ]
    for key, val in nonneg:
        _require(val >= 0, key, f"must be >= 0, got {val}")
    _require(p.hydro.mode in ("towing", "literal"), "hydro.mode", f"must be 'towing' or 'literal', got {p.hydro.mode!r}")
    _require(p.hydro.drag_coeff is None or p.hydro.drag_coeff > 0, "hydro.drag_coeff", f"must be > 0 or null, got {p.hydro.drag_coeff}")
    _require(p.friction.mu_s >= p.friction.mu_c, "friction.mu_s",
             f"static friction must be >= Coulomb friction (mu_c = {p.friction.mu_c}), got {p.friction.mu_s}")
    _require(p.drive.model in ("hydraulic", "ideal"), "drive.model", f"must be 'hydraulic' or 'ideal', got {p.drive.model!r}")
    _require(p.drive.eta_m <= 1.0, "drive.eta_m", f"an efficiency must be <= 1, got {p.drive.eta_m}")
    _require(p.drive.K_c + p.drive.C_tm > 0, "drive.K_c", "K_c + C_tm must be > 0 (a pressure pole is needed)")
    _require(0 < p.reward.gamma <= 1.0, "reward.gamma", f"must be in (0, 1], got {p.reward.gamma}")
    _require(p.reward.v_min <= p.reward.v_max, "reward.v_min", f"must be <= reward.v_max ({p.reward.v_max})")
    _require(p.reward.pbrs_terminal in ("state", "zero"), "reward.pbrs_terminal", f"must be 'state' or 'zero', got {p.reward.pbrs_terminal!r}")
    for key in ("penalty_position", "pbrs_position"):
        val = getattr(p.reward, key)
        _require(val in ("x", "stop_point"), f"reward.{key}", f"must be 'x' or 'stop_point', got {val!r}")
        _require(val == "x" or p.hydro.mode == "towing", f"reward.{key}", "stop_point needs hydro.mode: towing (the literal thrust never lets the UUV coast to rest)")
    _require(p.reward.stop_speed_cap in ("none", "envelope"), "reward.stop_speed_cap", f"must be 'none' or 'envelope', got {p.reward.stop_speed_cap!r}")
    _require(0.0 <= p.reward.stop_aim < p.episode.success_x_tol, "reward.stop_aim",
             f"must be in [0, episode.success_x_tol = {p.episode.success_x_tol}) m (an aim inside the success box), got {p.reward.stop_aim}")
    _require(p.reward.stop_aim == 0.0 or "stop_point" in (p.reward.penalty_position, p.reward.pbrs_position), "reward.stop_aim",
             "is the aim of the stop-point reading: it needs reward.penalty_position or reward.pbrs_position: stop_point")
    e = p.episode
    _require(e.max_steps >= 1, "episode.max_steps", f"must be >= 1, got {e.max_steps}")
    _require(e.substeps >= 1, "episode.substeps", f"must be >= 1, got {e.substeps}")
    _require(e.safe_x_min < 0 < e.safe_x_max, "episode.safe_x_min", f"the safe range [{e.safe_x_min}, {e.safe_x_max}] must contain the dock x = 0")
    s = p.scenario
    lo, hi = e.x0 - s.x0_range, e.x0 + s.x0_range
    _require(e.safe_x_min < lo and hi < e.safe_x_max, "episode.x0", f"initial positions [{lo}, {hi}] must lie inside the safe range")
    _require(abs(e.v0) + s.v0_range < e.safe_v_max, "episode.v0", "initial speeds must lie inside the safe range")
    _require(s.thrust in ("independent", "tied"), "scenario.thrust", f"must be 'independent' or 'tied', got {s.thrust!r}")
    _require(0.0 <= s.tied_share <= 1.0, "scenario.tied_share", f"must be in [0, 1], got {s.tied_share}")
    _require(s.tied_share == 0.0 or s.thrust == "independent", "scenario.tied_share",
             f"with scenario.thrust: tied every episode's thrust is tied already; set 0, got {s.tied_share}")
    _require(s.feasible in ("all", "envelope"), "scenario.feasible", f"must be 'all' or 'envelope', got {s.feasible!r}")
    for name, r in s.perturb.items():
        _require(name in PERTURBABLE, f"scenario.perturb.{name}", f"not a perturbable parameter (known: {list(PERTURBABLE)})")
        _require(0 <= r < 1, f"scenario.perturb.{name}", f"relative half-width must be in [0, 1), got {r}")
