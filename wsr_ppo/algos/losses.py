"""PPO loss pieces as small pure functions (paper 4.3, Algorithm 1; CleanRL's tags).

All take flat tensors over a minibatch and return scalars.
"""

from __future__ import annotations

import torch


def normalize(adv: torch.Tensor, eps: float = 1e-8, unbiased: bool = False) -> torch.Tensor:
    """(A - mean) / (std + eps), Algorithm 1 line 17: the population std, or with ``unbiased``
    the n - 1 one (CleanRL's and SB3's torch .std()). A single sample -> 0."""
    if unbiased and adv.numel() < 2:  # SB3 leaves a single sample as it is; its std would be nan
        return adv - adv.mean()
    return (adv - adv.mean()) / (adv.std(unbiased=unbiased) + eps)


def clipped_surrogate(logp_new, logp_old, adv, clip: float):
    """Policy loss -E[min(r A, clip(r, 1-eps, 1+eps) A)] with r = exp(logp_new - logp_old).
    Returns (loss, ratio)."""
    ratio = torch.exp(logp_new - logp_old)
    unclipped = ratio * adv
    clipped = torch.clamp(ratio, 1.0 - clip, 1.0 + clip) * adv
    return -torch.min(unclipped, clipped).mean(), ratio


def value_loss(v_pred, v_target, v_old=None, clip: float | None = None, style: str = "max"):
    """Critic loss E[(V - R)^2] (the paper's L_VF). With ``clip`` the PPO2-style clipped value
    loss max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2), or with style
    ``clipped_prediction`` SB3's E[(V_old + clip(V - V_old, -c, c) - R)^2]."""
    err = (v_pred - v_target) ** 2
    if clip is None:
        return err.mean()
    clipped = (v_old + torch.clamp(v_pred - v_old, -clip, clip) - v_target) ** 2
    return clipped.mean() if style == "clipped_prediction" else torch.max(err, clipped).mean()


def approx_kl(logp_new, logp_old):
    """k3 estimator of KL(pi_old || pi_new): E[(r - 1) - log r], unbiased and >= 0."""
    with torch.no_grad():
        log_ratio = logp_new - logp_old
        return ((torch.exp(log_ratio) - 1.0) - log_ratio).mean()


def clip_fraction(ratio, clip: float):
    """Share of samples whose ratio left [1 - clip, 1 + clip]."""
    with torch.no_grad():
        return ((ratio - 1.0).abs() > clip).float().mean()


def explained_variance(y_pred, y_true):
    """1 - Var[y - y_pred] / Var[y]; nan where Var[y] = 0."""
    with torch.no_grad():
        var = y_true.var(unbiased=False)
        return torch.nan if var == 0 else 1.0 - (y_true - y_pred).var(unbiased=False) / var
