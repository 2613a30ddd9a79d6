"""Fixed (not learned) observation features computed inside the networks (``algo.features``).

``StopPointFeature`` appends the stop point x_s / x_max to the normalised observation
[x / x_max, v / v_max]: where the UUV would come to rest if the cable went slack now, from the
*nominal* plant (envs.braking). It sits in front of the MLPs, so the rollout, the exported policy
(policy.ts, policy.onnx) and every evaluation carry it without knowing of it.

``StopPointDriftFeature`` (``stop_point_drift``) appends the stop point of the plant the load cell
measures instead: the observation's last input is the drift estimate H(v)/m of ``algo.history_pull``
(wsr_ppo.rollout.history), so the coast's net force at rest is read from it rather than assumed.
"""

from __future__ import annotations

import torch
from torch import nn

from envs.braking import CoastModel
from envs.params import EnvParams
from wsr_ppo.algos.hyperparams import FEATURES


class StopPointFeature(nn.Module):
    """(n, 2) normalised [x / x_max, v / v_max] -> (n, 3) with x_s / x_max appended."""

    def __init__(self, params: EnvParams):
        super().__init__()
        c = CoastModel.nominal(params)
        self.scale, self.r1, self.r2 = c.scale, c.r1, c.r2
        self.x_max, self.v_max = float(params.reward.x_max), float(params.reward.v_max)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        # CoastModel.distance in torch: written out because policy.ts is TorchScript, which cannot
        # call the numpy method (tests/test_docking.py checks that the two agree)
        s = (-obs[..., 1:2] * self.v_max).clamp(0.0, 0.99 * self.r2)  # speed toward -x [m/s]
        d = self.scale * (self.r1 * torch.log((s - self.r1) / -self.r1) - self.r2 * torch.log((self.r2 - s) / self.r2))
        return torch.cat((obs, obs[..., 0:1] - d / self.x_max), dim=-1)


class StopPointDriftFeature(nn.Module):
    """(n, k) normalised [x / x_max, v / v_max, ..., drift / pull_scale] -> (n, k + 1) with the stop
    point of the estimated plant / x_max appended. The coast d(s) of envs.braking with its net force at
    rest A read from the drift estimate: H(v) = m_nominal * drift [N] at the current speed s = -v, so
    A = H - B s + c s^2 (B = 2 c u_w, c nominal: the drag's shape is assumed, its offset measured).
    A is held >= ``A_MIN``: a plant with no outward push at rest never stops on its own; its stop point
    is then the limit A -> 0+, a coast of m/c ln(r2 / (r2 - s)) (2.0 m from 0.05 m/s nominally)."""

    A_MIN = 0.1  # N

    def __init__(self, params: EnvParams, pull_scale: float):
        super().__init__()
        if params.hydro.mode != "towing":
            raise ValueError("env.hydro.mode: the stop point of the measured drift needs the towing model")
        c, u = float(params.drag_coeff), float(params.hydro.rel_water_speed)
        self.c, self.B, self.m, self.pull_scale = c, 2.0 * c * u, float(params.uuv.mass), float(pull_scale)
        self.x_max, self.v_max = float(params.reward.x_max), float(params.reward.v_max)
        self.a_min = self.A_MIN  # an instance attribute: TorchScript reads no class constants

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        s = (-obs[..., 1:2] * self.v_max).clamp(min=0.0)  # speed toward -x [m/s]
        H = obs[..., -1:] * (self.pull_scale * self.m)  # the measured net hydrodynamic force [N]
        A = (H - self.B * s + self.c * s * s).clamp(min=self.a_min)
        disc = torch.sqrt(self.B * self.B + 4.0 * self.c * A)
        r1, r2 = -2.0 * A / (self.B + disc), (self.B + disc) / (2.0 * self.c)  # r1 without cancellation
        s = torch.minimum(s, 0.99 * r2)
        d = self.m / (self.c * (r2 - r1)) * (r1 * torch.log((s - r1) / -r1) - r2 * torch.log((r2 - s) / r2))
        return torch.cat((obs, obs[..., 0:1] - d / self.x_max), dim=-1)


def feature_layer(name: str | None, params: EnvParams, pull_scale: float | None = None) -> tuple[nn.Module | None, int]:
    """The feature module for ``algo.features`` and the number of inputs it adds (``stop_point_drift``:
    ``pull_scale`` [m/s^2], the drift input's unit)."""
    if name is None:
        return None, 0
    if name == "stop_point":
        return StopPointFeature(params), 1
    if name == "stop_point_drift":
        if pull_scale is None:
            raise ValueError("stop_point_drift reads the drift estimate: give its pull_scale")
        return StopPointDriftFeature(params, pull_scale), 1
    raise ValueError(f"unknown feature {name!r} (known: {FEATURES})")
