"""Measured coverage of the intervals over runs: how often each method's interval misses a known truth.

An interval "at level L" promises to miss the true value in at most 1 - L
of the ensembles it is made from. With 8 runs per point that promise is
not automatic: the percentile bootstrap over runs spreads its replicates
by the runs' spread with n, not n - 1, in the denominator and has no t
tails, so at the levels Holm's procedure asks of the ledger (0.998 and
stricter) it misses several times too often. This module draws synthetic
ensembles whose truth is known, applies each interval method to every
ensemble at once (vectorised over ensembles, so that the 10,000 ensembles
a level of 0.998 needs cost seconds), and counts the misses:

- ``METHODS``: the interval of a mean over n runs by Student's t (what
  ``ensemble.StudentT`` gives), the percentile bootstrap over runs (what
  ``ensemble.percentile_interval`` gives of the bootstrap replicates), the
  studentized bootstrap (bootstrap-t), BCa and the jackknife;
- ``miss_rate``: the fraction of ensembles whose interval misses the truth,
  with its Monte Carlo standard error and an exact (Clopper-Pearson) 95%
  interval, and whether the method *delivers* its level: its miss rate is
  not above nominal beyond Monte Carlo error (the exact interval's lower end
  at most the nominal rate).

The populations are the caller's: ``draw`` is a function of (rng, M, n)
returning M ensembles of n per-run values whose population mean is
``truth``; ``skew_normal`` makes one with a given mean, spread and skewness,
for shapes like those of the real per-run values.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

Draw = Callable[[np.random.Generator, int, int], np.ndarray]


def _tails(level: float) -> tuple[float, float]:
    a = (1.0 - level) / 2.0
    return a, 1.0 - a


def t_interval(x: np.ndarray, level: float, rng=None, replicates: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Student's t interval of the mean of each row of ``x`` (M x n): mean -+ t_{n-1} s / sqrt(n)."""
    n = x.shape[1]
    m, se = x.mean(1), x.std(1, ddof=1) / math.sqrt(n)
    q = stats.t.ppf(_tails(level)[1], n - 1)
    return m - q * se, m + q * se


def jackknife_interval(x: np.ndarray, level: float, rng=None, replicates: int = 0):
    """The jackknife standard error with t at n - 1. For a mean it is Student's t exactly (the leave-one-out
    means spread by s / (n - 1)); it is listed so that the table shows that, not to be a different method."""
    n = x.shape[1]
    loo = (x.sum(1, keepdims=True) - x) / (n - 1)
    se = np.sqrt((n - 1) / n * ((loo - loo.mean(1, keepdims=True)) ** 2).sum(1))
    q = stats.t.ppf(_tails(level)[1], n - 1)
    m = x.mean(1)
    return m - q * se, m + q * se


def _resampled_means(x: np.ndarray, replicates: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """Bootstrap means (M x R) of each row of ``x``, runs drawn with replacement, and the resamples' own
    standard errors (for bootstrap-t)."""
    m_, n = x.shape
    idx = rng.integers(0, n, (m_, replicates, n))
    xs = np.take_along_axis(x[:, None, :], idx, axis=2)
    return xs.mean(2), xs.std(2, ddof=1) / math.sqrt(n)


def percentile_interval(x: np.ndarray, level: float, rng=None, replicates: int = 2000):
    """The central ``level`` percentiles of the bootstrap means (ensemble.percentile_interval's rule)."""
    bm, _ = _resampled_means(x, replicates, rng)
    lo, hi = _tails(level)
    return np.quantile(bm, lo, axis=1), np.quantile(bm, hi, axis=1)


def bootstrap_t_interval(x: np.ndarray, level: float, rng=None, replicates: int = 2000):
    """The studentized bootstrap: the quantiles of (mean* - mean) / se* set the interval's ends in units of the
    ensemble's own standard error. A resample of one run repeated has se* = 0; its t* is dropped (NaN)."""
    n = x.shape[1]
    m, se = x.mean(1), x.std(1, ddof=1) / math.sqrt(n)
    bm, bse = _resampled_means(x, replicates, rng)
    with np.errstate(divide="ignore", invalid="ignore"):
        tstar = np.where(bse > 0, (bm - m[:, None]) / bse, np.nan)
    lo, hi = _tails(level)
    q_lo, q_hi = np.nanquantile(tstar, lo, axis=1), np.nanquantile(tstar, hi, axis=1)
    return m - q_hi * se, m - q_lo * se


def bca_interval(x: np.ndarray, level: float, rng=None, replicates: int = 2000):
    """The bias-corrected and accelerated percentile bootstrap (Efron): the percentile levels moved by the
    bias z0 (the share of replicates below the estimate) and the acceleration a (the jackknife's skewness)."""
    n = x.shape[1]
    m = x.mean(1)
    bm, _ = _resampled_means(x, replicates, rng)
    below = (bm < m[:, None]).mean(1) + 0.5 * (bm == m[:, None]).mean(1)
    z0 = stats.norm.ppf(np.clip(below, 1.0 / replicates, 1.0 - 1.0 / replicates))
    loo = (x.sum(1, keepdims=True) - x) / (n - 1)
    d = loo.mean(1, keepdims=True) - loo
    with np.errstate(divide="ignore", invalid="ignore"):
        acc = np.nan_to_num((d**3).sum(1) / (6.0 * ((d**2).sum(1)) ** 1.5))
    ends = []
    for q in _tails(level):
        z = stats.norm.ppf(q)
        adj = stats.norm.cdf(z0 + (z0 + z) / (1.0 - acc * (z0 + z)))
        ends.append(np.array([np.quantile(b, p) for b, p in zip(bm, adj)]))
    return ends[0], ends[1]


METHODS: dict[str, Callable] = {
    "Student t": t_interval,
    "jackknife": jackknife_interval,
    "percentile bootstrap": percentile_interval,
    "bootstrap-t": bootstrap_t_interval,
    "BCa": bca_interval,
}


@dataclass(frozen=True)
class Coverage:
    """One method's misses at one level: ``misses`` of ``ensembles`` intervals missed the truth."""

    method: str
    n: int
    level: float
    ensembles: int
    misses: int
    sided: bool = False  # one tail counted (a sign decided): nominal (1 - level)/2

    @property
    def nominal(self) -> float:
        return (1.0 - self.level) / (2.0 if self.sided else 1.0)

    @property
    def rate(self) -> float:
        return self.misses / self.ensembles

    @property
    def mc_se(self) -> float:
        """The Monte Carlo standard error of the miss rate, binomial at the nominal rate (what the rate would
        scatter by if the method delivered exactly its level)."""
        return math.sqrt(self.nominal * (1.0 - self.nominal) / self.ensembles)

    def exact_interval(self, confidence: float = 0.95) -> tuple[float, float]:
        """Clopper-Pearson interval of the true miss rate."""
        ci = stats.binomtest(self.misses, self.ensembles).proportion_ci(confidence, method="exact")
        return float(ci.low), float(ci.high)

    @property
    def delivers(self) -> bool:
        """The measured miss rate is not above nominal beyond Monte Carlo error: the exact 95% interval of the
        true rate reaches down to the nominal rate."""
        return self.exact_interval()[0] <= self.nominal


def miss_rate(method: str, draw: Draw, truth: float, n: int, level: float, ensembles: int, rng,
              replicates: int = 2000, chunk: int = 500) -> Coverage:
    """How often ``method``'s interval at ``level``, made from ``n`` runs drawn by ``draw``, misses ``truth``,
    over ``ensembles`` synthetic ensembles (made ``chunk`` at a time, to bound the bootstrap's memory)."""
    fn = METHODS[method]
    misses = 0
    done = 0
    while done < ensembles:
        m_ = min(chunk, ensembles - done)
        x = draw(rng, m_, n)
        lo, hi = fn(x, level, rng=rng, replicates=replicates)
        misses += int(np.count_nonzero(~((lo <= truth) & (truth <= hi))))
        done += m_
    return Coverage(method, n, level, ensembles, misses)


def skew_normal(mean: float, sd: float, skewness: float) -> Draw:
    """Per-run values from the skew-normal distribution with this mean, standard deviation and skewness
    (|skewness| below 0.995, the family's limit), drawn as M ensembles of n."""
    g = float(np.clip(skewness, -0.99, 0.99))
    # the skew-normal's skewness in terms of delta = a / sqrt(1 + a^2), solved for delta
    r = (2.0 * abs(g) / (4.0 - math.pi)) ** (1.0 / 3.0)
    delta = math.copysign(math.sqrt(math.pi / 2.0 * r**2 / (1.0 + r**2)), g)
    a = delta / math.sqrt(1.0 - delta**2)
    dist = stats.skewnorm(a)
    scale = sd / dist.std()
    loc = mean - scale * dist.mean()

    def draw(rng, m_, n):
        return loc + scale * dist.rvs(size=(m_, n), random_state=rng)

    return draw


@dataclass(frozen=True)
class Row(Coverage):
    """One row of the calibration study's table (hopperflow.studies.calibration): a method's misses on one kind
    of statistic and population."""

    statistic: str = field(kw_only=True)  # mean, rank, alpha, ledger, ratio, tail form, law choice, ...
    shape: str = field(kw_only=True)  # the population, in words
