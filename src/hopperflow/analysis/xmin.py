"""The x_min choice of the power-law tail: the Kolmogorov-Smirnov scan, full (reference) and pruned (used).

For each candidate x_min (a data value leaving at least ``MIN_TAIL``
points; at most ``max_candidates`` of them, evenly spaced in rank) the
tail is fitted by maximum likelihood and its KS distance D to the data
computed; x_min is the candidate with the smallest D (the first one on a
tie), as in Clauset, Shalizi & Newman (2009), Sec. 3.3.

``exact_full_scan`` evaluates D of every candidate on every tail point:
O(n x candidates).  It is the original code, kept as the reference the
tests and ``python -m hopperflow.analysis.bench`` compare against.

``scan_weighted`` gives the same answer, bit for bit, faster:
- it works on the distinct values with their counts, so a resample is a
  vector of counts over data sorted once (no re-sort) and tied values cost
  one evaluation (the ECDF step over a run of ties is largest at its ends,
  exactly the reference's per-point maximum);
- branch and bound: a candidate is dropped as soon as one point's
  deviation exceeds the smallest complete D found so far, since its own D
  can only be larger; the points where earlier candidates exceeded the
  bound are tried first, and candidates are visited outward from a good
  start (the x_min of the original data for a resample), so the bound is
  tight from the beginning and most candidates fall after a few points;
- the suffix sums of ln x are accumulated one data point at a time, in the
  reference's order, so alpha (and every D) is the same floating-point
  number.
Only the order of work differs, never a compared value, so the chosen
x_min, alpha and D equal the full scan's (tests/test_tails.py).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MIN_TAIL = 10  # fewest points a tail may have
MAX_CANDIDATES = 1000  # x_min candidates scanned
COARSE_STRIDE = 16  # the first pass over every 16th candidate only looks for a start


# ---- the reference: every candidate on every point ---------------------------------------------
@njit(cache=True)
def _scan(x, logx, cand):
    """For each candidate index k: (alpha, KS distance) of the tail x[k:]."""
    n = x.size
    suffix = np.zeros(n + 1)
    for i in range(n - 1, -1, -1):
        suffix[i] = suffix[i + 1] + logx[i]
    alphas = np.full(cand.size, np.nan)
    ds = np.full(cand.size, np.inf)
    for c in range(cand.size):
        k = cand[c]
        m = n - k
        lxm = logx[k]
        S = suffix[k] - m * lxm
        if S <= 0.0 or m < 2:
            continue
        a = 1.0 + (m - 1) / S
        e = 1.0 - a
        d = 0.0
        for i in range(k, n):
            F = 1.0 - math.exp(e * (logx[i] - lxm))
            j = i - k
            hi = (j + 1) / m - F
            lo = F - j / m
            if hi > d:
                d = hi
            if lo > d:
                d = lo
        alphas[c] = a
        ds[c] = d
    return alphas, ds


def _subsample(first: np.ndarray, max_candidates: int) -> np.ndarray:
    """At most max_candidates of the candidate positions, evenly spaced in rank."""
    if first.size > max_candidates:
        first = first[np.unique(np.linspace(0, first.size - 1, max_candidates).round().astype(int))]
    return first.astype(np.int64)


def _candidates(x_sorted: np.ndarray, max_candidates: int) -> np.ndarray:
    """Indices of the first occurrence of each distinct value leaving >= MIN_TAIL points."""
    n = x_sorted.size
    first = np.flatnonzero(np.r_[True, x_sorted[1:] != x_sorted[:-1]])
    return _subsample(first[first <= n - MIN_TAIL], max_candidates)


def _result(alpha: float, xmin: float, n_tail: int, ks: float) -> dict:
    return {"alpha": alpha, "alpha_err": (alpha - 1.0) / math.sqrt(n_tail), "xmin": xmin, "n_tail": n_tail, "ks": ks}


NO_FIT = {"alpha": math.nan, "alpha_err": math.nan, "xmin": math.nan, "n_tail": 0, "ks": math.nan}


def exact_full_scan(x, max_candidates: int = MAX_CANDIDATES) -> dict:
    """The reference x_min choice (original code): alpha, alpha_err, xmin, n_tail, ks."""
    x = np.sort(np.asarray(x, float))
    x = x[x > 0]
    if x.size < MIN_TAIL:
        return dict(NO_FIT)
    cand = _candidates(x, max_candidates)
    if cand.size == 0:
        return dict(NO_FIT)
    alphas, ds = _scan(x, np.log(x), cand)
    best = int(np.argmin(ds))
    if not np.isfinite(ds[best]):
        return dict(NO_FIT)
    k = int(cand[best])
    return _result(float(alphas[best]), float(x[k]), int(x.size - k), float(ds[best]))


# ---- the pruned scan over distinct values with counts ------------------------------------------
def distinct(x_sorted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct values of sorted data and how often each occurs."""
    if x_sorted.size == 0:
        return x_sorted, np.zeros(0, np.int64)
    starts = np.flatnonzero(np.r_[True, x_sorted[1:] != x_sorted[:-1]])
    return x_sorted[starts], np.diff(np.r_[starts, x_sorted.size]).astype(np.int64)


@njit(cache=True)
def _prefix_counts_and_log_suffix(logu, w):
    """cum[j]: points below value j; suffix[j]: sum of ln x over points from value j up.

    The sum adds one data point at a time from the top, the reference's
    order, so it is the same floating-point number.
    """
    d = logu.size
    cum = np.zeros(d + 1, np.int64)
    for j in range(d):
        cum[j + 1] = cum[j] + w[j]
    suffix = np.zeros(d + 1)
    s = 0.0
    for j in range(d - 1, -1, -1):
        for _ in range(w[j]):
            s += logu[j]
        suffix[j] = s
    return cum, suffix


@njit(cache=True)
def _raise_to(logu, cum, i, k, m, lxm, e, d, at):
    """(d, at) raised to the deviations at value i: ECDF just after it minus the fit (hi), the fit minus
    the ECDF just before it (lo), compared in the reference's order."""
    F = 1.0 - math.exp(e * (logu[i] - lxm))
    hi = (cum[i + 1] - k) / m - F
    lo = F - (cum[i] - k) / m
    if hi > d:
        d, at = hi, i
    if lo > d:
        d, at = lo, i
    return d, at


@njit(cache=True)
def _distance(logu, cum, j, e, bound, probes):
    """KS distance of the tail from value j, or (> bound, point) as soon as it is known to exceed bound.

    Returns (d, point, complete): d exact when complete, else only some
    point's deviation d > bound; point: where d was reached.
    """
    k = cum[j]
    m = cum[-1] - k
    lxm = logu[j]
    d, at = 0.0, j
    for p in probes:  # where earlier candidates were decided: likely large here too
        if p >= j:
            d, at = _raise_to(logu, cum, p, k, m, lxm, e, d, at)
            if d > bound:
                return d, at, False
    d = 0.0  # the full pass recomputes the probes, so d ends as exactly the reference's maximum
    for i in range(j, logu.size):
        d, at = _raise_to(logu, cum, i, k, m, lxm, e, d, at)
        if d > bound:
            return d, at, False
    return d, at, True


@njit(cache=True)
def _search(logu, cum, suffix, cand, start):
    """(position, D, alpha) of the smallest D over the candidates (first on a tie); position -1: none.

    Visits start, then outward on both sides: D grows away from the
    minimum, so the bound found near it prunes the far candidates early.
    """
    n = cum[-1]
    nc = cand.size
    best_c, best_d, best_a, best_at = -1, np.inf, np.nan, -1
    decisive = np.full(2, -1, np.int64)  # per side: where the last candidate there was decided
    probes = np.full(2, -1, np.int64)
    right, left = start, start - 1
    for step in range(nc):
        side = 1 if (step % 2 == 0 and right < nc) or left < 0 else 0
        if side == 1:
            c = right
            right += 1
        else:
            c = left
            left -= 1
        j = cand[c]
        m = n - cum[j]
        S = suffix[j] - m * logu[j]
        if S <= 0.0 or m < 2:
            continue
        a = 1.0 + (m - 1) / S
        probes[0], probes[1] = decisive[side], best_at
        d, at, complete = _distance(logu, cum, j, 1.0 - a, best_d, probes)
        decisive[side] = at
        if complete and (d < best_d or (d == best_d and c < best_c)):
            best_c, best_d, best_a, best_at = c, d, a, at
    return best_c, best_d, best_a


def weighted_candidates(cum: np.ndarray, max_candidates: int) -> np.ndarray:
    """The reference's candidates, as indices of distinct values: those leaving >= MIN_TAIL points."""
    n = int(cum[-1])
    count = int(np.searchsorted(cum[:-1], n - MIN_TAIL, "right"))
    return _subsample(np.arange(count), max_candidates)


def scan_weighted(u, logu, w, max_candidates: int = MAX_CANDIDATES, hint: float | None = None) -> dict:
    """x_min choice for distinct positive values u (sorted), ln u and counts w (all > 0): as ``exact_full_scan``.

    hint: a value near the expected x_min (a resample's original x_min),
    where the scan starts; without one a coarse pass picks the start.  It
    changes the speed only, never the result.
    """
    w = np.asarray(w, np.int64)
    cum, suffix = _prefix_counts_and_log_suffix(logu, w)
    if cum[-1] < MIN_TAIL:
        return dict(NO_FIT)
    cand = weighted_candidates(cum, max_candidates)
    if cand.size == 0:
        return dict(NO_FIT)
    if hint is not None and np.isfinite(hint):
        start = min(int(np.searchsorted(u[cand], hint)), cand.size - 1)
    else:
        coarse = cand[::COARSE_STRIDE]
        c, _, _ = _search(logu, cum, suffix, coarse, coarse.size // 2)
        start = max(c, 0) * COARSE_STRIDE
    c, d, a = _search(logu, cum, suffix, cand, start)
    if c < 0:
        return dict(NO_FIT)
    j = int(cand[c])
    return _result(float(a), float(u[j]), int(cum[-1] - cum[j]), float(d))


def pruned_scan(x, max_candidates: int = MAX_CANDIDATES, hint: float | None = None) -> dict:
    """``exact_full_scan``'s result by the pruned scan."""
    x = np.sort(np.asarray(x, float))
    u, w = distinct(x[x > 0])
    return scan_weighted(u, np.log(u), w, max_candidates, hint)
