"""Deployment export of the deterministic actor: physical state in, command force out.

``DeployedPolicy`` wraps the actor's mean network with the observation scaling of paper 5.1
(x / x_max, v / v_max) and the action map of the environment (F = (clip(a) + 1) / 2 F_max), so a
controller needs nothing but the exported file:

    policy = torch.jit.load("policy.ts")
    force_N = policy(torch.tensor([x_m, v_mps]))       # one state -> shape (), newtons
    forces_N = policy(torch.tensor([[x_m, v_mps]]))    # (n, 2) states -> shape (n,)

The output carries no autograd graph (``.numpy()`` works). ``policy.onnx`` is one self-contained
file (weights inside): input "state" (n, 2), output "force" (n,).

An actor that reads the plant's recent response (``algo.history``, wsr_ppo.rollout.history) takes
four numbers per state: [x m, v m/s, the mean acceleration over the last W steps m/s^2, the mean
command force over them N] (W, the window, is in the run's config), so its state is (4,) or (n, 4).
One that reads the cable's pull too (``algo.history_pull``) takes a fifth: the drift estimate m/s^2,
the mean acceleration + the mean arresting force / the nominal mass over the window; state (5,) or (n, 5)
(the policy divides it by the run's ``algo.history_pull_scale``, as in training).
Without the response inputs (``algo.history_response: false``) it takes [x, v, drift estimate], (3,) or (n, 3).
"""

from __future__ import annotations

import contextlib
import copy
import io
import logging
import warnings
from pathlib import Path

import numpy as np
import torch
from torch import nn

from envs.params import EnvParams
from wsr_ppo.rollout.history import ACCEL_SCALE
from wsr_ppo.rollout.normalization import EPS


class DeployedPolicy(nn.Module):
    def __init__(self, actor, params: EnvParams):
        super().__init__()
        self.mu = copy.deepcopy(actor.mu).eval()
        self.history = bool(getattr(actor, "history", 0))  # 4 inputs: + mean acceleration [m/s^2], mean command [N]
        self.pull = self.history and bool(getattr(actor, "history_pull", False))  # 5: + drift estimate [m/s^2]
        self.response = self.history and bool(getattr(actor, "history_response", True))  # False: x, v, drift estimate
        self.register_buffer("obs_scale", torch.tensor([params.reward.x_max, params.reward.v_max], dtype=torch.float32))
        self.accel_scale = float(ACCEL_SCALE)
        self.pull_scale = float(getattr(actor, "history_pull_scale", ACCEL_SCALE))  # the drift estimate's unit [m/s^2]
        self.force_max = float(params.drive.force_max)

    # pragma below: TorchScript compiles forward, and mutmut's trampoline around a method is not
    # scriptable; test_export.py checks what forward computes against the actor, by hand
    def forward(self, state: torch.Tensor) -> torch.Tensor:  # pragma: no mutate block
        """state: (2,) or (n, 2) [x m, v m/s] (with history: (4,) or (n, 4), + [m/s^2, N]; reading the pull
        (5,) or (n, 5), + [m/s^2]; the pull alone (3,) or (n, 3) [x, v, m/s^2]) -> command force () or (n,) [N]."""
        with torch.no_grad():
            s = state.to(torch.float32)
            single = s.dim() == 1
            if single:
                s = s.unsqueeze(0)
            if self.history:
                o = s[:, :2] / self.obs_scale
                if self.response:
                    o = torch.cat((o, s[:, 2:3] / self.accel_scale, s[:, 3:4] * (2.0 / self.force_max) - 1.0), dim=1)
                if self.pull:
                    o = torch.cat((o, s[:, -1:] / self.pull_scale), dim=1)
            else:
                o = s / self.obs_scale
            a = self.mu(o).clamp(-1.0, 1.0)[:, 0]
            force = (a + 1.0) * (0.5 * self.force_max)
            return force[0] if single else force


class DeployedGymPolicy(nn.Module):
    """A Gymnasium run's deterministic actor: raw observation in, action in the env's units out,
    with the training's observation normalisation frozen in (env.normalize_obs)."""

    def __init__(self, actor, obs_norm, spaces):
        super().__init__()
        self.mu = copy.deepcopy(actor.mu).eval()
        on, rms = obs_norm.enabled, obs_norm.rms
        mean, inv_std = (rms.mean, 1.0 / np.sqrt(rms.var + EPS)) if on else (np.zeros_like(rms.mean), np.ones_like(rms.var))
        self.register_buffer("mean", torch.tensor(mean, dtype=torch.float32))
        self.register_buffer("inv_std", torch.tensor(inv_std, dtype=torch.float32))
        self.clip = float(obs_norm.clip) if on else float("inf")
        self.register_buffer("low", torch.tensor(spaces.low, dtype=torch.float32))
        self.register_buffer("high", torch.tensor(spaces.high, dtype=torch.float32))
        self.register_buffer("half_range", torch.tensor(0.5 * (spaces.high - spaces.low), dtype=torch.float32))
        self.affine = spaces.action_map != "clip"  # clip: the actor acts in the env's units (SB3's convention)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:  # pragma: no mutate block (TorchScript, as above)
        """obs: (obs_dim,) or (n, obs_dim) -> action (act_dim,) or (n, act_dim) in [low, high]."""
        with torch.no_grad():
            o = obs.to(torch.float32)
            single = o.dim() == 1
            if single:
                o = o.unsqueeze(0)
            o = ((o - self.mean) * self.inv_std).clamp(-self.clip, self.clip)
            mu = self.mu(o)
            a = self.low + (mu.clamp(-1.0, 1.0) + 1.0) * self.half_range if self.affine else torch.minimum(torch.maximum(mu, self.low), self.high)
            return a[0] if single else a


def export_gym_policy(actor, obs_norm, spaces, path: str | Path) -> Path:
    """policy.ts of a Gymnasium run: raw observation in, action in the env's units out."""
    return _save_script(DeployedGymPolicy(actor, obs_norm, spaces).eval(), Path(path))


def export_gym_onnx(actor, obs_norm, spaces, path: str | Path) -> Path:
    """The same DeployedGymPolicy as ONNX (input "obs" (n, obs_dim), output "action"); needs the
    ``export`` extra."""
    return _save_onnx(DeployedGymPolicy(actor, obs_norm, spaces).eval(), Path(path), torch.zeros(2, spaces.obs_dim), "obs", "action")


def export_torchscript(actor, params: EnvParams, path: str | Path) -> Path:
    return _save_script(DeployedPolicy(actor, params), Path(path))


def _save_script(module: nn.Module, path: Path) -> Path:
    with warnings.catch_warnings():  # torch >= 2.10 flags TorchScript as deprecated; it still loads
        warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*torch.jit")  # everywhere, C++ included
        module = torch.jit.script(module)
    tmp = path.with_suffix(path.suffix + ".tmp")
    module.save(str(tmp))
    tmp.replace(path)
    return path


def onnx_available() -> bool:
    """True when the optional ``export`` extra (onnx, onnxscript) is installed."""
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in ("onnx", "onnxscript"))


def export_onnx(actor, params: EnvParams, path: str | Path) -> Path:
    """The same DeployedPolicy as ONNX (input "state" (n, 2), with history (n, 4), reading the pull (n, 5); output
    "force" (n,)); needs the ``export`` extra (pip install -e '.[export]')."""
    module = DeployedPolicy(actor, params).eval()
    n_in = 2 + 2 * module.response + module.pull  # the inputs forward reads
    return _save_onnx(module, Path(path), torch.zeros(2, n_in), "state", "force")


def _save_onnx(module: nn.Module, path: Path, example: torch.Tensor, input_name: str, output_name: str) -> Path:
    tmp = path.with_suffix(path.suffix + ".tmp")
    with warnings.catch_warnings(), _quiet():
        warnings.simplefilter("ignore")
        torch.onnx.export(module, (example,), str(tmp), dynamo=True, input_names=[input_name], output_names=[output_name],
                          dynamic_shapes={input_name: {0: torch.export.Dim("batch")}}, verbose=False, external_data=False)
    tmp.replace(path)
    return path


@contextlib.contextmanager
def _quiet():
    """The exporter's INFO and WARNING lines (onnxscript, onnx_ir, torch.export: "torchvision is not
    installed") and progress prints silenced; errors still show."""
    before = logging.root.manager.disable
    logging.disable(logging.WARNING)  # torchvision-missing warnings too; errors still show
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            yield
    finally:
        logging.disable(before)


# ---------------------------------------------------------------------------- committed policies
INDEX_HEAD = ["# Committed policies", "",
              "Each `<name>.pt` holds the final actor of one training run and the run's config (no optimiser",
              "state, no critic): `python experiments/compare.py +policies.x=<name>`, `python experiments/evaluate.py checkpoint=<name>`",
              "and `python experiments/robustness.py` load it by name; `<name>.ts`, where the run wrote a policy.ts, is the same",
              "deterministic policy as TorchScript (state [x m, v m/s] in, force N out; an actor that reads the braking curve has none:",
              "its input is a numpy fit kept step by step). Each row says what wrote it, at which commit.", "",
              "| name | what | trained by | exported by | size |", "|---|---|---|---|---|"]


def commit_policy(run_dir: str | Path, policies: str | Path, name: str, what: str, command: str, exported_by: str) -> int:
    """Write the final actor of the training run ``run_dir`` as ``<policies>/<name>.pt`` (actor
    weights, the run's config and episodes: what ``load_actor`` reads) and ``<name>.ts`` (its
    policy.ts; a run that wrote none has no .ts, and its row says so), and put its row into
    ``<policies>/index.md`` (rows of other names are kept). Returns the files' size [bytes]."""
    import shutil

    from wsr_ppo.run import checkpoint

    run_dir, policies = Path(run_dir), Path(policies)
    policies.mkdir(parents=True, exist_ok=True)
    state = checkpoint.load(run_dir / checkpoint.IN_RUN)
    checkpoint.save(policies / f"{name}.pt", {"config": state["config"], "actor": state["actor"], "episodes": state["episodes"]})
    ts = policies / f"{name}.ts"
    if (run_dir / "policy.ts").is_file():
        shutil.copyfile(run_dir / "policy.ts", ts)
    else:  # no TorchScript of this actor (train.py says why in the run's log): no stale one either
        ts.unlink(missing_ok=True)
        what = f"{what} (no .ts: the run wrote no policy.ts)"
    size = (policies / f"{name}.pt").stat().st_size + (ts.stat().st_size if ts.is_file() else 0)
    index = policies / "index.md"
    rows = {}
    if index.is_file():
        for line in index.read_text().splitlines():
            if line.startswith("| `"):
                rows[line.split("`")[1]] = line
    rows[name] = f"| `{name}` | {what.replace('|', '')} | `{command}` | {exported_by} | {size / 1024:.0f} KiB |"
    index.write_text("\n".join(INDEX_HEAD + [rows[k] for k in sorted(rows)]) + "\n")
    return size
