"""Deployment export of the deterministic actor: physical state in, command force out.

``DeployedPolicy`` wraps the actor's mean network with the observation scaling of paper 5.1
(x / x_max, v / v_max) and the action map of the environment (F = (clip(a) + 1) / 2 F_max), so a
controller needs nothing but the exported file:

    policy = torch.jit.load("policy.ts")
    force_N = policy(torch.tensor([x_m, v_mps]))       # one state -> shape (), newtons
    forces_N = policy(torch.tensor([[x_m, v_mps]]))    # (n, 2) states -> shape (n,)

The output carries no autograd graph (``.numpy()`` works). ``policy.onnx`` is one self-contained
file (weights inside): input "state" (n, 2), output "force" (n,).
"""

from __future__ import annotations

import contextlib
import copy
import io
import logging
import warnings
from pathlib import Path

import torch
from torch import nn

from envs.params import EnvParams


class DeployedPolicy(nn.Module):
    def __init__(self, actor, params: EnvParams):
        super().__init__()
        self.mu = copy.deepcopy(actor.mu).eval()
        self.register_buffer("obs_scale", torch.tensor([params.reward.x_max, params.reward.v_max], dtype=torch.float32))
        self.force_max = float(params.drive.force_max)

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        """state: (2,) or (n, 2) [x m, v m/s] -> command force () or (n,) [N]."""
        with torch.no_grad():
            s = state.to(torch.float32)
            single = s.dim() == 1
            if single:
                s = s.unsqueeze(0)
            a = self.mu(s / self.obs_scale).clamp(-1.0, 1.0)[:, 0]
            force = (a + 1.0) * (0.5 * self.force_max)
            return force[0] if single else force


def export_torchscript(actor, params: EnvParams, path: str | Path) -> Path:
    path = Path(path)
    with warnings.catch_warnings():  # torch >= 2.10 flags TorchScript as deprecated; it still loads
        warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*torch.jit")  # everywhere, C++ included
        module = torch.jit.script(DeployedPolicy(actor, params))
    tmp = path.with_suffix(path.suffix + ".tmp")
    module.save(str(tmp))
    tmp.replace(path)
    return path


def onnx_available() -> bool:
    """True when the optional ``export`` extra (onnx, onnxscript) is installed."""
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in ("onnx", "onnxscript"))


def export_onnx(actor, params: EnvParams, path: str | Path) -> Path:
    """The same DeployedPolicy as ONNX (input "state" (n, 2), output "force" (n,)); needs the
    ``export`` extra (pip install -e '.[export]')."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    module = DeployedPolicy(actor, params).eval()
    with warnings.catch_warnings(), _quiet():
        warnings.simplefilter("ignore")
        torch.onnx.export(module, (torch.zeros(2, 2),), str(tmp), dynamo=True, input_names=["state"], output_names=["force"],
                          dynamic_shapes={"state": {0: torch.export.Dim("batch")}}, verbose=False, external_data=False)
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
