"""A trend over a sweep's points, tested by permutation: Spearman's rho of the per-point estimates against the
swept parameter, and its exact null distribution under exchangeable points.

Why not a bootstrap of rho over the runs at every point: the calibration study
(hopperflow.studies.calibration, docs/generated/calibration.md) measured how often that decides a sign claim when
there is no trend, and over 6 points it decides 1.3 to 1.9 times as often as its level allows.  The permutation
test is exact by construction when the points are exchangeable (no trend, each point's estimate from the same
population): every ordering of the observed values is then equally likely, so the p-value is the fraction of
orderings with a rho at least as extreme.  Ties (P_clog = 0 at several g) are kept as ties: the null is of the
observed values' own ranks.  What it does not promise: a trend in the mean with unequal noise across points is
not exactly exchangeable under its null, and the test says nothing of the trend's size (claims that need a size
compare two points by Student t).  The smallest p-value over K points is 1/K!, so a trend over 4 points can
never be shown at 95% two-sided (2/24 > 0.05): such a claim is unresolved whatever the data.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

EXACT_POINTS = 9  # up to 9! = 362880 orderings enumerated; beyond, Monte Carlo orderings
MONTE_CARLO = 200_000


def spearman_rho(x, y) -> float:
    """Spearman's rho of y against x (average ranks for ties); NaN for fewer than 3 points or a constant side."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3 or not np.isfinite(y).all() or np.ptp(y) == 0 or np.ptp(x) == 0:
        return math.nan
    return round(float(_rho_rows(stats.rankdata(x), stats.rankdata(y)[None, :])[0]), 12)  # 1, not 1 - 1e-16


def _rho_rows(rx: np.ndarray, ry: np.ndarray) -> np.ndarray:
    """Pearson's r of the ranks ``rx`` (K,) against each row of ``ry`` (..., K)."""
    dx = rx - rx.mean()
    dy = ry - ry.mean(-1, keepdims=True)
    return (dy * dx).sum(-1) / math.sqrt((dx**2).sum()) / np.sqrt((dy**2).sum(-1))


EPS = 1e-12  # rho of equal rank sums computed in different orders


def tail_counts(null, rho):
    """How many of the ``null`` rhos (sorted) lie at or above ``rho`` and at or below it, within EPS: the two
    one-sided tails of a permutation test; ``rho`` may be an array (the calibration study's ensembles)."""
    up = null.size - np.searchsorted(null, np.asarray(rho) - EPS, side="left")
    down = np.searchsorted(null, np.asarray(rho) + EPS, side="right")
    return up, down


def untied_null(k: int) -> np.ndarray:
    """The sorted rho of every ordering of k untied points."""
    return np.sort(null_rhos(np.arange(k), np.arange(k)))


def null_rhos(x, y, rng=None) -> np.ndarray:
    """rho of every ordering of y's values against x (all K! for K <= EXACT_POINTS, else MONTE_CARLO random
    orderings from ``rng``)."""
    rx, ry = stats.rankdata(np.asarray(x, float)), stats.rankdata(np.asarray(y, float))
    k = ry.size
    if k <= EXACT_POINTS:
        perms = np.array(list(itertools.permutations(range(k))), np.int8)
    else:
        rng = rng if rng is not None else np.random.default_rng(0)
        perms = rng.permuted(np.tile(np.arange(k), (MONTE_CARLO, 1)), axis=1)
    return _rho_rows(rx, ry[perms])


@dataclass(frozen=True)
class RankTrend:
    """The observed rho over a sweep's points and its permutation null: the claims' p-values for a sign band
    (rho > 0, rho < 0) or for a no-trend band (|rho| <= c: only a detected trend decides, as disagreement).
    It has no interval for rho (``ppf`` is NaN): the ledger shows none."""

    rho: float
    null: np.ndarray = field(repr=False)  # sorted
    exact: bool = True  # every ordering enumerated (else MONTE_CARLO random ones)
    method = "permutation test"

    def defined(self) -> bool:
        return math.isfinite(self.rho) and self.null.size > 0

    def tail(self, side: str) -> float:
        """One-sided p-value: the fraction of orderings with rho at least as far to ``side`` ("+" or "-") as
        observed (ties count, so it is never below the chance of the observed ordering)."""
        up, down = tail_counts(self.null, self.rho)
        k = int(up if side == "+" else down)
        if self.exact:
            return float(k / self.null.size)
        return float((k + 1) / (self.null.size + 1))  # Monte Carlo orderings: never 0

    def p_values(self, low: float, high: float) -> tuple[float, float]:
        """(p for agreement, p for disagreement) with the band [low, high], two-sided as the ledger's others."""
        up, down = self.tail("+"), self.tail("-")
        if low == 0.0 and high == math.inf:  # rho > 0
            return min(1.0, 2.0 * up), min(1.0, 2.0 * down)
        if high == 0.0 and low == -math.inf:  # rho < 0
            return min(1.0, 2.0 * down), min(1.0, 2.0 * up)
        # no trend: a permutation test cannot show that; a trend either way disagrees
        return 1.0, min(1.0, 2.0 * min(up, down))

    def ppf(self, q: float) -> float:
        return math.nan

    def cdf(self, x):
        raise TypeError("RankTrend has no distribution of rho; use p_values")


def rank_trend(x, y, rng=None) -> RankTrend | None:
    """The RankTrend of per-point estimates y against x, or None if rho is undefined there."""
    rho = spearman_rho(x, y)
    if not math.isfinite(rho):
        return None
    return RankTrend(rho, np.sort(null_rhos(x, y, rng)), exact=len(y) <= EXACT_POINTS)
