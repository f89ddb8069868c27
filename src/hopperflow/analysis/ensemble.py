"""One estimator for an ensemble of independent runs (seeds) at one parameter point.

Samples within one run are correlated (g drifts slowly, avalanches cluster
exits), runs with different seeds are not; so every uncertainty here comes
from the spread between whole runs, never from the samples of one run:

- alpha (and any statistic of the exit intervals): the intervals of all runs
  pooled into one fit (``tails.fit_intervals``, x_min chosen by KS); its
  interval from a bootstrap over whole runs: draw n runs from the n with
  replacement, pool their intervals, refit (x_min re-chosen), ``replicates``
  times; the 2.5th and 97.5th percentiles of the refits are the 95%
  interval.  Each run's own fit is kept as the spread over seeds.
- <g>, the flux, P_clog (one number per run): the mean over runs, its
  standard error s/sqrt(n), and bootstrap replicates of the mean made the
  same way (resampled runs), so that any function of several means (a
  ratio, a rank correlation over points) gets its interval by applying the
  function replicate by replicate.

A bootstrap over n runs can only be as good as the n runs: with 2 runs it
has 3 distinct resamples, with 3 runs 10.  Below ``MIN_RUNS_BOOTSTRAP`` (4,
35 distinct resamples) the replicates are NaN, so the interval is NaN and a
claim resting on it is unresolved (analysis.claims).  A standard error needs
``MIN_RUNS_SE`` (2) runs.  n is always returned with the estimate.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .tails import CLASS_RULE, _broad_comparison, fit_intervals, fit_power_law

CONFIDENCE = 0.95  # of every interval the study states
MIN_RUNS_BOOTSTRAP = 4  # fewest runs a bootstrap over runs is made from (35 distinct resamples)
MIN_RUNS_SE = 2  # fewest runs a standard error over runs is stated for
RUN_REPLICATES = 1000  # resamples of the bootstrap over runs (p-values down to 1e-3 for Holm's steps)


@dataclass(frozen=True)
class Ensemble:
    """A statistic of n runs: its estimate, each run's own value, and bootstrap replicates over runs.

    ``replicates`` has one value per resample of the runs (NaN throughout
    when n < MIN_RUNS_BOOTSTRAP); ``se`` is the standard error over runs for
    a mean, the replicates' standard deviation for a pooled fit.
    """

    estimate: float
    per_run: np.ndarray
    replicates: np.ndarray
    n: int
    se: float

    def interval(self, confidence: float = CONFIDENCE) -> tuple[float, float]:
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


def _rng(rng):
    return np.random.default_rng(0) if rng is None else rng


def mean_over_runs(values, replicates: int = RUN_REPLICATES, rng=None,
                   min_runs: int = MIN_RUNS_BOOTSTRAP) -> Ensemble:
    """The mean of one value per run, its standard error and bootstrap replicates; a run without a value
    (NaN) keeps its place in ``per_run`` but does not count."""
    every = np.asarray(values, float)
    v = every[np.isfinite(every)]
    n = v.size
    est = float(v.mean()) if n else math.nan
    se = float(v.std(ddof=1) / math.sqrt(n)) if n >= MIN_RUNS_SE else math.nan
    if n >= min_runs:
        reps = v[resample_indices(n, replicates, _rng(rng))].mean(axis=1)
    else:
        reps = np.full(replicates, math.nan)
    return Ensemble(est, every, reps, n, se)


def bootstrap_runs(runs: Sequence, statistic: Callable[[list], float], replicates: int = RUN_REPLICATES,
                   rng=None, min_runs: int = MIN_RUNS_BOOTSTRAP) -> np.ndarray:
    """``statistic`` of ``replicates`` resamples of the runs (each drawn with replacement); NaN if too few runs."""
    n = len(runs)
    if n < min_runs:
        return np.full(replicates, math.nan)
    idx = resample_indices(n, replicates, _rng(rng))
    return np.array([statistic([runs[i] for i in row]) for row in idx], float)


def _replicate_sd(reps: np.ndarray) -> float:
    """The spread of the replicates that are finite (NaN if fewer than half are)."""
    ok = reps[np.isfinite(reps)]
    return float(np.std(ok, ddof=1)) if ok.size > 1 and 2 * ok.size > reps.size else math.nan


def _pool(runs) -> np.ndarray:
    return np.concatenate([np.asarray(r, float) for r in runs]) if len(runs) else np.zeros(0)


def _alpha(runs) -> float:
    return fit_power_law(_pool(runs))["alpha"]


def pooled_alpha(run_intervals: Sequence, replicates: int = RUN_REPLICATES, rng=None, bootstrap: int = 0,
                 min_runs: int = MIN_RUNS_BOOTSTRAP) -> tuple[dict, Ensemble]:
    """Every fit of the pooled intervals (``fit_intervals``, ``bootstrap`` resamples of the x_min choice),
    and alpha as an Ensemble: the pooled alpha, each run's alpha, refits of resampled runs."""
    rng = _rng(rng)
    fit = fit_intervals(_pool(run_intervals), rng=rng, bootstrap=bootstrap)
    per_run = np.array([fit_power_law(np.asarray(x, float))["alpha"] for x in run_intervals], float)
    reps = bootstrap_runs(list(run_intervals), _alpha, replicates, rng, min_runs)
    se = _replicate_sd(reps)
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
    c = _broad_comparison(x, CLASS_RULE["body_quantile"])
    n = int((x >= c["xmin"]).sum())
    return float(c["R"]) / n if n and math.isfinite(c["R"]) else math.nan


def pooled_broad_lr(run_intervals: Sequence, replicates: int = RUN_REPLICATES, rng=None,
                    min_runs: int = MIN_RUNS_BOOTSTRAP) -> Ensemble:
    """``broad_lr`` of the pooled intervals, of each run, and of resampled runs."""
    runs = list(run_intervals)
    per_run = np.array([broad_lr(x) for x in runs], float)
    reps = bootstrap_runs(runs, lambda rs: broad_lr(_pool(rs)), replicates, rng, min_runs)
    return Ensemble(broad_lr(_pool(runs)), per_run, reps, len(runs), _replicate_sd(reps))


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
