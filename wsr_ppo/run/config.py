"""Validation of a training config (conf/config.yaml and its groups) before any work starts.

``settings(cfg)`` checks every key's type and range and returns typed settings, or raises
``ConfigError`` whose message starts with the dotted key (``algo.clip_coef: ...``). Unknown keys
are refused too, so a typo in ``train(cfg)`` called without Hydra fails as loudly as on the
command line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Callable, Mapping

from omegaconf import DictConfig, OmegaConf

from envs.params import ConfigError, EnvParams, from_dict
from wsr_ppo.rollout.gym_env import VECTORIZATION, GymSettings
from wsr_ppo.rollout.history import ACCEL_SCALE
from wsr_ppo.algos.hyperparams import FEATURES, LAGRANGE_METHODS, PPOSettings, SACSettings

__all__ = ["ConfigError", "Settings", "settings", "to_container"]

_int = (int,)
_num = (int, float)


def _pos(v):
    return v > 0


def _nonneg(v):
    return v >= 0


def _unit(v):
    return 0 < v <= 1


# key: (allowed types, check or None, what the check means, may be null)
Spec = dict[str, tuple[tuple[type, ...], Callable[[Any], bool] | None, str, bool]]

TOP: Spec = {
    "seed": (_int, _nonneg, ">= 0", False),
    "total_episodes": (_int, _pos, ">= 1 (null for env.kind gym)", True),
    "total_steps": (_int, _pos, ">= 1 (env steps, env.kind gym; null for the arresting gear)", True),
    "run_dir": ((str,), None, "", True),
    "resume": ((str,), None, "", True),
    "if_exists": ((str,), lambda v: v in ("error", "resume", "skip"), "'error', 'resume' or 'skip'", False),
    "checkpoint_every": (_int, _pos, ">= 1 (iterations)", False),
    "torch_threads": (_int, _pos, ">= 1", False),
    "update_processes": (_int, lambda v: v in (1, 2), "1 or 2", False),
    "progress": ((bool,), None, "", False),
    "onnx": ((bool,), None, "", False),
    "validation": ((dict,), None, "", True),
    "optimized_metric": ((str,), bool, "a dotted key of the run's summary, e.g. validation.docked_in_envelope", True),
}
#: ``validation``: the draws a search's objective is measured on (wsr_ppo.analysis.compare.validation)
VALIDATION: Spec = {
    "scenario": ((str,), bool, "a scenario of conf/scenario/", False),
    "episodes": (_int, _pos, ">= 1 (distinct draws)", False),
    "seed": (_int, _nonneg, ">= 0 (never the held-out seed)", False),
    "horizon_s": (_num, _pos, "> 0 [s]", False),
    "rest_v_tol": (_num, _pos, "> 0 [m/s]", True),
}
#: the summary keys a search may optimise: the deterministic evaluation's, the validation draws'
OPTIMIZABLE = ("eval_deterministic.", "validation.")
_layers = ((list,), lambda v: len(v) >= 1 and all(isinstance(n, int) and n >= 1 for n in v), "a list of layer widths >= 1", False)
PPO_ALGO: Spec = {
    "name": ((str,), None, "", False),
    "kind": ((str,), None, "", False),
    "batch_episodes": (_int, _pos, ">= 1 (null for env.kind gym)", True),
    "gamma": (_num, _unit, "in (0, 1]", False),
    "gae_lambda": (_num, lambda v: 0 <= v <= 1, "in [0, 1]", False),
    "update_epochs": (_int, _pos, ">= 1", False),
    "num_minibatches": (_int, _pos, ">= 1", False),
    "clip_coef": (_num, lambda v: 0 < v < 1, "in (0, 1)", False),
    "ent_coef": (_num, _nonneg, ">= 0", False),
    "actor_lr": (_num, _pos, "> 0", False),
    "critic_lr": (_num, _pos, "> 0", False),
    "adam_eps": (_num, _pos, "> 0", False),
    "normalize_advantages": ((bool,), None, "", False),
    "clip_value": (_num, _pos, "> 0 or null", True),
    "max_grad_norm": (_num, _pos, "> 0 or null", True),
    "target_kl": (_num, _pos, "> 0 or null", True),
    "value_target": ((str,), lambda v: v in ("gae", "td"), "'gae' or 'td'", False),
    "log_std_init": (_num, None, "", False),
    "actor_hidden": _layers,
    "critic_hidden": _layers,
    "features": ((str,), lambda v: v in FEATURES, f"one of {list(FEATURES)} or null", True),
    "history": (_int, _nonneg, ">= 0 steps (0 or null: off)", True),
    "history_zero_init": ((bool,), None, "", False),
    "history_pull": ((bool,), None, "", False),
    "history_response": ((bool,), None, "", False),
    "history_pull_scale": (_num, _pos, "> 0 [m/s^2]", False),
    "anneal_lr": ((bool,), None, "", False),
    "adv_norm_scope": ((str,), lambda v: v in ("batch", "minibatch"), "'batch' or 'minibatch'", False),
    "grad_clip": ((str,), lambda v: v in ("per_network", "joint"), "'per_network' or 'joint'", False),
    "vf_coef": (_num, _pos, "> 0", False),
    "adv_norm_std": ((str,), lambda v: v in ("population", "unbiased"), "'population' or 'unbiased'", False),
    "value_clip": ((str,), lambda v: v in ("max", "clipped_prediction"), "'max' or 'clipped_prediction'", False),
    "ortho_init": ((bool,), None, "", False),
    "constraint": ((dict,), None, "", True),
    "pretrain": ((dict,), None, "", True),
    "residual": ((dict,), None, "", True),
    "saute": ((dict,), None, "", True),
    "told_push": ((bool,), None, "", False),
    "braking_curve": ((bool,), None, "", False),
    "braking_curve_box": ((str,), lambda v: v in ("zero", "exit", "exit_uncapped"), "'zero', 'exit' or 'exit_uncapped'", False),
    "smooth_temporal": (_num, _nonneg, ">= 0 (CAPS's temporal weight; 0: off)", False),
    "smooth_temporal_power": ((int,), lambda v: v in (1, 2), "1 (|step|, CAPS) or 2 (step^2)", False),
    "smooth_temporal_neighbours": ((str,), lambda v: v in ("live", "frozen"), "'live' or 'frozen'", False),
}
#: PPO keys added after runs were saved, with the value those runs had
PPO_LATER_KEYS = {"features": None, "history": None, "history_zero_init": False, "history_pull": False, "history_response": True, "history_pull_scale": ACCEL_SCALE, "anneal_lr": False, "adv_norm_scope": "batch", "grad_clip": "per_network", "vf_coef": 1.0,
                  "constraint": None, "adv_norm_std": "population", "value_clip": "max",
                  "ortho_init": True, "pretrain": None, "residual": None, "saute": None, "told_push": False, "braking_curve": False,
                  "braking_curve_box": "zero", "smooth_temporal": 0.0, "smooth_temporal_power": 1,
                  "smooth_temporal_neighbours": "live"}
_ema = (_num, lambda v: 0 <= v < 1, "in [0, 1)", False)
CONSTRAINT: Spec = {  # algo.constraint (wsr_ppo/algos/lagrange.py; conf/algo/safe_docking.yaml)
    "method": ((str,), lambda v: v in LAGRANGE_METHODS, f"one of {list(LAGRANGE_METHODS)}", False),
    "cost_limit": (_num, _nonneg, ">= 0 (cost units per episode)", False),
    "lambda_init": (_num, _nonneg, ">= 0", False),
    "lambda_lr": (_num, _pos, "> 0", False),
    "lambda_max": (_num, _pos, "> 0 or null", True),
    "pid_kp": (_num, _nonneg, ">= 0", False),
    "pid_ki": (_num, _nonneg, ">= 0", False),
    "pid_kd": (_num, _nonneg, ">= 0", False),
    "pid_d_delay": (_int, _pos, ">= 1 (iterations)", False),
    "pid_delta_p_ema_alpha": _ema,
    "pid_delta_d_ema_alpha": _ema,
    "cost_critic_lr": (_num, _pos, "> 0", False),
    "cost_gamma": (_num, _unit, "in (0, 1] or null (algo.gamma)", True),
    "cost_advantages": ((str,), lambda v: v in ("center", "standardize"), "'center' or 'standardize'", False),
}
#: algo.constraint keys added after runs were saved, with the value those runs had
CONSTRAINT_LATER_KEYS = {"cost_gamma": None, "cost_advantages": "center"}
PRETRAIN: Spec = {  # algo.pretrain (wsr_ppo/algos/pretrain.py; conf/algo/safe_docking_cloned.yaml)
    "teacher": ((dict,), None, "", False),
    "episodes": (_int, _pos, ">= 1 (teacher episodes)", False),
    "epochs": (_int, _pos, ">= 1", False),
    "minibatch": (_int, _pos, ">= 1 (samples)", False),
    "lr": (_num, _pos, "> 0", False),
    "noise": (_num, _nonneg, ">= 0 (action units) or null (the actor's initial sigma)", True),
}
RESIDUAL: Spec = {  # algo.residual (wsr_ppo/algos/residual.py)
    "base": ((dict,), None, "", False),
    "scale": (_num, lambda v: 0 < v <= 2, "in (0, 2] (action units: the correction's bound)", False),
    "fade": (_num, _nonneg, ">= 0 (m: the bound falls to 0 at the dock over this distance; 0 = off)", False),
}
RESIDUAL_LATER_KEYS = {"fade": 0.0}
SAUTE: Spec = {  # algo.saute (wsr_ppo/algos/saute.py; conf/algo/safe_docking_saute.yaml)
    "budget": (_num, _pos, "> 0 (cost units per episode)", False),
    "unsafe_reward": (_num, None, "", False),
}
SAC_ALGO: Spec = {
    "name": ((str,), None, "", False),
    "kind": ((str,), None, "", False),
    "batch_episodes": (_int, _pos, ">= 1", False),
    "gamma": (_num, _unit, "in (0, 1]", False),
    "tau": (_num, _unit, "in (0, 1]", False),
    "batch_size": (_int, _pos, ">= 1", False),
    "buffer_size": (_int, _pos, ">= 1", False),
    "learning_starts": (_int, _nonneg, ">= 0 (transitions)", False),
    "updates_per_step": (_int, _nonneg, ">= 0", False),
    "actor_lr": (_num, _pos, "> 0", False),
    "critic_lr": (_num, _pos, "> 0", False),
    "alpha_lr": (_num, _pos, "> 0", False),
    "alpha_init": (_num, _pos, "> 0", False),
    "autotune": ((bool,), None, "", False),
    "target_entropy": (_num, None, "", True),
    "max_grad_norm": (_num, _pos, "> 0 or null", True),
    "hidden": _layers,
}
ALGO_KINDS = {"ppo": PPO_ALGO, "sac": SAC_ALGO}
ROLLOUT: Spec = {
    "num_workers": (_int, _nonneg, ">= 0", False),
    "step_timeout_s": (_num, _pos, "> 0", False),
    "startup_timeout_s": (_num, _pos, "> 0", False),
    "num_steps": (_int, _pos, ">= 1 (steps per env per iteration, env.kind gym)", True),
}
#: keys added after runs were saved, with the value those runs had
TOP_LATER_KEYS = {"if_exists": "error", "total_steps": None, "validation": None, "optimized_metric": None, "update_processes": 1}
ROLLOUT_LATER_KEYS = {"num_steps": None}
EVAL: Spec = {
    "episodes": (_int, _pos, ">= 1", False),
    "seed": (_int, _nonneg, ">= 0", False),
}
SECTIONS = {"algo": PPO_ALGO, "rollout": ROLLOUT, "eval": EVAL}
GYM_ENV: Spec = {  # env.kind: gym (conf/env/gym.yaml)
    "kind": ((str,), None, "", False),
    "id": ((str,), bool, "a Gymnasium environment id", False),
    "kwargs": ((dict,), None, "", False),
    "num_envs": (_int, _pos, "an integer >= 1", False),
    "vectorization": ((str,), lambda v: v in VECTORIZATION, f"one of {list(VECTORIZATION)}", False),
    "normalize_obs": ((bool,), None, "", False),
    "normalize_reward": ((bool,), None, "", False),
    "clip_obs": (_num, _pos, "> 0", False),
    "clip_reward": (_num, _pos, "> 0", False),
    "reset_seed": (_int, _nonneg, ">= 0 or null", True),
    "action_map": ((str,), lambda v: v in ("affine", "clip"), "'affine' or 'clip'", False),
}
GYM_LATER_KEYS = {"reset_seed": None, "action_map": "affine"}


@dataclass(frozen=True)
class Settings:
    """A validated training config."""

    cfg: dict  # the resolved config as plain containers (what is saved beside the run)
    top: dict  # seed, total_episodes, run_dir, resume, if_exists, checkpoint_every, torch_threads, update_processes, progress, onnx
    env: EnvParams | None  # the arresting gear (env.kind absent or arresting_gear)
    gym: GymSettings | None  # any Gymnasium env (env.kind: gym; rollouts of rollout.num_steps)
    ppo: PPOSettings | None  # algo.kind = ppo
    sac: SACSettings | None  # algo.kind = sac
    algo: dict
    rollout: dict
    eval: dict
    num_iterations: int


def to_container(cfg: DictConfig | Mapping) -> dict:
    if isinstance(cfg, DictConfig):
        try:
            return OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)
        except Exception as exc:  # noqa: BLE001 - name the key Hydra/OmegaConf could not resolve
            raise ConfigError(f"{getattr(exc, 'full_key', '?')}: {exc}") from exc
    return OmegaConf.to_container(OmegaConf.create(dict(cfg)), resolve=True)


def _check(section: str, values: Mapping, spec: Spec) -> dict:
    prefix = f"{section}." if section else ""
    unknown = sorted(set(values) - set(spec))
    if unknown:
        raise ConfigError(f"{prefix}{unknown[0]}: unknown key (known: {sorted(spec)})")
    out = {}
    for key, (types, check, meaning, nullable) in spec.items():
        name = f"{prefix}{key}"
        if key not in values:
            raise ConfigError(f"{name}: missing")
        v = values[key]
        if v is None:
            if not nullable:
                raise ConfigError(f"{name}: must not be null")
            out[key] = None
            continue
        if isinstance(v, bool) and bool not in types or not isinstance(v, types):
            raise ConfigError(f"{name}: expected {' or '.join(t.__name__ for t in types)}, got {v!r}")
        if isinstance(v, float) and not math.isfinite(v):
            raise ConfigError(f"{name}: must be finite, got {v!r}")
        if check is not None and not check(v):
            raise ConfigError(f"{name}: must be {meaning}, got {v!r}")
        out[key] = float(v) if float in types and not isinstance(v, bool) else v
    return out


def with_later_keys(c: dict) -> dict:
    """``c`` (a saved run's config, or any) with every key added since it may have been saved, at
    the value such runs had (TOP_, PPO_, ROLLOUT_, GYM_, CONSTRAINT_ and RESIDUAL_LATER_KEYS; in place, and returned)."""
    for key, old in TOP_LATER_KEYS.items():
        c.setdefault(key, old)
    for name, later in (("algo", PPO_LATER_KEYS), ("rollout", ROLLOUT_LATER_KEYS), ("env", GYM_LATER_KEYS)):
        sec = c.get(name)
        if not isinstance(sec, dict):
            continue
        if name == "algo":
            sec.setdefault("kind", "ppo")  # runs saved before SAC existed are all PPO
        if name == "algo" and sec["kind"] != "ppo" or name == "env" and sec.get("kind") != "gym":
            continue
        for key, old in later.items():
            sec.setdefault(key, old)
        for sub, later_sub in (("constraint", CONSTRAINT_LATER_KEYS), ("residual", RESIDUAL_LATER_KEYS)):
            if name == "algo" and isinstance(sec.get(sub), dict):
                for key, old in later_sub.items():
                    sec[sub].setdefault(key, old)
    return c


def settings(cfg: DictConfig | Mapping) -> Settings:
    """Validate a whole training config; raises ConfigError naming the first bad key."""
    c = with_later_keys(to_container(cfg))  # runs saved before a key existed
    top = {k: v for k, v in c.items() if k not in ("env", *SECTIONS)}
    top = _check("", top, TOP)
    if top["validation"] is not None:
        top["validation"] = _check("validation", top["validation"], VALIDATION)
        from wsr_ppo.analysis.compare import SCENARIOS

        if not (SCENARIOS / f"{top['validation']['scenario']}.yaml").is_file():
            raise ConfigError(f"validation.scenario: no conf/scenario/{top['validation']['scenario']}.yaml")
    m = top["optimized_metric"]
    if m is not None and (not m.startswith(OPTIMIZABLE) or m.startswith("validation.") and top["validation"] is None):
        raise ConfigError(f"optimized_metric: must name a key under {' or '.join(k.rstrip('.') for k in OPTIMIZABLE)} of the run's summary "
                          f"(validation.* needs validation draws set), got {m!r}")
    sec = {}
    for name, spec in SECTIONS.items():
        if not isinstance(c.get(name), Mapping):
            raise ConfigError(f"{name}: missing section")
        if name == "algo":
            kind = c[name]["kind"]
            if kind not in ALGO_KINDS:
                raise ConfigError(f"algo.kind: must be one of {sorted(ALGO_KINDS)}, got {kind!r}")
            spec = ALGO_KINDS[kind]
        sec[name] = _check(name, c[name], spec)
        if name == "algo" and sec[name].get("constraint") is not None:
            sec[name]["constraint"] = _check("algo.constraint", sec[name]["constraint"], CONSTRAINT)
        if name == "algo" and sec[name].get("pretrain") is not None:
            from wsr_ppo.controllers import check as check_controller

            sec[name]["pretrain"] = p = _check("algo.pretrain", sec[name]["pretrain"], PRETRAIN)
            check_controller(p["teacher"], "algo.pretrain.teacher")
        if name == "algo" and sec[name].get("residual") is not None:
            from wsr_ppo.controllers import check as check_controller

            sec[name]["residual"] = res = _check("algo.residual", sec[name]["residual"], RESIDUAL)
            check_controller(res["base"], "algo.residual.base")
            if sec[name].get("pretrain") is not None:
                raise ConfigError("algo.residual: the actor corrects its base controller from the start; algo.pretrain (cloning a "
                                  "controller into the actor's output) does not combine with it; set one of them null")
        if name == "algo" and sec[name].get("saute") is not None:
            sec[name]["saute"] = _check("algo.saute", sec[name]["saute"], SAUTE)
            for other in ("history", "residual", "pretrain"):
                if sec[name].get(other):
                    raise ConfigError(f"algo.saute: the safety budget is the observation's last input, implemented without algo.{other}; "
                                      f"set one of them null")
        if name == "algo" and sec[name].get("told_push"):
            for other in ("history", "residual", "pretrain"):
                if sec[name].get(other):
                    raise ConfigError(f"algo.told_push: the told push is the observation's third input, implemented without algo.{other}; "
                                      f"set one of them null (or told_push false)")
        if name == "algo" and sec[name].get("braking_curve"):
            for other in ("history", "residual", "pretrain", "told_push"):
                if sec[name].get(other):
                    raise ConfigError(f"algo.braking_curve: the braking curve is the observation's third input, implemented without "
                                      f"algo.{other}; set one of them null (or braking_curve false)")
    if not isinstance(c.get("env"), Mapping):
        raise ConfigError("env: missing section")
    a, r = sec["algo"], sec["rollout"]
    pick = lambda cls: cls(**{f.name: a[f.name] for f in fields(cls)}) if a["kind"] == cls.KIND else None  # noqa: E731
    if a.get("braking_curve_box", "zero") != "zero" and not a.get("braking_curve"):
        raise ConfigError("algo.braking_curve_box: shapes the input of algo.braking_curve inside the success box; set braking_curve true "
                          "(or braking_curve_box zero)")
    if a.get("smooth_temporal") and a.get("residual"):
        raise ConfigError("algo.smooth_temporal: smooths the actor's own command; with algo.residual the command is the base controller's "
                          "plus the actor's correction; set smooth_temporal 0 (or residual null)")
    if a.get("history_pull") and not a.get("history"):
        raise ConfigError("algo.history_pull: reads the cable's pull over the window of algo.history; set algo.history >= 1 step (or history_pull false)")
    if a.get("history_pull_scale", ACCEL_SCALE) != ACCEL_SCALE and not (a.get("history") and a.get("history_pull")):
        raise ConfigError("algo.history_pull_scale: scales the drift estimate of algo.history_pull; set history_pull true (and algo.history) or leave it at 1.0e-3")
    if a.get("features") == "stop_point_drift" and not (a.get("history") and a.get("history_pull")):
        raise ConfigError("algo.features: stop_point_drift reads the load cell's drift estimate; set algo.history >= 1 step and algo.history_pull true")
    if a.get("history") and a.get("history_response") is False and not a.get("history_pull"):
        raise ConfigError("algo.history_response: false leaves algo.history no input unless algo.history_pull is true")
    if c["env"].get("kind") == "gym":
        e = _check("env", c["env"], GYM_ENV)
        g = GymSettings(**{k: v for k, v in e.items() if k != "kind"})
        return Settings(cfg=c, top=top, env=None, gym=g, ppo=pick(PPOSettings), sac=pick(SACSettings), algo=a, rollout=r,
                        eval=sec["eval"], num_iterations=_gym_iterations(top, a, r, g))
    env = from_dict({k: v for k, v in c["env"].items() if not (k == "kind" and v == "arresting_gear")})
    for key, what in (("total_steps", "total_episodes"), ("rollout.num_steps", "algo.batch_episodes complete episodes")):
        if get_dotted(c, key) is not None:
            raise ConfigError(f"{key}: the arresting-gear trainer collects {what}; set it to null (it is for env.kind gym)")
    for key, value in (("total_episodes", top["total_episodes"]), ("algo.batch_episodes", a["batch_episodes"])):
        if value is None:
            raise ConfigError(f"{key}: must not be null for the arresting gear")
    if top["total_episodes"] % a["batch_episodes"]:
        raise ConfigError(f"total_episodes: must be a multiple of algo.batch_episodes ({a['batch_episodes']}), got {top['total_episodes']}")
    if r["num_workers"] > a["batch_episodes"]:
        raise ConfigError(f"rollout.num_workers: at most one worker per environment (algo.batch_episodes = {a['batch_episodes']}), got {r['num_workers']}")
    if env.reward.use_pbrs and env.reward.gamma != a["gamma"]:
        raise ConfigError(f"env.reward.gamma: the shaping discount ({env.reward.gamma}) must equal algo.gamma ({a['gamma']}) "
                          "for potential-based shaping to leave the optimal policy unchanged")
    if a.get("features") and env.hydro.mode != "towing":
        raise ConfigError(f"algo.features: {a['features']} needs env.hydro.mode: towing (the literal thrust never lets the UUV coast to rest)")
    return Settings(cfg=c, top=top, env=env, gym=None, ppo=pick(PPOSettings), sac=pick(SACSettings), algo=a, rollout=r, eval=sec["eval"], num_iterations=top["total_episodes"] // a["batch_episodes"])


def get_dotted(c: Mapping, dotted: str, default=None):
    """c["a"]["b"] for "a.b"; ``default`` where a part is missing."""
    for part in dotted.split("."):
        if not isinstance(c, Mapping) or part not in c:
            return default
        c = c[part]
    return c


def _gym_iterations(top: dict, a: dict, r: dict, g: GymSettings) -> int:
    """Iterations of a Gymnasium run: total_steps // (env.num_envs x rollout.num_steps), as CleanRL."""
    if a["kind"] != "ppo":
        raise ConfigError(f"algo.kind: env.kind gym trains PPO (fixed-length rollouts); got {a['kind']!r}")
    if a.get("features"):
        raise ConfigError(f"algo.features: {a['features']} is a feature of the arresting gear; set null for env.kind gym")
    if a.get("history"):
        raise ConfigError(f"algo.history: {a['history']}: the plant-response inputs are the arresting gear's (its complete-episode rollouts); set null for env.kind gym")
    if a.get("pretrain"):
        raise ConfigError("algo.pretrain: the teachers are the arresting gear's controllers; set null for env.kind gym")
    if a.get("residual"):
        raise ConfigError("algo.residual: the base controllers are the arresting gear's; set null for env.kind gym")
    if a.get("constraint"):
        raise ConfigError("algo.constraint: the cost constraint is implemented for the arresting gear's complete-episode trainer; set null for env.kind gym")
    if a.get("saute"):
        raise ConfigError("algo.saute: the safety budget is implemented for the arresting gear's complete-episode trainer; set null for env.kind gym")
    if a.get("told_push"):
        raise ConfigError("algo.told_push: the push at the dock speed is the arresting gear's; set false for env.kind gym")
    if a.get("braking_curve"):
        raise ConfigError("algo.braking_curve: the braking curve and the load cell are the arresting gear's; set false for env.kind gym")
    if top["validation"] is not None:
        raise ConfigError("validation: the validation draws are the arresting gear's; set null for env.kind gym (optimise eval_deterministic.return_mean)")
    for key, value in (("total_episodes", top["total_episodes"]), ("algo.batch_episodes", a["batch_episodes"])):
        if value is not None:
            raise ConfigError(f"{key}: env.kind gym runs rollouts of rollout.num_steps steps for total_steps; set {key} to null")
    if top["total_steps"] is None:
        raise ConfigError("total_steps: missing (env.kind gym: the run's budget in env steps)")
    if r["num_steps"] is None:
        raise ConfigError("rollout.num_steps: missing (env.kind gym: steps per env per iteration)")
    batch = g.num_envs * r["num_steps"]
    if top["total_steps"] < batch:
        raise ConfigError(f"total_steps: must be at least one batch of env.num_envs x rollout.num_steps = {batch}, got {top['total_steps']}")
    if r["num_workers"] not in (0, g.num_envs):
        raise ConfigError(f"rollout.num_workers: 0 (SyncVectorEnv) or env.num_envs = {g.num_envs} (AsyncVectorEnv, one process per env), got {r['num_workers']}")
    n = a["num_minibatches"]
    if n > batch:
        raise ConfigError(f"algo.num_minibatches: at most the batch size {batch}, got {n}")
    return top["total_steps"] // batch
