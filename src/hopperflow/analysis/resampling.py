"""Resampled x_min fits: the bootstrap of alpha and the goodness-of-fit p-value (Clauset et al. Secs. 3.4, 4.1).

Each resample rescans x_min (``xmin.scan_weighted``).  A resample is held
as counts over the distinct values of the data, which are sorted once:
the random draws are the very ones ``rng.choice`` makes (indices from
``rng.integers``), so a seed gives the same resamples, hence the same
numbers, as the original implementation (kept as ``full_scan_bootstrap``
and ``full_scan_gof`` for the tests and the benchmark).

``progress(stage, done, total)``, if given, is called after each resample
with stage ``"bootstrap"`` or ``"gof"``; nothing is printed otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .xmin import MAX_CANDIDATES, distinct, exact_full_scan, scan_weighted

Progress = Callable[[str, int, int], None]


def power_law_sample(rng, alpha: float, xmin: float, n: int) -> np.ndarray:
    """n draws from the continuous power law (inverse transform); all >= xmin."""
    return xmin * (1.0 - rng.random(n)) ** (-1.0 / (alpha - 1.0))


class _Grouped:
    """Data sorted once, as distinct values: turns the indices of a resample into counts per value."""

    def __init__(self, x: np.ndarray):
        self.order = np.argsort(x, kind="stable")
        xs = x[self.order]
        self.starts = np.flatnonzero(np.r_[True, xs[1:] != xs[:-1]]) if xs.size else np.zeros(0, int)
        u = xs[self.starts]
        self.positive = u > 0  # the fit drops non-positive values (and NaN)
        self.u = u[self.positive]
        self.logu = np.log(self.u)

    def counts(self, idx: np.ndarray) -> np.ndarray:
        """Counts per positive distinct value of the resample x[idx]."""
        per_point = np.bincount(idx, minlength=self.order.size)[self.order]
        return np.add.reduceat(per_point, self.starts)[self.positive]


def _boot_summary(al: list, xm: list) -> dict:
    al, xm = np.array(al), np.array(xm)
    if al.size < 2:
        return {"alpha_boot_std": math.nan, "alpha_boot_lo": math.nan, "alpha_boot_hi": math.nan,
                "xmin_boot_std": math.nan, "boot_count": int(al.size)}
    lo, hi = np.percentile(al, [16, 84])
    return {"alpha_boot_std": float(al.std(ddof=1)), "alpha_boot_lo": float(lo), "alpha_boot_hi": float(hi),
            "xmin_boot_std": float(xm.std(ddof=1)), "boot_count": int(al.size)}


def bootstrap_alpha(x, rng, count: int = 100, max_candidates: int = MAX_CANDIDATES,
                    progress: Progress | None = None, hint: float | None = None) -> dict:
    """Spread of alpha (and x_min) over resamples of the data, x_min re-chosen each time.

    hint: x_min of the data (where each rescan starts; only speeds it up).
    """
    x = np.asarray(x, float)
    n = x.size
    al, xm = [], []
    if n == 0:
        return _boot_summary(al, xm)
    g = _Grouped(x)
    if hint is None:
        hint = scan_weighted(g.u, g.logu, g.counts(np.arange(n)), max_candidates)["xmin"]
    for b in range(count):
        w = g.counts(rng.integers(0, n, n))  # rng.choice(x, n, replace=True) draws exactly these
        keep = w > 0
        f = scan_weighted(g.u[keep], g.logu[keep], w[keep], max_candidates, hint)
        if np.isfinite(f["alpha"]):
            al.append(f["alpha"])
            xm.append(f["xmin"])
        if progress is not None:
            progress("bootstrap", b + 1, count)
    return _boot_summary(al, xm)


def _synthetic(g: _Grouped, rng, fit: dict, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One synthetic set (values, ln values, counts): the draws of the original gof loop, in its order."""
    k = rng.binomial(n, fit["n_tail"] / n)
    tail = power_law_sample(rng, fit["alpha"], fit["xmin"], k)
    w = np.zeros(g.u.size, np.int64)
    if n - k and g.u.size:
        w = g.counts(rng.integers(0, g.order.size, n - k))  # what rng.choice(body, n - k, replace=True) draws
    elif n - k:
        tail = np.concatenate([tail, power_law_sample(rng, fit["alpha"], fit["xmin"], n - k)])
    ut, wt = distinct(np.sort(tail))
    keep = w > 0
    ub, wb = g.u[keep], w[keep]
    if ub.size and ut.size and not ub[-1] < ut[0]:  # cannot happen (body < x_min <= draws); kept exact anyway
        u, w = distinct(np.sort(np.r_[np.repeat(ub, wb), tail]))
        return u, np.log(u), w
    return np.r_[ub, ut], np.r_[g.logu[keep], np.log(ut)], np.r_[wb, wt]


def gof_pvalue(x, fit: dict, rng, count: int = 100, max_candidates: int = MAX_CANDIDATES,
               progress: Progress | None = None) -> float:
    """Semi-parametric bootstrap p-value of the power-law fit (Clauset et al. Sec. 4.1).

    Synthetic sets of the same size: each point is, with probability
    n_tail/n, a draw from the fitted power law, else a draw from the data
    below x_min; each is refitted (x_min scanned) and p is the fraction whose
    KS distance is at least the data's.
    """
    x = np.asarray(x, float)
    x = x[x > 0]
    body = x[x < fit["xmin"]]
    g = _Grouped(body)
    worse = done = 0
    for b in range(count):
        u, logu, w = _synthetic(g, rng, fit, x.size)
        f = scan_weighted(u, logu, w, max_candidates, fit["xmin"])
        if np.isfinite(f["ks"]):
            done += 1
            worse += f["ks"] >= fit["ks"]
        if progress is not None:
            progress("gof", b + 1, count)
    return worse / done if done else math.nan


# ---- the reference: the original loops, each resample sorted and fully scanned -------------------
def full_scan_bootstrap(x, rng, count: int = 100, max_candidates: int = MAX_CANDIDATES) -> dict:
    """``bootstrap_alpha`` as originally written (for tests and the benchmark)."""
    x = np.asarray(x, float)
    al, xm = [], []
    for _ in range(count):
        f = exact_full_scan(rng.choice(x, x.size, replace=True), max_candidates)
        if np.isfinite(f["alpha"]):
            al.append(f["alpha"])
            xm.append(f["xmin"])
    return _boot_summary(al, xm)


def full_scan_gof(x, fit: dict, rng, count: int = 100, max_candidates: int = MAX_CANDIDATES) -> float:
    """``gof_pvalue`` as originally written (for tests and the benchmark)."""
    x = np.asarray(x, float)
    x = x[x > 0]
    n, nt = x.size, fit["n_tail"]
    body = x[x < fit["xmin"]]
    worse = done = 0
    for _ in range(count):
        k = rng.binomial(n, nt / n)
        synth = power_law_sample(rng, fit["alpha"], fit["xmin"], k)
        if n - k:
            synth = np.concatenate([synth, rng.choice(body, n - k, replace=True) if body.size else
                                    power_law_sample(rng, fit["alpha"], fit["xmin"], n - k)])
        f = exact_full_scan(synth, max_candidates)
        if np.isfinite(f["ks"]):
            done += 1
            worse += f["ks"] >= fit["ks"]
    return worse / done if done else math.nan
