"""Small statistics for reporting results: intervals for rates and for means over seeds."""

from __future__ import annotations

import math

import numpy as np


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval (default 95%) for a binomial rate: successes of n trials."""
    if n <= 0:
        return math.nan, math.nan
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


def pooled_wilson_interval(successes: int, n: int, distinct: int) -> tuple[float, float]:
    """Wilson 95% interval of a rate pooled over n = seeds x ``distinct`` episodes on the same
    draws: the interval of the pooled rate on the distinct draws (the seeds do not add draws, so
    counting n would overstate the precision)."""
    return wilson_interval(successes * distinct / n, distinct)


def t_interval(values, confidence: float = 0.95) -> tuple[float, float, float]:
    """(mean, low, high): Student-t confidence interval of the mean of a few values (e.g. seeds)."""
    from scipy import stats

    x = np.asarray(values, dtype=float)
    m = float(x.mean())
    if x.size < 2:
        return m, math.nan, math.nan
    half = float(stats.t.ppf(0.5 + confidence / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return m, m - half, m + half


def tost_paired(x, y, margin: float, alpha: float = 0.05) -> dict:
    """Equivalence of paired samples by two one-sided t-tests (statsmodels' ``ttost_paired``):
    H0 |mean(x - y)| >= margin against |mean(x - y)| < margin. Returns the mean difference, its
    (1 - 2 alpha) t-interval (inside +-margin exactly when p < alpha), the TOST p-value (the
    larger one-sided p) and the verdict."""
    from statsmodels.stats.weightstats import ttost_paired

    x, y = np.asarray(x, float), np.asarray(y, float)
    p = float(ttost_paired(x, y, -margin, margin)[0])
    m, lo, hi = t_interval(x - y, 1.0 - 2.0 * alpha)
    return {"diff": m, "ci_low": lo, "ci_high": hi, "margin": float(margin), "p": p, "equivalent": p < alpha}


def pooled_seeds(seeds) -> str:
    """How a table or figure names the seeds its rows pool: 'seed 0', or 'seeds 0, 1, pooled'."""
    seeds = sorted(set(seeds))
    return f"seed {seeds[0]}" if len(seeds) == 1 else f"seeds {', '.join(map(str, seeds))}, pooled"


def _draw_rates(x) -> np.ndarray:
    """(draws,) rate per draw of 0/1 outcomes given as (draws,) or (seeds, draws): a group's seeds averaged."""
    x = np.asarray(x, dtype=float)
    return x if x.ndim == 1 else x.mean(axis=0)


def paired_difference(a, b, confidence: float = 0.95, resamples: int = 9999, seed: int = 0) -> dict:
    """The difference of two success rates on the same draws, ``mean(a) - mean(b)``, with its paired
    bootstrap interval over the *distinct* draws (scipy.stats.bootstrap, BCa; ``seed`` fixes the
    resamples). ``a``, ``b``: 0/1 outcomes, (draws,) or (seeds, draws): a group's seeds are averaged per
    draw first, so the draws, not seeds x draws, are what is resampled. Also the draws on which the two
    differ in either direction (per draw rate above / below). Outcomes equal on every draw: the interval
    is the difference itself (nothing varies)."""
    from scipy import stats

    d = _draw_rates(a) - _draw_rates(b)
    if d.ndim != 1 or d.size == 0:
        raise ValueError(f"paired_difference: a and b must hold the same draws, got differences of shape {d.shape}")
    diff = float(d.mean())
    if np.ptp(d) == 0.0:
        lo = hi = diff
    else:
        ci = stats.bootstrap((d,), np.mean, n_resamples=resamples, confidence_level=confidence, method="BCa",
                             rng=np.random.default_rng(seed)).confidence_interval
        lo, hi = float(ci.low), float(ci.high)
    return {"diff": diff, "ci_low": lo, "ci_high": hi, "draws": int(d.size), "above": int((d > 0).sum()), "below": int((d < 0).sum())}


def mcnemar_exact(a, b) -> float:
    """Two-sided exact McNemar p-value of paired 0/1 outcomes ``a``, ``b`` (draws,): the binomial test of
    the discordant draws (a only against b only) at 1/2 (statsmodels' ``mcnemar(exact=True)``). No
    discordant draw: 1."""
    from scipy import stats

    a, b = np.asarray(a, bool), np.asarray(b, bool)
    n01, n10 = int((a & ~b).sum()), int((~a & b).sum())
    return 1.0 if n01 + n10 == 0 else float(stats.binomtest(n01, n01 + n10, 0.5).pvalue)
