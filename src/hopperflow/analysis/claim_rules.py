"""The ledger's rules, apart from its claims (claims.py): a claim's band, its measured quantity and the
distribution its verdict is read from, Holm's procedure, and the readers of the stored summaries.  The rules
themselves are stated in claims.py's docstring; every method here is one the calibration study measured
(hopperflow.studies.calibration), or exact (a Poisson count's): no verdict comes from a bootstrap."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import stats

from . import ensemble, rank_trend
from . import observables as obs

CONFIDENCE = ensemble.CONFIDENCE  # family-wise, over the claims tested together (Holm)
MIN_SEEDS = 2  # a claim resting on fewer seeds (at any point it reads) is unresolved
AGREES, DISAGREES, UNRESOLVED = "agrees", "disagrees", "unresolved"
COLUMNS = ("claim_id", "figure", "scene", "quantity", "estimate", "ci_low", "ci_high", "n_seeds", "paper_value",
           "tolerance", "test", "verdict", "ci_level", "ci_method", "run_skewness", "point_spread")
# The permutation test of a trend is exact only for exchangeable points.  With the same mean everywhere but
# the runs' spread rising across the sweep it decides "rho < 0" too often (up to 1.5 times nominal at 10-fold
# and 2 times at 30-fold over 6 to 9 points at 0.95: docs/analysis.md, "The calibration study"); decided only
# where the points' observed standard errors differ at most 5-fold, the study measured the rule delivering at
# every spread, point count and level it tried (the observed ratio is noisy, 8 runs a point: a limit near the
# true spreads that break the test would refuse most exchangeable sweeps too).
TREND_SPREAD_LIMIT = 5.0


@dataclass(frozen=True)
class Band:
    """Where the claim's quantity must lie for ``agrees``: [low, high], either end open if flagged."""

    low: float = -math.inf
    high: float = math.inf
    open_low: bool = False
    open_high: bool = False
    rule: str = ""  # a band measured from the data: its rule, the text fixed before the data (not its numbers)

    def text(self) -> str:
        if self.rule:
            return self.rule
        lo = "(-∞" if self.low == -math.inf else f"{'(' if self.open_low else '['}{self.low:.3g}"
        hi = "∞)" if self.high == math.inf else f"{self.high:.3g}{')' if self.open_high else ']'}"
        return f"{lo}, {hi}"


POSITIVE = Band(0.0, math.inf, open_low=True)  # a rank correlation > 0: the trend the paper states
NEGATIVE = Band(-math.inf, 0.0, open_high=True)
NO_TREND = Band(0.0, 0.0)  # rho = 0: only a permutation test's detected trend decides it (as disagreement)


@dataclass(frozen=True)
class Measured:
    """A claim's quantity: its estimate from all runs, its bootstrap replicates, the fewest seeds behind it,
    and its distribution where one is known (``ensemble.StudentT``,
    ``ensemble.LogStudentT``, ``rank_trend.RankTrend``): then the interval
    and the p-values come from it, not from the replicates."""

    value: float
    replicates: np.ndarray
    n: int
    dist: object = None
    declared: str = ""  # the method the claim is defined with, whether or not the data let it apply
    # the sample skewness of the per-run values behind it (of the most skewed part, for a function of several):
    # the surrogate ledger of the calibration study draws each claim's runs with it (studies.calibration)
    skewness: float = math.nan
    # for a trend: how many-fold its points' standard errors differ (point_spread); NaN for other claims
    point_spread: float = math.nan

    @property
    def method(self) -> str:
        return self.declared or (self.dist.method if self.dist is not None else "none")

    def interval(self, confidence: float) -> tuple[float, float]:
        if self.dist is not None:
            return ensemble.dist_interval(self.dist, confidence)
        return math.nan, math.nan


def _nan_replicates() -> np.ndarray:
    return np.full(ensemble.RUN_REPLICATES, math.nan)


MISSING = Measured(math.nan, _nan_replicates(), 0)


def combine(fn: Callable, *parts: Measured) -> Measured:
    """fn of several quantities, estimate and replicates alike (fn works on numbers and on arrays); of means
    (Student t) also by the delta method, which then gives the interval."""
    if not parts:
        return MISSING
    with np.errstate(divide="ignore", invalid="ignore"):
        value = float(fn(*(np.float64(p.value) for p in parts)))
        reps = np.asarray(fn(*(p.replicates for p in parts)), float)
    dist = None
    if all(isinstance(p.dist, ensemble.StudentT) for p in parts):
        dist = ensemble.delta_t(fn, [p.dist for p in parts])
    declared = "Student t" if all(p.method == "Student t" for p in parts) else ""
    return Measured(value, reps, min(p.n for p in parts), dist if dist is not None and dist.defined() else None,
                    declared, most_skewed(p.skewness for p in parts))


def run_skewness(values) -> float:
    """The sample skewness of per-run values, bias-corrected (G1; NaN below 3 finite values or with no spread)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size < 3 or not np.ptp(v) > 0:
        return math.nan
    return float(stats.skew(v, bias=False))


def most_skewed(skews) -> float:
    """The skewness of largest magnitude (NaN if none is known): a function of several means is taken to be as
    skewed as its most skewed part."""
    known = [g for g in skews if math.isfinite(g)]
    return max(known, key=abs) if known else math.nan


def spearman(x: Sequence[float], parts: Sequence[Measured], log: bool = False) -> Measured:
    """Spearman's rank correlation of the quantities' estimates against x, tested by permutation of the points
    (rank_trend.RankTrend: exact over K <= 9 points).  Needs 3 points with an estimate each, not all equal,
    and their standard errors within TREND_SPREAD_LIMIT of each other (point_spread; ``log``: on the log
    scale, fixed per claim before the data, for a positive quantity whose noise grows with it, P_clog)."""
    n = min((p.n for p in parts), default=0)
    y = np.array([p.value for p in parts], float)
    trend = rank_trend.rank_trend(x, y) if len(parts) >= 3 else None
    if trend is None:
        return Measured(math.nan, _nan_replicates(), n, declared=rank_trend.RankTrend.method)
    spread = point_spread(parts, log)
    # beyond the spread the rule was calibrated at, or with a point's error unknown, rho is shown but decides
    # nothing (no distribution)
    return Measured(trend.rho, _nan_replicates(), n, trend if spread <= TREND_SPREAD_LIMIT else None,
                    rank_trend.RankTrend.method, point_spread=spread)


def _standard_error(m: Measured) -> float:
    """A point's standard error: its t distribution's scale, else the spread of its bootstrap replicates (a
    pooled fit: only to compare points, never for a verdict)."""
    if isinstance(m.dist, ensemble.StudentT):
        return float(m.dist.scale)
    reps = np.asarray(m.replicates, float)
    reps = reps[np.isfinite(reps)]
    return float(reps.std(ddof=1)) if reps.size >= 2 else math.nan


def point_spread(parts: Sequence[Measured], log: bool = False) -> float:
    """How many-fold the standard errors of a trend's points differ: the largest over the smallest, over the
    points with a spread (an exact 0, a P_clog with no clog, has none and ties with its like); with ``log``,
    of the relative errors (the standard error of the log, to first order; a rank correlation is the same on
    either scale, and noise proportional to the value is even on the log).  1 below two points with a
    spread; NaN when a point's error is unknown, or with ``log`` a point with a spread is not positive."""
    se = np.array([_standard_error(p) for p in parts], float)
    v = np.array([p.value for p in parts], float)
    if not np.isfinite(se).all():
        return math.nan
    ok = se > 0
    if ok.sum() < 2:
        return 1.0
    if log:
        if not (v[ok] > 0).all():
            return math.nan
        se = se / np.where(ok, v, 1.0)
    return float(se[ok].max() / se[ok].min())


@dataclass(frozen=True)
class Claim:
    """One row of the ledger: what the paper says, what was measured, and the verdict."""

    claim_id: str
    figure: str
    scene: str
    quantity: str
    paper_value: str
    tolerance: str
    test: str
    band: Band
    measured: Measured = field(default=MISSING, repr=False)
    verdict: str = UNRESOLVED
    ci_low: float = math.nan
    ci_high: float = math.nan
    ci_level: float = math.nan

    def p_values(self) -> tuple[float, float]:
        """(p for agreement, p for disagreement); NaN when the claim cannot be tested: fewer than MIN_SEEDS
        runs, an undefined estimate (a fit that failed, a flux outside the fixed-g curve, a rank correlation of
        equal values), or no distribution of a calibrated method (t, t on the log, chi-square, permutation)."""
        m = self.measured
        if m.n < MIN_SEEDS or math.isnan(m.value) or m.dist is None:
            return math.nan, math.nan
        return band_p_values(m.dist, self.band)

    def row(self) -> dict:
        return {"claim_id": self.claim_id, "figure": self.figure, "scene": self.scene, "quantity": self.quantity,
                "estimate": self.measured.value, "ci_low": self.ci_low, "ci_high": self.ci_high,
                "n_seeds": self.measured.n, "paper_value": self.paper_value, "tolerance": self.tolerance,
                "test": self.test, "verdict": self.verdict, "ci_level": self.ci_level,
                "ci_method": self.measured.method, "run_skewness": self.measured.skewness,
                "point_spread": self.measured.point_spread}


def band_p_values(dist, band: Band) -> tuple[float, float]:
    """(p for agreement, p for disagreement) of a claim's distribution against its band: a test with p-values
    of its own (permutation, Vuong, ...) gives them; a distribution with a cdf, twice the larger (agreement) or
    smaller (disagreement) tail mass beyond the band's ends."""
    if hasattr(dist, "p_values"):  # a permutation test: its own p-values, no interval
        return tuple(float(p) for p in dist.p_values(band.low, band.high))
    below, above = float(dist.cdf(band.low)), 1.0 - float(dist.cdf(band.high))
    return min(1.0, 2.0 * max(below, above)), min(1.0, 2.0 * min(1.0 - below, 1.0 - above))


def holm(claims: Sequence[Claim], confidence: float = CONFIDENCE) -> list[Claim]:
    """Verdicts of claims tested together, family-wise error 1 - confidence (Holm's step-down).

    Claims are taken by increasing p; the k-th of m (from 0) is decided at
    level a/(m - k) while every earlier one was; from the first that is not,
    every later claim is unresolved.  Each claim's
    interval is shown at the level it was judged at (the last level reached,
    for those after the stop).
    """
    a = 1.0 - confidence
    ps = [c.p_values() for c in claims]
    tested = sorted((i for i, p in enumerate(ps) if math.isfinite(p[0])), key=lambda i: (min(ps[i]), i))
    m = len(tested)
    out = list(claims)
    stopped = False
    for k, i in enumerate(tested):
        level = a / (m - k)
        p_agree, p_dis = ps[i]
        stopped = stopped or min(p_agree, p_dis) > level
        verdict = UNRESOLVED if stopped else (AGREES if p_agree <= p_dis else DISAGREES)
        lo, hi = claims[i].measured.interval(1.0 - level)
        out[i] = replace(claims[i], verdict=verdict, ci_low=lo, ci_high=hi, ci_level=1.0 - level)
        if stopped:  # later claims are shown at the level where the procedure stopped
            a_stop = level
            for j in tested[k + 1:]:
                lo, hi = claims[j].measured.interval(1.0 - a_stop)
                out[j] = replace(claims[j], verdict=UNRESOLVED, ci_low=lo, ci_high=hi, ci_level=1.0 - a_stop)
            break
    return out


# ---- reading the stored summaries --------------------------------------------------------
def _n(ds, name: str, sel: dict) -> int:
    n = float(ds[f"{name}_n_runs"].sel(sel)) if f"{name}_n_runs" in ds else math.nan
    return int(n) if math.isfinite(n) else 0


def pooled(ds, name: str, **sel) -> Measured:
    """A pooled fit stored with its bootstrap replicates over runs (alpha, the broad likelihood ratio)."""
    reps = ds[f"{name}_replicates"].sel(sel).values  # a KeyError: a summary made before the ensembles
    return Measured(float(ds[name].sel(sel)), np.asarray(reps, float), _n(ds, name, sel))


def _rng(ds, name: str, sel: dict):
    """The replicates' stream of one stored quantity at one point: keyed by the summary, the quantity and the
    point's coordinates, so adding or reordering claims changes no other claim's replicates."""
    return ensemble.keyed_rng("claims", ds.attrs.get("figure", ""), name, {k: float(v) for k, v in sel.items()})


def mean_of(ds, name: str, **sel) -> Measured:
    """The mean over runs of a stored per-seed value, with its t distribution (the bootstrap replicates of
    resampled runs ride along in ``Measured.replicates``; no verdict reads them)."""
    e = ensemble.mean_over_runs(ds[f"{name}_per_seed"].sel(sel).values, rng=_rng(ds, name, sel))
    return _t_measured(e)


def _t_measured(e: ensemble.Ensemble) -> Measured:
    t = ensemble.StudentT(e.estimate, e.se, e.t_dof)
    return Measured(e.estimate, e.replicates, e.n, t if t.defined() else None, ensemble.StudentT.method,
                    run_skewness(e.per_run))


def p_clog_of(ds, **sel) -> Measured:
    """P_clog at one fixed-g point from the stored clogs and droplets of each run (observables.p_clog: the
    censored ratio over runs, its standard error from the runs, t at n - 1)."""
    counts = np.stack([ds[f"{v}_per_seed"].sel(sel).values for v in ("n_clogs", "n_droplets")], axis=-1)
    e = obs.p_clog(counts, rng=_rng(ds, "p_clog", sel))
    if e.estimate == 0 and e.n >= ensemble.MIN_RUNS_SE:
        # no clog in any run: 0, with no spread to measure; in a sum over g (claim 6b) it adds 0 +- 0, its
        # exact bound (-ln(0.05)/droplets) being small against the points that clog
        return Measured(0.0, e.replicates, e.n, ensemble.StudentT(0.0, 0.0, float(e.n - 1)), ensemble.StudentT.method)
    return _t_measured(e)


def poisson_rate_of(ds, events: str, trials: str, **sel) -> Measured:
    """Events per trial at one point from the stored per-run counts ``<events>_per_seed`` and
    ``<trials>_per_seed`` (observables.pooled_rate: the exact Poisson test and Student t from the runs)."""
    counts = np.stack([ds[f"{v}_per_seed"].sel(sel).values for v in (events, trials)], axis=-1)
    dist = obs.pooled_rate(counts)
    return Measured(dist.rate, _nan_replicates(), dist.runs_n, dist if dist.defined() else None, dist.method)


def spread_of(ds, name: str, **sel) -> Measured:
    """The standard deviation over runs of a stored per-seed value, with its chi-square interval
    (``ensemble.SdChi2``, exact for normal per-run values; the calibration study measures it)."""
    v = np.asarray(ds[f"{name}_per_seed"].sel(sel).values, float)
    v = v[np.isfinite(v)]
    if v.size < ensemble.MIN_RUNS_SE:
        return Measured(math.nan, _nan_replicates(), int(v.size), declared=ensemble.SdChi2.method)
    dist = ensemble.SdChi2(float(v.std(ddof=1)), int(v.size - 1))
    return Measured(dist.sd, _nan_replicates(), int(v.size), dist, ensemble.SdChi2.method, run_skewness(v))


def ratio(a: Measured, b: Measured) -> Measured:
    """a / b; of means, its interval from the delta method on the log (``ensemble.log_ratio_t``)."""
    m = combine(lambda x, y: x / y, a, b)
    t = ensemble.log_ratio_t(a.dist, b.dist) if m.dist is not None else None
    return replace(m, dist=t if t is not None and t.defined() else None, declared=ensemble.LogStudentT.method)
