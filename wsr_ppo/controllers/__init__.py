"""Classical controllers of the comparison (paper 5.5) and the time-optimal bound.

Every controller has one interface, the one ``envs.closed_loop.run`` drives:
    controller.reset(n)              before an episode of n environments (stateful ones clear)
    controller(x, v) -> force [N]    state arrays (n,) in, command forces (n,) out
    controller(x, v, pull)           with ``reads_pull`` true (a load cell): + the arresting force [N] of the last step
Parameters may be arrays broadcastable to (n,), so a whole tuning grid runs as one batch.

  constant.ConstantTension   a fixed command force (the passive winch)
  kedt_pid.KEDTPID           kinetic-energy-decay velocity reference tracked by a PID (ref. [19])
  envelope.EnvelopeTracking  the strong reference: the time-optimal braking curve, model feedforward
  envelope_load_cell.EnvelopeLoadCell   the same with a load cell: the braking curve of the measured plant
  envelope_load_cell.EnvelopeLoadCellFit  the same reading the push at the dock speed from a fit (push_fit)
  time_optimal               the lower bound on recovery time (not a controller)
"""

from __future__ import annotations

from envs.params import ConfigError, EnvParams
from wsr_ppo.controllers.constant import ConstantTension
from wsr_ppo.controllers.envelope import EnvelopeTracking
from wsr_ppo.controllers.envelope_load_cell import EnvelopeLoadCell, EnvelopeLoadCellFit
from wsr_ppo.controllers.kedt_pid import KEDTPID

KINDS = {"constant": ConstantTension, "kedt_pid": KEDTPID, "envelope": EnvelopeTracking, "envelope_load_cell": EnvelopeLoadCell,
         "envelope_load_cell_fit": EnvelopeLoadCellFit}


def make(spec: dict, params: EnvParams, name: str = "controller"):
    """A controller from a config mapping ``{kind: ..., <parameters>}`` (conf/compare.yaml)."""
    cls, spec = check(spec, name)
    return cls(params, **{k: float(v) for k, v in spec.items()})


def check(spec: dict, name: str = "controller"):
    """(class, parameters) of a config mapping ``{kind: ..., <parameters>}``, validated without building
    the controller; ConfigError names the first bad key under ``name``."""
    if not isinstance(spec, dict):
        raise ConfigError(f"{name}: expected a mapping {{kind: ..., <parameters>}}, got {spec!r}")
    spec = dict(spec)
    kind = spec.pop("kind", None)
    if kind not in KINDS:
        raise ConfigError(f"{name}.kind: must be one of {sorted(KINDS)}, got {kind!r}")
    cls = KINDS[kind]
    known = set(cls.PARAMS)
    unknown = sorted(set(spec) - known)
    if unknown:
        raise ConfigError(f"{name}.{unknown[0]}: unknown parameter of {kind} (known: {sorted(known)})")
    for key, value in spec.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{name}.{key}: expected a number, got {value!r}")
        check, meaning = cls.PARAMS[key]
        if not check(value):
            raise ConfigError(f"{name}.{key}: must be {meaning}, got {value!r}")
    return cls, spec


__all__ = ["ConstantTension", "EnvelopeLoadCell", "EnvelopeLoadCellFit", "EnvelopeTracking", "KEDTPID", "KINDS", "check", "make"]
