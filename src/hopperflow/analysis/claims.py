"""Does the model reproduce the paper?  Each claim of the paper as a test with a verdict, decided in advance.

The claims are those of Hong, Desmond, Chen & Weeks, "Clogging and avalanches in quasi-2D emulsion hopper
flow" (Sec. "Simulation results", its figure captions, and the skewness of the experimental Fig. ava), read
from the stored figure summaries (summaries.py) and their ensembles over seeds (ensemble.py).  Every rule
and threshold lives in this module:

- one confidence level, 95% (``ensemble.CONFIDENCE``) for the claims together: Holm's step-down
  correction over every claim that could be tested (``holm``);
- each claim says beforehand what agreeing means, a band for its quantity (``Band``): a quantitative claim
  a tolerance around the paper's value wide enough for the fit method's own systematic (|alpha - 1.7| <=
  0.3: the x_min rule moves alpha by about that much between reasonable tails), a trend the sign of a
  Spearman rank correlation over the sweep's points;
- its uncertainty comes from whole runs (``ensemble``), its interval at the claim's Holm level: a mean over
  runs (<g>, the flux, the exit ratio; P_clog, the censored ratio over runs of observables.p_clog, with its
  standard error from the runs) by Student's t at n - 1 degrees of freedom, a smooth
  function of independent means (a sum, the fixed-g interpolation; a ratio on its log) by the delta method
  with Welch-Satterthwaite degrees of freedom; the ratio of two spreads over seeds (claim 7b) by the F
  distribution of the variance ratio; what only a bootstrap gives (a pooled tail fit, a rank correlation,
  a difference of pooled fits) by the central percentiles of the quantity recomputed on every bootstrap
  replicate (resampled runs at every point it reads);
- a bootstrap over n runs cannot resolve a tail smaller than the chance of a resample of one run
  repeated, n**(1 - n) (``ensemble.bootstrap_resolves``): a bootstrap claim whose Holm level asks for a
  smaller tail is ``unresolved``, and its p-value is never below 2 n**(1 - n);
- the verdict: ``agrees`` if that interval lies inside the band, ``disagrees`` if it lies wholly outside,
  ``unresolved`` otherwise, and always ``unresolved`` with fewer than ``MIN_SEEDS`` seeds at any point the
  claim reads, or for a bootstrap fewer than ``ensemble.MIN_RUNS_BOOTSTRAP`` (then the interval is NaN).
  A replicate where the quantity is undefined counts against both verdicts.  Nothing agrees by default.

A claim's p-value is the smallest error level at which its interval would be decisive: for agreement
2 max(F(low), 1 - F(high)), for disagreement 2 min(F(high), 1 - F(low)), F the quantity's t or F
distribution, or the replicates' distribution: with k of R replicates on the wrong side, the Monte Carlo
p-value 2 (k + 1)/(R + 1), never below 2/(R + 1), so that R replicates cannot decide a level they do not
resolve.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from . import ensemble, rank_trend
from . import observables as obs

CONFIDENCE = ensemble.CONFIDENCE  # family-wise, over the claims tested together (Holm)
MIN_SEEDS = 2  # a claim resting on fewer seeds (at any point it reads) is unresolved
AGREES, DISAGREES, UNRESOLVED = "agrees", "disagrees", "unresolved"
COLUMNS = ("claim_id", "figure", "scene", "quantity", "estimate", "ci_low", "ci_high", "n_seeds", "paper_value",
           "tolerance", "test", "verdict", "ci_level", "undefined", "ci_method")

# tolerances, stated in advance (the fit method's systematic, or what the paper's words allow)
ALPHA_TOLERANCE = 0.3  # |alpha - paper| for "alpha ~ value": the spread of alpha over reasonable x_min
POWER_LAW_MAX = 3.0  # alpha above this signals the crossover to exponential (the paper, Fig. alpha text)
EXIT_RATIO_TOLERANCE = 0.10  # exits over expected in the simpic window: 500/553 = 0.90 +- this
SIMILAR_RATIO = 1.25  # "similar": within this factor either way
ON_CURVE_RATIO = 1.2  # <g> on the fixed-g curve: within this factor (interpolated, or extrapolated below, _fixed_g_at)
SAWTOOTH_RATIO = 2.0  # a sawtooth against "nearly steady": the relative spread of g at least twice as large
NEARLY_CONSTANT_RATIO = 1.5  # the 10-90% spread "nearly constant": within this factor between the lowest rates
HIGH_RATE = 1e-2  # the paper's "r > 1e-2", where fixing g or r gives the same result
MATCHED_FLUX_FACTOR = 2.0  # "at matched mean flux": the nearest fixed-g flux within this factor of the rate
CROSSOVER_STIFFNESS = 1e-3  # the paper's "s >= 1e-3", crossing over to exponential


@dataclass(frozen=True)
class Band:
    """Where the claim's quantity must lie for ``agrees``: [low, high], either end open if flagged."""

    low: float = -math.inf
    high: float = math.inf
    open_low: bool = False
    open_high: bool = False

    def below(self, x: np.ndarray) -> np.ndarray:
        return x <= self.low if self.open_low else x < self.low

    def above(self, x: np.ndarray) -> np.ndarray:
        return x >= self.high if self.open_high else x > self.high

    def text(self) -> str:
        lo = "(-∞" if self.low == -math.inf else f"{'(' if self.open_low else '['}{self.low:.3g}"
        hi = "∞)" if self.high == math.inf else f"{self.high:.3g}{')' if self.open_high else ']'}"
        return f"{lo}, {hi}"


POSITIVE = Band(0.0, math.inf, open_low=True)  # a rank correlation > 0: the trend the paper states
NEGATIVE = Band(-math.inf, 0.0, open_high=True)
NO_TREND = Band(0.0, 0.0)  # rho = 0: only a permutation test's detected trend decides it (as disagreement)


@dataclass(frozen=True)
class Measured:
    """A claim's quantity: its estimate from all runs, its bootstrap replicates, the fewest seeds behind it,
    and its distribution where one is known (``ensemble.StudentT``, ``ensemble.SdRatio``): then the interval
    and the p-values come from it, not from the replicates."""

    value: float
    replicates: np.ndarray
    n: int
    dist: object = None
    declared: str = ""  # the method the claim is defined with, whether or not the data let it apply

    @property
    def method(self) -> str:
        return self.declared or (self.dist.method if self.dist is not None else "none")

    def interval(self, confidence: float) -> tuple[float, float]:
        if self.dist is not None:
            return ensemble.dist_interval(self.dist, confidence)
        return math.nan, math.nan

    def resolves(self, confidence: float) -> bool:
        """Whether the claim has a method whose coverage the calibration study measured (not a bootstrap)."""
        return self.dist is not None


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
                    declared)


def spearman(x: Sequence[float], parts: Sequence[Measured]) -> Measured:
    """Spearman's rank correlation of the quantities' estimates against x, tested by permutation of the points
    (rank_trend.RankTrend: exact over K <= 9 points).  Needs 3 points with an estimate each, not all equal."""
    n = min((p.n for p in parts), default=0)
    y = np.array([p.value for p in parts], float)
    trend = rank_trend.rank_trend(x, y) if len(parts) >= 3 else None
    if trend is None:
        return Measured(math.nan, _nan_replicates(), n, declared=rank_trend.RankTrend.method)
    return Measured(trend.rho, _nan_replicates(), n, trend, rank_trend.RankTrend.method)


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
        """(p for agreement, p for disagreement); NaN when the claim cannot be tested.

        A replicate where the quantity is undefined (NaN: a fit that fails on
        resampled runs, a flux outside the fixed-g curve, a rank correlation of
        equal values) counts against both verdicts; with half of them undefined,
        or an undefined estimate, the claim is not tested.
        """
        m = self.measured
        if m.n < MIN_SEEDS or math.isnan(m.value) or m.dist is None:
            return math.nan, math.nan
        if hasattr(m.dist, "p_values"):  # a permutation test: its own p-values, no interval
            return tuple(float(p) for p in m.dist.p_values(self.band.low, self.band.high))
        below, above = float(m.dist.cdf(self.band.low)), 1.0 - float(m.dist.cdf(self.band.high))
        return min(1.0, 2.0 * max(below, above)), min(1.0, 2.0 * min(1.0 - below, 1.0 - above))

    @property
    def undefined(self) -> float:
        """The fraction of replicates where the quantity is undefined (they count against both verdicts); NaN
        where the interval is not a bootstrap."""
        if self.measured.dist is not None:
            return math.nan
        r = np.asarray(self.measured.replicates, float)
        return float(np.isnan(r).mean()) if r.size else 1.0

    def row(self) -> dict:
        return {"claim_id": self.claim_id, "figure": self.figure, "scene": self.scene, "quantity": self.quantity,
                "estimate": self.measured.value, "ci_low": self.ci_low, "ci_high": self.ci_high,
                "n_seeds": self.measured.n, "paper_value": self.paper_value, "tolerance": self.tolerance,
                "test": self.test, "verdict": self.verdict, "ci_level": self.ci_level, "undefined": self.undefined,
                "ci_method": self.measured.method}


def holm(claims: Sequence[Claim], confidence: float = CONFIDENCE) -> list[Claim]:
    """Verdicts of claims tested together, family-wise error 1 - confidence (Holm's step-down).

    Claims are taken by increasing p; the k-th of m (from 0) is decided at
    level a/(m - k) while every earlier one was; from the first that is not,
    every later claim is unresolved.  A bootstrap claim whose level asks for
    a tail its runs cannot resolve (``Measured.resolves``) is not decided
    there either (its p-value's floor already says so).  Each claim's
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
        stopped = stopped or min(p_agree, p_dis) > level or not claims[i].measured.resolves(1.0 - level)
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
    """The mean over runs of a stored per-seed value: its t distribution, and replicates of resampled runs
    (for a rank correlation over points)."""
    e = ensemble.mean_over_runs(ds[f"{name}_per_seed"].sel(sel).values, rng=_rng(ds, name, sel))
    return _t_measured(e)


def _t_measured(e: ensemble.Ensemble) -> Measured:
    t = ensemble.StudentT(e.estimate, e.se, e.t_dof)
    return Measured(e.estimate, e.replicates, e.n, t if t.defined() else None, ensemble.StudentT.method)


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


def spread_ratio(ds, name: str, sel_a: dict, sel_b: dict) -> Measured:
    """The standard deviation over runs of a stored per-seed value at ``sel_a`` over that at ``sel_b``, with
    its F interval (``ensemble.SdRatio``; no bootstrap: a resample of one run repeated has spread 0)."""
    a, b = (ds[f"{name}_per_seed"].sel(sel).values for sel in (sel_a, sel_b))
    n = int(min(np.isfinite(a).sum(), np.isfinite(b).sum()))
    dist = ensemble.sd_ratio(a, b)
    if dist is None:
        return Measured(math.nan, _nan_replicates(), n, declared=ensemble.SdRatio.method)
    return Measured(dist.ratio, _nan_replicates(), n, dist if dist.defined() else None, ensemble.SdRatio.method)


def ratio(a: Measured, b: Measured) -> Measured:
    """a / b; of means, its interval from the delta method on the log (``ensemble.log_ratio_t``)."""
    m = combine(lambda x, y: x / y, a, b)
    t = ensemble.log_ratio_t(a.dist, b.dist) if m.dist is not None else None
    return replace(m, dist=t if t is not None and t.defined() else None, declared=ensemble.LogStudentT.method)


def _scene(**params) -> str:
    names = {"w": "w/d", "r": "r", "s": "s", "g": "g"}
    return ", ".join(f"{names[k]} = {float(v):g}" for k, v in params.items() if v is not None)


def _id(base: str, w=None, r=None) -> str:
    """A claim's id: its number in the issue, then the exit width and rate it is tested at."""
    return base + (f"-w{float(w):g}" if w is not None else "") + (f"-r{float(r):g}" if r is not None else "")


def _alpha_band(value: float) -> Band:
    return Band(value - ALPHA_TOLERANCE, value + ALPHA_TOLERANCE)


ALPHA_TOL_TEXT = f"|alpha - paper| <= {ALPHA_TOLERANCE:g}"
PER_RUN = ("mean over runs of each run's own fit (x_min by KS in each run); interval: Student t over runs (a pooled "
           "fit's bootstrap over runs misses 3-4 times too often: docs/generated/calibration.md)")
MEAN = "mean over runs; interval: Student t over runs (delta method for a function of means)"
P_CLOG = ("P_clog per point: clogs over droplets passed, summed over runs (censored); interval: Student t from the "
          "runs, the sum and ratio by the delta method")


def _trend(kind: str) -> str:
    return (f"sign of Spearman rho over the points' estimates ({kind}); exact permutation test of the points "
            "(no interval)")


# ---- the claims, figure by figure ---------------------------------------------------------
def simpic_claims(sums: Mapping) -> list[Claim]:
    """Claim 1: the simpic scene's runs (every seed; its figure draws the first), with the scene's own model."""
    sp = sums["simpic"]
    w, r, s = sp.attrs["exit_width_d"], sp.attrs["rate"], sp.attrs["stiffness"]
    alpha, ratio, source = mean_of(sp, "pooled_alpha"), mean_of(sp, "exit_ratio"), "the simpic scene's runs"
    scene = _scene(w=w, r=r, s=s)
    return [
        Claim("1a", "simpic", scene, "alpha", "1.7", ALPHA_TOL_TEXT, f"{PER_RUN} ({source})", _alpha_band(1.7), alpha),
        Claim("1b", "simpic", scene, "exits in 553/r after the transient over 553 (window cut to the run)",
              "500/553 = 0.90", f"|ratio - 0.90| <= {EXIT_RATIO_TOLERANCE:g}", f"{MEAN} ({source})",
              Band(0.90 - EXIT_RATIO_TOLERANCE, 0.90 + EXIT_RATIO_TOLERANCE), ratio),
    ]


def gravtime_claims(sums: Mapping) -> list[Claim]:
    """Claim 2: sawtooth at low r, steady at high r; the two lowest rates reach similar maximal g."""
    gt = sums["gravtime"]
    rates = np.sort(gt.rate.values)
    scene = _scene(w=gt.attrs["exit_width_d"], s=gt.attrs["stiffness"])
    # the lowest rate against the highest, not a rank correlation: over the scene's 4 rates a permutation test
    # can never reach 95% (its smallest two-sided p-value is 2/4! = 0.083)
    cv = ratio(mean_of(gt, "g_cv", rate=rates[0]), mean_of(gt, "g_cv", rate=rates[-1]))
    out = [Claim("2a", "gravtime", f"{scene}, r = {rates[0]:g} / {rates[-1]:g}",
                 "sd(g)/<g> at the lowest rate over that at the highest", "sawtooth at r = 1e-3, nearly steady at "
                 "the highest rates (the lowest rate's relative spread the larger)",
                 f"ratio > {SAWTOOTH_RATIO:g}", MEAN, Band(SAWTOOTH_RATIO, math.inf, open_low=True), cv)]
    if rates.size >= 2:
        mx = ratio(mean_of(gt, "g_max", rate=rates[0]), mean_of(gt, "g_max", rate=rates[1]))
        out.append(Claim("2b", "gravtime", f"{scene}, r = {rates[0]:g} / {rates[1]:g}",
                         "max g at the lowest rate over max g at the next", "similar (ratio ~ 1)",
                         f"ratio within a factor {SIMILAR_RATIO:g}", MEAN, Band(1 / SIMILAR_RATIO, SIMILAR_RATIO), mx))
    return out


def simpdf_claims(sums: Mapping) -> list[Claim]:
    """Claim 3: power law (alpha ~ 2.1) at the lowest rate, alpha ~ 6.5 in between, exponential at the highest."""
    sd = sums["simpdf"]
    rates = np.sort(sd.rate.values)
    w, s = sd.attrs["exit_width_d"], sd.attrs["stiffness"]
    out = [Claim("3a", "simpdf (c)", _scene(w=w, r=rates[0], s=s), "alpha at the lowest rate", "2.1", ALPHA_TOL_TEXT,
                 PER_RUN, _alpha_band(2.1), mean_of(sd, "alpha", rate=rates[0]))]
    if rates.size >= 3:
        mid = rates[rates.size // 2]
        out.append(Claim("3b", "simpdf (b)", _scene(w=w, r=mid, s=s), "alpha at the middle rate",
                         "6.5 (hard to classify)", f"alpha > {POWER_LAW_MAX:g} (the paper's crossover sign)", PER_RUN,
                         Band(POWER_LAW_MAX, math.inf, open_low=True), mean_of(sd, "alpha", rate=mid)))
    if rates.size >= 2:
        out.append(Claim("3c", "simpdf (a)", _scene(w=w, r=rates[-1], s=s),
                         "log-likelihood ratio per interval, power law / exponential (broad sample)",
                         "exponential (< 0)", "sign", "mean over runs of each run's likelihood ratio; interval: "
                         "Student t over runs", NEGATIVE, mean_of(sd, "lr_broad", rate=rates[-1])))
    return out


def _fixed_g_at(r: float, gs: np.ndarray, fluxes: Sequence[Measured]) -> Measured:
    """The g that fixed-g runs need for a mean flux r: log-log interpolation of their (flux, g) curve,
    replicate by replicate and by the delta method.  Below the lowest measured flux the line through the
    two lowest is extended, as the paper's solid lines extrapolate its fixed-g data ("higher than expected
    from simple extrapolation of the no-compliance simulation data"), where it rises; NaN above the highest."""
    def interp(f):
        ok = np.isfinite(f) & (f > 0)
        order = np.argsort(f[ok])
        lf, lg, x = np.log(f[ok][order]), np.log(gs[ok][order]), math.log(r)
        if ok.sum() < 2 or (x < lf[0] and not (lf[1] > lf[0] and lg[1] > lg[0])):
            return math.nan  # too few points, or no rising line to extend (a tie or a reversal in the noise)
        if x < lf[0]:
            return float(np.exp(lg[0] + (x - lf[0]) * (lg[1] - lg[0]) / (lf[1] - lf[0])))
        return float(np.exp(np.interp(x, lf, lg, right=math.nan)))

    def curve(*fs):  # each flux a number or an array of replicates
        rows = np.stack(np.broadcast_arrays(*(np.asarray(f, float) for f in fs)), axis=-1)
        return np.array([interp(row) for row in rows.reshape(-1, len(fs))]).reshape(rows.shape[:-1])

    return combine(curve, *fluxes)


def _gravity_width_claims(gr, w) -> list[Claim]:
    """Claims 4, 5, 9, 10 at one exit width of the gravity sweep."""
    rates = gr.rate.values[np.isfinite(gr.mean_g.sel(exit_width=w).values)]
    gs = gr.g.values[np.isfinite(gr.fixed_flux.sel(exit_width=w).values)]
    s = gr.attrs["stiffness"]
    out = []
    if not rates.size:
        return out
    fluxes = [mean_of(gr, "fixed_flux", exit_width=w, g=g) for g in gs]
    scene = _scene(w=w, s=s)
    curve = ("<g> under compliance over the g fixed-g runs need for the same flux (log-log interpolation; "
             "below the lowest fixed-g flux, the line through the two lowest extended)")
    for r in rates:
        if r != rates[0] and r <= HIGH_RATE:
            continue
        on_curve = ratio(mean_of(gr, "mean_g", exit_width=w, rate=r), _fixed_g_at(r, gs, fluxes))
        low = r == rates[0]
        out.append(Claim(_id("4a", w) if low else _id("4b", w, r), "gravity (a)", _scene(w=w, r=r, s=s), curve,
                         "above the fixed-g curve" if low else "on the fixed-g curve",
                         f"ratio > {ON_CURVE_RATIO:g}" if low else f"ratio within a factor {ON_CURVE_RATIO:g}",
                         MEAN, Band(ON_CURVE_RATIO, math.inf, open_low=True) if low
                         else Band(1 / ON_CURVE_RATIO, ON_CURVE_RATIO), on_curve))
    if rates.size >= 2:
        spread = ratio(mean_of(gr, "g_spread", exit_width=w, rate=rates[0]),
                        mean_of(gr, "g_spread", exit_width=w, rate=rates[1]))
        out.append(Claim(_id("5", w), "gravity (a)", f"{scene}, r = {rates[0]:g} / {rates[1]:g}",
                         "10-90% spread of g at the lowest rate over that at the next", "nearly constant (~ 1)",
                         f"ratio within a factor {NEARLY_CONSTANT_RATIO:g}", MEAN,
                         Band(1 / NEARLY_CONSTANT_RATIO, NEARLY_CONSTANT_RATIO), spread))
    lr_c = [pooled(gr, "lr_broad_compliance", exit_width=w, rate=r) for r in rates]
    lr_f = [pooled(gr, "lr_broad_fixed", exit_width=w, g=g) for g in gs]
    has_lr = np.array([math.isfinite(m.value) for m in lr_f], bool)  # too few steady intervals: no ratio
    if gs.size:
        f = np.array([m.value for m in fluxes])
        dist = np.abs(np.log(np.where((f > 0) & has_lr, f, np.nan)) - math.log(rates[0]))
        j = int(np.nanargmin(dist)) if np.isfinite(dist).any() else None
        if j is not None and dist[j] > math.log(MATCHED_FLUX_FACTOR):
            g_match, j = f"none (the nearest flux with a ratio, {f[j]:.3g} at g = {gs[j]:g}, not within a " \
                         f"factor {MATCHED_FLUX_FACTOR:g})", None
        else:
            g_match = "none (no fixed g with a ratio)" if j is None else f"{gs[j]:g} (flux {f[j]:.3g})"
        diff = replace(MISSING, declared="Student t") if j is None else combine(
            lambda a, b: a - b, mean_of(gr, "lr_broad_compliance", exit_width=w, rate=rates[0]),
            mean_of(gr, "lr_broad_fixed", exit_width=w, g=gs[j]))
        out.append(Claim(_id("9a", w), "gravity, simpdf", f"{scene}, r = {rates[0]:g} vs fixed g = {g_match}",
                         "likelihood ratio per interval (power law / exponential, broad): compliance minus fixed g "
                         "at matched mean flux (the nearest fixed g with a ratio, within a factor "
                         f"{MATCHED_FLUX_FACTOR:g})",
                         "fixed-g runs closer to exponential (> 0)", "sign",
                         "mean over runs of each run's likelihood ratio, the fixed-g runs' from flowing intervals "
                         "only (none spanning a clog); interval: Student t, Welch's degrees of freedom", POSITIVE,
                         diff))
    out.append(Claim(_id("9b", w), "gravity, alpha", scene, "rho(r, likelihood ratio) of compliance runs",
                     "compliance runs change class with flux (< 0)", "sign", _trend("rates"), NEGATIVE,
                     spearman(rates, lr_c)))
    g_lr = gs[has_lr]
    g_range = f", g = {g_lr.min():g} to {g_lr.max():g} (those with a ratio)" if g_lr.size else ""
    out.append(Claim(_id("9c", w), "gravity", _scene(w=w) + g_range, "rho(g, likelihood ratio) of fixed-g runs",
                     "fixed-g runs do not change class with flux",
                     "no trend: one the permutation test detects (either sign) disagrees; none detected cannot "
                     "agree", "permutation test of rho over the points' likelihood ratios from flowing intervals "
                     "only (none spanning a clog); no interval", NO_TREND,
                     spearman(g_lr, [m for m, ok in zip(lr_f, has_lr, strict=True) if ok])))
    out.append(Claim(_id("10", w), "ava (g-i)", scene, "rho(r, skewness of exits per window)",
                     "skewness falls towards 0 as the flow becomes smooth (< 0)", "sign",
                     _trend("rates") + " (the gravity sweep's compliance runs)", NEGATIVE,
                     spearman(rates, [mean_of(gr, "count_skewness", exit_width=w, rate=r) for r in rates])))
    return out


def gravity_claims(sums: Mapping) -> list[Claim]:
    """Claims 4, 5, 9, 10 per exit width; claim 6 (P_clog against g, and between widths)."""
    gr = sums["gravity"]
    widths = gr.exit_width.values
    out = []
    for w in widths:
        out += _gravity_width_claims(gr, w)
    for w in widths:
        gs = gr.g.values[np.isfinite(gr.fixed_flux.sel(exit_width=w).values)]
        pc = [p_clog_of(gr, exit_width=w, g=g) for g in gs]
        out.append(Claim(_id("6a", w), "gravity (b)", _scene(w=w), "rho(g, P_clog)", "P_clog falls as g rises (< 0)",
                         "sign", _trend("fixed g") + "; P_clog censored: clogs over every droplet passed", NEGATIVE,
                         spearman(gs, pc)))
    if widths.size >= 2 and gr.g.size:
        narrow, wide = widths.min(), widths.max()
        out.append(Claim("6b", "gravity (b)", f"w/d = {narrow:g} / {wide:g}", "sum over g of P_clog, narrow over wide",
                         f"higher for w/d {narrow:g} (> 1)", "ratio > 1", P_CLOG, Band(1.0, math.inf, open_low=True),
                         p_clog_width_ratio(gr)))
    return out


def p_clog_width_ratio(gr, p_clog: Callable = p_clog_of) -> Measured:
    """Claim 6b's quantity: the sum over g of P_clog at the narrowest width over that at the widest, P_clog read
    by ``p_clog(gr, exit_width=, g=)`` (the ledger's censored estimate unless another is given)."""
    widths = gr.exit_width.values

    def total(w):
        return combine(lambda *p: sum(p), *[p_clog(gr, exit_width=w, g=g) for g in gr.g.values])

    return ratio(total(widths.min()), total(widths.max()))


def _rise(base: str, w, al, name: str, coord: str, xs: np.ndarray, scene: str, symbol: str) -> Claim:
    """alpha at the sweep's largest value minus alpha at its smallest, Welch t on the per-run fits: the size of
    the rise the rank correlation (7a, 8a) only orders, which a fall between two points inside cannot hide."""
    hi, lo = (mean_of(al, name, exit_width=w, **{coord: x}) for x in (xs[-1], xs[0]))
    panel = "alpha (a)" if symbol == "r" else "alpha (b)"
    return Claim(_id(base, w), panel, f"{scene}, {symbol} = {xs[-1]:g} - {xs[0]:g}",
                 f"alpha at the largest {symbol} minus alpha at the smallest", f"alpha rises with {symbol} (> 0)",
                 "difference > 0", PER_RUN.replace("mean over runs", "means over runs") + ", Welch's degrees of "
                 "freedom", POSITIVE, combine(lambda a, b: a - b, hi, lo))


def alpha_claims(sums: Mapping) -> list[Claim]:
    """Claims 7 and 8: alpha rises with r and with s; uncertainty near r ~ 1e-2; exponential for s >= 1e-3."""
    al = sums["alpha"]
    out = []
    for w in al.exit_width.values:
        rates = al.rate.values[np.isfinite(al.alpha_vs_rate.sel(exit_width=w).values)]
        stiffs = al.stiffness.values[np.isfinite(al.alpha_vs_stiffness.sel(exit_width=w).values)]
        s, r = al.attrs["fixed_stiffness"], al.attrs["fixed_rate"]
        out.append(Claim(_id("7a", w), "alpha (a)", _scene(w=w, s=s), "rho(r, alpha)", "alpha rises with r (> 0)",
                         "sign", _trend("rates"), POSITIVE,
                         spearman(rates, [pooled(al, "alpha_vs_rate", exit_width=w, rate=x) for x in rates])))
        if rates.size >= 2:
            near = rates[np.argmin(np.abs(np.log(rates / HIGH_RATE)))]
            if near != rates[0]:
                sd = spread_ratio(al, "alpha_vs_rate", {"exit_width": w, "rate": near},
                                  {"exit_width": w, "rate": rates[0]})
                out.append(Claim(_id("7b", w), "alpha (a)", _scene(w=w, s=s) + f", r = {near:g} / {rates[0]:g}",
                                 "spread of alpha over seeds near r = 1e-2 over that at the lowest rate",
                                 "larger uncertainty near r ~ 1e-2 (> 1)", "ratio > 1",
                                 "standard deviations over runs (of each run's own alpha); interval: F "
                                 "distribution of the variance ratio (normal per-run alpha)",
                                 Band(1.0, math.inf, open_low=True), sd))
        if rates.size >= 2:
            out.append(_rise("7c", w, al, "alpha_vs_rate", "rate", rates, _scene(w=w, s=s), "r"))
        out.append(Claim(_id("8a", w), "alpha (b)", _scene(w=w, r=r), "rho(s, alpha)", "alpha rises with s (> 0)",
                         "sign", _trend("stiffnesses"), POSITIVE,
                         spearman(stiffs, [pooled(al, "alpha_vs_stiffness", exit_width=w, stiffness=x)
                                           for x in stiffs])))
        if stiffs.size >= 2:
            out.append(_rise("8c", w, al, "alpha_vs_stiffness", "stiffness", stiffs, _scene(w=w, r=r), "s"))
        stiff = stiffs[stiffs >= CROSSOVER_STIFFNESS * (1 - 1e-9)]
        if stiff.size:
            out.append(Claim(_id("8b", w), "alpha (b)", _scene(w=w, r=r, s=stiff[0]), "alpha at the smallest s >= 1e-3",
                             "crossing over to exponential", f"alpha > {POWER_LAW_MAX:g}", PER_RUN,
                             Band(POWER_LAW_MAX, math.inf, open_low=True),
                             mean_of(al, "alpha_vs_stiffness", exit_width=w, stiffness=stiff[0])))
    return out


SUMMARIES = ("simpic", "gravtime", "simpdf", "gravity", "alpha")  # the stored summaries the claims read
LEDGER = (simpic_claims, gravtime_claims, simpdf_claims, gravity_claims, alpha_claims)


def evaluate(sums: Mapping, confidence: float = CONFIDENCE) -> list[Claim]:
    """Every claim read from the summaries (name -> Dataset, SUMMARIES) with its Holm verdict."""
    claims = [c for part in LEDGER for c in part(sums)]
    return holm(claims, confidence)
