"""One estimator for an ensemble of independent runs (seeds) at one parameter point.

Samples within one run are correlated (g drifts slowly, avalanches cluster
exits), runs with different seeds are not; so every uncertainty here comes
from the spread between whole runs, never from the samples of one run
(which observable is estimated how is analysis.observables'; P_clog is a
ratio of sums over runs there, its standard error from the runs too):

- <g>, the flux (one number per run): the mean over runs, its
  standard error s/sqrt(n) and its Student-t interval (t at n - 1 degrees
  of freedom, ``StudentT``); a smooth function of independent means (a
  ratio, a sum) by the delta method with Welch-Satterthwaite degrees of
  freedom (``delta_t``).  Bootstrap replicates of the mean (resampled runs)
  are kept too, for what only a bootstrap can give (a rank correlation over
  points).
- alpha (and any statistic of the exit intervals): the intervals of all runs
  pooled into one fit (``tails.fit_intervals``, x_min chosen by KS); its
  interval from a bootstrap over whole runs: draw n runs from the n with
  replacement, pool their intervals, refit (x_min re-chosen), ``replicates``
  times; the central percentiles of the refits.  Each run's own fit is kept
  as the spread over seeds.
- the spread (standard deviation) over runs at one point: its chi-square
  interval (``SdChi2``), exact for normal per-run values; a bootstrap
  cannot give it (a resample of one run repeated has spread 0).

A bootstrap over n runs can only be as good as the n runs.  A resample made
of one run repeated has probability n * n**-n = n**(1 - n)
(``one_run_resample``), and such resamples are the bootstrap's extremes, so
a percentile interval whose tail (1 - confidence)/2 is smaller than that is
just [least run, largest run] and does not deliver its confidence
(``bootstrap_resolves``).  ``MIN_RUNS_BOOTSTRAP`` = 4 is the fewest runs
whose bootstrap resolves one 95% interval (4**-3 = 1.6% < 2.5%; 3 runs:
11%); a stricter level needs more (``min_runs_bootstrap``: 6 runs down to a
two-sided 0.026%).  Below it the replicates are NaN, so the interval is NaN
and a claim resting on it is unresolved (analysis.claims).  A standard
error and a t interval need ``MIN_RUNS_SE`` (2) runs.  n is always returned
with the estimate.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

from .tails import CLASS_RULE, broad_comparison, fit_intervals, fit_power_law

CONFIDENCE = 0.95  # of every interval the study states
MIN_RUNS_BOOTSTRAP = 4  # fewest runs a bootstrap over runs is made from (resolves one 95% interval)
MIN_RUNS_SE = 2  # fewest runs a standard error (and a t interval) over runs is stated for
# resamples of the bootstrap over runs: a bootstrap p-value is resolved to 2/(R + 1) (the Monte Carlo p-value),
# so R must put that below Holm's first level for a ledger of ~35 claims, 0.05/35 = 0.0014 (R = 4000: 0.0005)
RUN_REPLICATES = 4000
RESAMPLING_SEED = 0  # of every resampling stream (keyed_rng)


def one_run_resample(n: int) -> float:
    """The probability that a resample of n runs is one run repeated, n * n**-n (1 for n <= 1)."""
    return 1.0 if n <= 1 else float(n) ** (1 - n)


def monte_carlo_p(k, replicates: int, n: int):
    """The two-sided Monte Carlo p-value of ``k`` of ``replicates`` bootstrap replicates in a tail, 2 (k + 1)/(R + 1)
    (never 0; Davison & Hinkley, ch. 4), at least 2 n^(1 - n), the smallest two-sided level a bootstrap over n runs
    resolves, and at most 1. ``k`` may be an array (the calibration study's ensembles)."""
    p = np.clip(2.0 * (np.asarray(k, float) + 1.0) / (replicates + 1), 2.0 * one_run_resample(n), 1.0)
    return float(p) if p.ndim == 0 else p


def bootstrap_resolves(n: int, confidence: float) -> bool:
    """Whether a percentile bootstrap over n runs can deliver a two-sided ``confidence`` interval: its tail
    (1 - confidence)/2 is at least the probability of a resample of one run repeated."""
    return n >= MIN_RUNS_BOOTSTRAP and (1.0 - confidence) / 2.0 >= one_run_resample(n)


def min_runs_bootstrap(confidence: float) -> int:
    """The fewest runs whose bootstrap resolves a two-sided ``confidence`` interval."""
    n = MIN_RUNS_BOOTSTRAP
    while not bootstrap_resolves(n, confidence):
        n += 1
    return n


@dataclass(frozen=True)
class StudentT:
    """A mean over runs (or a smooth function of independent means): loc + scale T, T Student's t at ``dof``
    degrees of freedom; its quantiles are the t interval, its cdf gives the claims their p-values."""

    loc: float
    scale: float
    dof: float
    method = "Student t"

    def cdf(self, x):
        x = np.asarray(x, float)
        if self.scale == 0:
            return (x >= self.loc).astype(float)
        return stats.t.cdf((x - self.loc) / self.scale, self.dof)

    def ppf(self, q: float) -> float:
        return float(self.loc + self.scale * stats.t.ppf(q, self.dof)) if self.scale else float(self.loc)

    def defined(self) -> bool:
        return all(math.isfinite(v) for v in (self.loc, self.scale, self.dof)) and self.dof > 0


@dataclass(frozen=True)
class LogStudentT:
    """A positive quantity whose log is the StudentT ``log`` (a ratio of positive means, by the delta method
    on its log): its interval, exp of the t interval, is never negative and is symmetric in the factor, as
    the ratio claims' bands are (the delta method on the ratio itself can reach below 0)."""

    log: StudentT
    method = "Student t on the log"

    def cdf(self, x):
        x = np.asarray(x, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = self.log.cdf(np.log(np.where(x > 0, x, 1.0)))
        return np.where(x > 0, c, 0.0)

    def ppf(self, q: float) -> float:
        return float(np.exp(self.log.ppf(q)))

    def defined(self) -> bool:
        return self.log.defined()


def log_ratio_t(a: StudentT, b: StudentT) -> LogStudentT | None:
    """a / b of two positive independent means (or functions of means), on the log: None if either is <= 0."""
    t = delta_t(lambda x, y: np.log(x / y) if x > 0 and y > 0 else math.nan, [a, b])
    return None if t is None else LogStudentT(t)


@dataclass(frozen=True)
class PoissonRate:
    """A rate per trial from ``events`` in ``trials`` pooled over ``runs_n`` runs: exact for a Poisson count
    (Garwood's chi-square quantiles, its interval; conservative, as every exact interval of a discrete count),
    so a claim can be decided with no event seen, where a t interval over runs has no spread to measure.  With
    ``runs`` (Student t over the runs' own rates, when an event was seen) a decision needs both tests, which
    reduces, without removing, the excess misses of the Poisson test on bursty, over-dispersed counts
    (observables.pooled_rate; the calibration study's ``poisson`` rows)."""

    events: int
    trials: int
    runs: StudentT | None = None
    runs_n: int = 0
    method = "exact Poisson and t"

    @property
    def rate(self) -> float:
        return self.events / self.trials if self.trials > 0 else math.nan

    def defined(self) -> bool:
        return self.trials > 0

    def ppf(self, q: float) -> float:
        k, t = self.events, self.trials
        if q < 0.5:
            return float(stats.chi2.ppf(q, 2 * k) / (2 * t)) if k else 0.0
        return float(stats.chi2.ppf(q, 2 * k + 2) / (2 * t))

    def p_values(self, low: float, high: float) -> tuple[float, float]:
        """(p for agreement, p for disagreement) with the band [low, high], two-sided as the ledger's others:
        agreement needs the rate shown below ``high`` (P(X <= k) at high) and above ``low`` (P(X >= k) at low;
        nothing to show at low = 0, a rate being never negative); disagreement the rate shown beyond either
        end.  With ``runs``, the larger of the two tests' p-values, each way."""
        k, t = self.events, self.trials
        finite = math.isfinite(high)
        agree = max(float(stats.poisson.cdf(k, high * t)) if finite else 0.0,
                    float(stats.poisson.sf(k - 1, low * t)) if low > 0 else 0.0)
        disagree = min(float(stats.poisson.sf(k - 1, high * t)) if finite else 1.0,
                       float(stats.poisson.cdf(k, low * t)) if low > 0 else 1.0)
        if self.runs is not None:
            below = float(self.runs.cdf(low)) if low > 0 else 0.0
            above = 1.0 - float(self.runs.cdf(high)) if finite else 0.0
            agree, disagree = max(agree, below, above), max(disagree, min(1.0 - below, 1.0 - above))
        return min(1.0, 2.0 * agree), min(1.0, 2.0 * disagree)


@dataclass(frozen=True)
class SdChi2:
    """sigma from the standard deviation ``sd`` of n runs: dof sd^2 / sigma^2 is chi-square at dof = n - 1 for
    normal values; cdf(x) is the confidence that sigma <= x."""

    sd: float
    dof: int
    method = "chi-square"

    def cdf(self, x):
        x = np.asarray(x, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(x > 0, stats.chi2.sf(self.dof * self.sd**2 / x**2, self.dof), 0.0)

    def ppf(self, q: float) -> float:
        with np.errstate(divide="ignore"):
            return float(self.sd * math.sqrt(self.dof / stats.chi2.isf(q, self.dof)))

    def defined(self) -> bool:
        return math.isfinite(self.sd) and self.sd >= 0 and self.dof > 0


def dist_interval(dist, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The central ``confidence`` interval of a StudentT, LogStudentT, SdChi2 or PoissonRate."""
    a = (1.0 - confidence) / 2.0
    return dist.ppf(a), dist.ppf(1.0 - a)


def delta_t(fn: Callable, parts: Sequence[StudentT]) -> StudentT | None:
    """fn of independent means by the delta method: its standard error from the gradient (central
    differences), degrees of freedom by Welch-Satterthwaite; None where fn or its gradient is undefined."""
    x = np.array([p.loc for p in parts], float)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = float(fn(*x))
        var = np.zeros(len(parts))
        for i, p in enumerate(parts):
            if p.scale == 0:
                continue
            h = 1e-6 * (abs(x[i]) + p.scale)
            up, dn = x.copy(), x.copy()
            up[i] += h
            dn[i] -= h
            var[i] = ((float(fn(*up)) - float(fn(*dn))) / (2 * h) * p.scale) ** 2
    if not (math.isfinite(value) and np.isfinite(var).all()):
        return None
    dofs = np.array([p.dof for p in parts], float)
    total = float(var.sum())
    dof = total**2 / float((var**2 / dofs).sum()) if total > 0 else float(dofs.min())
    return StudentT(value, math.sqrt(total), dof)


@dataclass(frozen=True)
class Ensemble:
    """A statistic of n runs: its estimate, each run's own value, and bootstrap replicates over runs.

    ``replicates`` has one value per resample of the runs (NaN throughout
    when n < MIN_RUNS_BOOTSTRAP); ``se`` is the standard error over runs for
    a mean, the replicates' standard deviation for a pooled fit; ``t_dof``
    (n - 1 for a mean, NaN for a pooled fit) makes the interval Student t
    rather than the bootstrap's percentiles.
    """

    estimate: float
    per_run: np.ndarray
    replicates: np.ndarray
    n: int
    se: float
    t_dof: float = math.nan

    @property
    def method(self) -> str:
        return "Student t over runs" if math.isfinite(self.t_dof) else "bootstrap over runs"

    def interval(self, confidence: float = CONFIDENCE) -> tuple[float, float]:
        if math.isfinite(self.t_dof):
            t = StudentT(self.estimate, self.se, self.t_dof)
            return dist_interval(t, confidence) if t.defined() else (math.nan, math.nan)
        return percentile_interval(self.replicates, confidence)


def percentile_interval(replicates, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The central ``confidence`` interval of bootstrap replicates, over those that are defined (not NaN;
    +-inf is a value); NaN if half of them or more are undefined (too few runs gives all NaN)."""
    r = np.asarray(replicates, float)
    r = r[~np.isnan(r)]
    if r.size == 0 or 2 * r.size <= np.asarray(replicates).size:
        return math.nan, math.nan
    a = 100.0 * (1.0 - confidence) / 2.0
    lo, hi = np.percentile(r, [a, 100.0 - a], method="linear" if np.isfinite(r).all() else "nearest")
    return float(lo), float(hi)


def resample_indices(n: int, count: int, rng) -> np.ndarray:
    """(count, n) indices of runs drawn with replacement: one row per bootstrap resample."""
    return rng.integers(0, n, (count, n))


def default_rng(rng):
    return np.random.default_rng(0) if rng is None else rng


def _key_part(k):
    """A key's part as text that is the same for equal parameter values (floats to 12 significant digits)."""
    if isinstance(k, bool | np.bool_):
        return str(bool(k))
    if isinstance(k, int | np.integer):
        return str(int(k))
    if isinstance(k, float | np.floating):
        return f"{float(k):.12g}"
    if isinstance(k, Mapping):
        return [[str(a), _key_part(b)] for a, b in sorted(k.items())]
    if isinstance(k, tuple | list):
        return [_key_part(x) for x in k]
    return str(k)


def keyed_rng(*key) -> np.random.Generator:
    """The resampling stream of what it resamples, named by ``key`` (a figure, a quantity, its parameter values;
    a claim's id): the same key gives the same stream wherever it is drawn, and adding or reordering other
    points or claims changes no other stream (the key's SHA-256 seeds the generator with RESAMPLING_SEED)."""
    digest = hashlib.sha256(json.dumps(_key_part(list(key))).encode()).digest()
    return np.random.default_rng([RESAMPLING_SEED, *np.frombuffer(digest[:16], np.uint32).tolist()])


def mean_over_runs(values, replicates: int = RUN_REPLICATES, rng=None,
                   min_runs: int = MIN_RUNS_BOOTSTRAP) -> Ensemble:
    """The mean of one value per run, its standard error (t interval at n - 1 degrees of freedom) and
    bootstrap replicates; a run without a value (NaN) keeps its place in ``per_run`` but does not count."""
    every = np.asarray(values, float)
    v = every[np.isfinite(every)]
    n = v.size
    est = float(v.mean()) if n else math.nan
    se = float(v.std(ddof=1) / math.sqrt(n)) if n >= MIN_RUNS_SE else math.nan
    if n >= min_runs:
        reps = v[resample_indices(n, replicates, default_rng(rng))].mean(axis=1)
    else:
        reps = np.full(replicates, math.nan)
    return Ensemble(est, every, reps, n, se, float(n - 1) if n >= MIN_RUNS_SE else math.nan)


def bootstrap_runs(runs: Sequence, statistic: Callable[[list], float], replicates: int = RUN_REPLICATES,
                   rng=None, min_runs: int = MIN_RUNS_BOOTSTRAP) -> np.ndarray:
    """``statistic`` of ``replicates`` resamples of the runs (each drawn with replacement); NaN if too few runs."""
    n = len(runs)
    if n < min_runs:
        return np.full(replicates, math.nan)
    idx = resample_indices(n, replicates, default_rng(rng))
    return np.array([statistic([runs[i] for i in row]) for row in idx], float)


def replicate_sd(reps: np.ndarray) -> float:
    """The spread of the replicates that are finite (NaN if fewer than half are)."""
    ok = reps[np.isfinite(reps)]
    return float(np.std(ok, ddof=1)) if ok.size > 1 and 2 * ok.size > reps.size else math.nan


def _pool(runs) -> np.ndarray:
    return np.concatenate([np.asarray(r, float) for r in runs]) if len(runs) else np.zeros(0)


def alpha_of_runs(runs) -> float:
    """The power-law exponent of the runs' intervals pooled (x_min by KS): what pooled_alpha resamples."""
    return fit_power_law(_pool(runs))["alpha"]


def pooled_alpha(run_intervals: Sequence, replicates: int = RUN_REPLICATES, rng=None, bootstrap: int = 0,
                 min_runs: int = MIN_RUNS_BOOTSTRAP) -> tuple[dict, Ensemble]:
    """Every fit of the pooled intervals (``fit_intervals``, ``bootstrap`` resamples of the x_min choice),
    and alpha as an Ensemble: the pooled alpha, each run's alpha, refits of resampled runs."""
    rng = default_rng(rng)
    fit = fit_intervals(_pool(run_intervals), rng=rng, bootstrap=bootstrap)
    per_run = np.array([fit_power_law(np.asarray(x, float))["alpha"] for x in run_intervals], float)
    reps = bootstrap_runs(list(run_intervals), alpha_of_runs, replicates, rng, min_runs)
    se = replicate_sd(reps)
    return fit, Ensemble(float(fit["alpha"]), per_run, reps, len(run_intervals), se)


def broad_lr(x) -> float:
    """Mean log-likelihood ratio per interval, power law over exponential, on the broad sample.

    The sample above its ``CLASS_RULE["body_quantile"]`` quantile, both
    models fitted there by maximum likelihood (the broad comparison of
    ``tails.classify``), divided by the intervals compared so that runs of
    different lengths compare: > 0 favours the power law, < 0 the
    exponential.  NaN when no fit is possible.
    """
    x = np.asarray(x, float)
    x = x[x > 0]
    if x.size < 2:
        return math.nan
    c = broad_comparison(x, CLASS_RULE["body_quantile"])
    n = int((x >= c["xmin"]).sum())
    return float(c["R"]) / n if n and math.isfinite(c["R"]) else math.nan


def pooled_broad_lr(run_intervals: Sequence, replicates: int = RUN_REPLICATES, rng=None,
                    min_runs: int = MIN_RUNS_BOOTSTRAP) -> Ensemble:
    """``broad_lr`` of the pooled intervals, of each run, and of resampled runs."""
    runs = list(run_intervals)
    per_run = np.array([broad_lr(x) for x in runs], float)
    reps = bootstrap_runs(runs, lambda rs: broad_lr(_pool(rs)), replicates, rng, min_runs)
    return Ensemble(broad_lr(_pool(runs)), per_run, reps, len(runs), replicate_sd(reps))


def grid_arrays(grid: np.ndarray, width: int, confidence: float = CONFIDENCE) -> dict[str, np.ndarray]:
    """The Ensembles of a grid of points (an object array, None where a point has no runs) as arrays:
    ``estimate``, ``se``, ``ci_low``, ``ci_high``, ``n`` of the grid's shape, ``per_run`` with a last axis of
    ``width`` runs (NaN-padded) and ``replicates`` with a last axis of RUN_REPLICATES."""
    shape = grid.shape
    out = {k: np.full(shape, math.nan) for k in ("estimate", "se", "ci_low", "ci_high", "n")}
    out["per_run"] = np.full(shape + (width,), math.nan)
    out["replicates"] = np.full(shape + (RUN_REPLICATES,), math.nan)
    for idx in np.ndindex(shape):
        e = grid[idx]
        if e is None:
            continue
        out["per_run"][idx][: e.per_run.size] = e.per_run
        out["replicates"][idx][: e.replicates.size] = e.replicates
        out["estimate"][idx], out["se"][idx], out["n"][idx] = e.estimate, e.se, e.n
        out["ci_low"][idx], out["ci_high"][idx] = e.interval(confidence)
    return out


def grid_method(grid: np.ndarray) -> str:
    """How the intervals of a grid of Ensembles are made: the one method of the points that have an interval
    (a mean over one run has none, and does not decide it), or the methods when they differ."""
    methods = {e.method for e in grid.flat if e is not None and math.isfinite(e.interval()[0])}
    if len(methods) <= 1:
        return next(iter(methods), next((e.method for e in grid.flat if e is not None), "bootstrap over runs"))
    return " or ".join(sorted(methods))
