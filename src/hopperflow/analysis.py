"""Exit-interval statistics: intervals, log-binned PDFs, tail fits, clogging.

The tail fit follows Clauset, Shalizi & Newman (SIAM Review 51, 661, 2009)
for a continuous power law p(x) ~ x^-alpha on x >= x_min:
- for a given x_min, the maximum-likelihood exponent (their Eq. 3.1)
      alpha = 1 + n / sum_i ln(x_i / x_min),  standard error (alpha - 1)/sqrt(n),
  here with n - 1 in place of n in the numerator, which removes the
  estimator's O(1/n) bias;
- x_min is the candidate that minimises the Kolmogorov-Smirnov distance
  between the tail's empirical CDF and the fitted power law.
"""

from __future__ import annotations

import math

import numpy as np

MIN_TAIL = 10  # fewest points a tail fit may use


def intervals(exit_times) -> np.ndarray:
    """Delta t between successive exits (sorted times)."""
    t = np.sort(np.asarray(exit_times, float))
    return np.diff(t)


def log_binned_pdf(x, bins_per_decade: int = 5):
    """Normalised PDF on logarithmic bins: (bin centres, density, counts).

    Zeros (simultaneous exits) cannot sit on a log axis and are left out;
    the density is normalised by the count of positive samples.
    """
    x = np.asarray(x, float)
    x = x[x > 0]
    if x.size == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0, int)
    lo, hi = math.floor(math.log10(x.min())), math.ceil(math.log10(x.max()) + 1e-12)
    edges = np.logspace(lo, hi, int((hi - lo) * bins_per_decade) + 1)
    counts, _ = np.histogram(x, edges)
    widths = np.diff(edges)
    centres = np.sqrt(edges[:-1] * edges[1:])
    dens = counts / (x.size * widths)
    keep = counts > 0
    return centres[keep], dens[keep], counts[keep]


def power_law_alpha(x, xmin: float) -> tuple[float, float, int]:
    """MLE exponent of the tail x >= xmin: (alpha, standard error, n_tail)."""
    tail = np.asarray(x, float)
    tail = tail[tail >= xmin]
    n = tail.size
    if n < 2:
        return math.nan, math.nan, n
    s = np.log(tail / xmin).sum()
    alpha = 1.0 + (n - 1) / s  # (n-1)/n small-sample correction of 1 + n/s
    return alpha, (alpha - 1.0) / math.sqrt(n), n


def ks_distance(tail_sorted: np.ndarray, xmin: float, alpha: float) -> float:
    n = tail_sorted.size
    model = 1.0 - (tail_sorted / xmin) ** (1.0 - alpha)
    emp_hi = np.arange(1, n + 1) / n
    emp_lo = np.arange(0, n) / n
    return float(max(np.abs(emp_hi - model).max(), np.abs(emp_lo - model).max()))


def fit_power_law(x, xmin: float | None = None, max_candidates: int = 200) -> dict:
    """Power-law tail fit; x_min by KS minimisation unless given.

    Returns alpha, alpha_err, xmin, n_tail, ks.  Candidates are the sample
    values (at most ``max_candidates``, evenly spaced in rank) leaving at
    least MIN_TAIL points in the tail.
    """
    x = np.sort(np.asarray(x, float))
    x = x[x > 0]
    nan = {"alpha": math.nan, "alpha_err": math.nan, "xmin": math.nan, "n_tail": 0, "ks": math.nan}
    if x.size < MIN_TAIL:
        return nan
    if xmin is not None:
        cands = np.array([xmin])
    else:
        top = x.size - MIN_TAIL
        idx = np.unique(np.linspace(0, top, min(max_candidates, top + 1)).astype(int))
        cands = np.unique(x[idx])
    best = None
    for xm in cands:
        tail = x[x >= xm]
        a, err, n = power_law_alpha(tail, xm)
        if not np.isfinite(a) or a <= 1.0:
            continue
        d = ks_distance(tail, xm, a)
        if best is None or d < best["ks"]:
            best = {"alpha": a, "alpha_err": err, "xmin": float(xm), "n_tail": int(n), "ks": d}
    return best or nan


def fit_exponential(x, xmin: float = 0.0) -> dict:
    """MLE of p(x) ~ exp(-lambda (x - xmin)) on x >= xmin: lambda and its error."""
    tail = np.asarray(x, float)
    tail = tail[tail >= xmin]
    if tail.size < 2:
        return {"rate": math.nan, "rate_err": math.nan}
    lam = 1.0 / (tail - xmin).mean()
    return {"rate": lam, "rate_err": lam / math.sqrt(tail.size)}


def clog_probability(clog_exits) -> dict:
    """P_clog = 1 / <N>, N the droplets exiting between clogs, with a 68% interval.

    N is geometric with success probability P, so the interval comes from
    the standard error of <N>.
    """
    n = np.asarray(clog_exits, float)
    if n.size == 0:
        return {"p_clog": math.nan, "p_lo": math.nan, "p_hi": math.nan, "n_clogs": 0}
    m = max(n.mean(), 1.0)
    se = n.std(ddof=1) / math.sqrt(n.size) if n.size > 1 else m
    return {"p_clog": 1.0 / m, "p_lo": 1.0 / (m + se), "p_hi": 1.0 / max(m - se, 1.0), "n_clogs": int(n.size)}


def flowing_flux(exit_times, clog_time, unclog_time, t_start: float, t_end: float) -> float:
    """Mean exits per unit time, counting only flowing time (clogged stretches removed)."""
    t = np.asarray(exit_times, float)
    n = ((t > t_start) & (t <= t_end)).sum()
    clogged = sum(max(0.0, min(b, t_end) - max(a, t_start)) for a, b in zip(clog_time, unclog_time))
    flowing = t_end - t_start - clogged
    return n / flowing if flowing > 0 else math.nan
