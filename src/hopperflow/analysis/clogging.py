"""Clogging statistics of fixed-g runs: P_clog and the flux while flowing."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def clog_probability(clog_exits, confidence: float = 0.68) -> dict:
    """P_clog = 1/<N>, N the droplets exiting between clogs, with an exact interval.

    N - 1 is geometric with success probability P (each droplet clogs with
    probability P), so with k clogs and T = sum N droplets, T - k is
    negative binomial; the Clopper-Pearson-style interval for P follows from
    the beta distribution: P in [Beta(a/2; k, T - k + 1), Beta(1 - a/2; k + 1, T - k)].
    """
    n = np.asarray(clog_exits, float)
    k = n.size
    if k == 0:
        return {"p_clog": math.nan, "p_lo": math.nan, "p_hi": math.nan, "n_clogs": 0}
    T = max(n.sum(), k)
    a = 1.0 - confidence
    lo = stats.beta.ppf(a / 2, k, T - k + 1)
    hi = stats.beta.ppf(1 - a / 2, k + 1, T - k) if T > k else 1.0
    return {"p_clog": k / T, "p_lo": float(lo), "p_hi": float(hi), "n_clogs": int(k)}


def flowing_flux(exit_times, clog_time, unclog_time, t_start: float, t_end: float) -> float:
    """Mean exits per unit time, counting only flowing time (clogged stretches removed)."""
    t = np.asarray(exit_times, float)
    n = ((t > t_start) & (t <= t_end)).sum()
    clogged = sum(max(0.0, min(b, t_end) - max(a, t_start)) for a, b in zip(clog_time, unclog_time))
    flowing = t_end - t_start - clogged
    return n / flowing if flowing > 0 else math.nan
