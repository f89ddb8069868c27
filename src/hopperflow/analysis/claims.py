"""Does the model reproduce the paper?  Each claim of the paper as a test with a verdict, decided in advance.

The claims are those of Hong, Desmond, Chen & Weeks, "Clogging and avalanches in quasi-2D emulsion hopper
flow" (Sec. "Simulation results", its figure captions, and the skewness of the experimental Fig. ava, read as
the model's prediction), read from the stored figure summaries (summaries.py) and their ensembles over seeds
(ensemble.py).  The rules (claim_rules.py) and every threshold (here):

- one confidence level, 95% (``ensemble.CONFIDENCE``) for the claims together: Holm's step-down
  correction over every claim that could be tested (``holm``);
- each claim says beforehand what agreeing means, a band for its quantity (``Band``): a quantitative claim
  a tolerance around the paper's value, a trend the sign of a Spearman rank correlation over the sweep's
  points, a size the sign of a difference or a ratio's side of 1;
- its uncertainty comes from whole runs (``ensemble``), by a method the calibration study measured at the
  claim's Holm level (hopperflow.studies.calibration): a mean over runs (<g>, the flux, the exit ratio, a
  fitted exponent or likelihood ratio as the mean of each run's own fit; P_clog, the censored ratio over runs
  of observables.p_clog, with its standard error from the runs) by Student's t at n - 1 degrees of freedom,
  a smooth function of independent means (a sum, a difference, the fixed-g interpolation) by the delta
  method with Welch-Satterthwaite degrees of freedom and a ratio on its log (claim 7b: a one-run fit's error
  bar); a trend by the exact permutation test of the points' estimates (rank_trend.RankTrend: no interval);
- the verdict: ``agrees`` if that interval lies inside the band (a trend: its sign decided), ``disagrees``
  if it lies wholly outside (the opposite sign decided), ``unresolved`` otherwise, and always
  ``unresolved`` with fewer than ``MIN_SEEDS`` seeds at any point the claim reads or where its method
  cannot apply (no bootstrap stands in).  Nothing agrees by default.

A claim's p-value is the smallest error level at which its interval would be decisive: for agreement
2 max(F(low), 1 - F(high)), for disagreement 2 min(F(high), 1 - F(low)), F the quantity's t, log-t or
chi-square distribution; for a trend twice the permutation tail on the wrong side (agreement) or the right side
(disagreement).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from . import observables as obs
from .claim_rules import (  # noqa: F401  (the rules' names, read through this module by the ledger and tests)
    AGREES,
    COLUMNS,
    CONFIDENCE,
    DISAGREES,
    MIN_SEEDS,
    MISSING,
    NEGATIVE,
    NO_TREND,
    POSITIVE,
    TREND_SPREAD_LIMIT,
    UNRESOLVED,
    Band,
    Claim,
    Measured,
    combine,
    holm,
    mean_of,
    p_clog_of,
    poisson_rate_of,
    pooled,
    ratio,
    spearman,
    spread_of,
)

# tolerances, stated in advance (the fit method's systematic, or what the paper's words allow)
POWER_LAW_MAX = 3.0  # alpha above this signals the crossover to exponential (the paper, Fig. alpha text)
PAPER_WINDOW_RATIO = 500 / 553  # the paper's simpic window: 500 exits where 553 were expected
WINDOW_Z = 1.96  # "a fluctuation": within the central 95% of the model's windows
OUTFLOW_TOLERANCE = 0.05  # "fluctuates around r a0": the mean over runs of a window's ratio within 5% of 1
SIMILAR_RATIO = 1.25  # "similar": within this factor either way
ON_CURVE_RATIO = 1.2  # <g> on the fixed-g curve: within this factor (interpolated, or extrapolated below, _fixed_g_at)
SAWTOOTH_RATIO = 2.0  # a sawtooth against "nearly steady": the relative spread of g at least twice as large
NEARLY_CONSTANT_RATIO = 1.5  # the 10-90% spread "nearly constant": within this factor between the lowest rates
HIGH_RATE = 1e-2  # the paper's "r > 1e-2", where fixing g or r gives the same result
LOW_RATE = 1e-3  # the low-r side of Fig. gravity (a): a decade below HIGH_RATE and less
POISSON_SKEWNESS = 10 ** -0.5  # the skewness of Poisson counts of mean 10 (a window's exits, observables)
G_RANGE = (1e-4, 1e-1)  # "g ~ 1e-4 - 1e-1"
MATCHED_FLUX_FACTOR = 2.0  # "at matched mean flux": the nearest fixed-g flux within this factor of the rate
CROSSOVER_STIFFNESS = 1e-3  # the paper's "s >= 1e-3", crossing over to exponential
UNCLOG_VARIES = 0.1  # "varies from clog to clog": a run's unclogging g spreads over 10% of its mean (a single
# yield point, the yield-stress fluid the paper contrasts, would give 0)
NEVER_CLOGS = 0.01  # "never clogs": fewer than one clog per 100 droplets at the fastest rate


def _scene(**params) -> str:
    names = {"w": "w/d", "r": "r", "s": "s", "g": "g"}
    return ", ".join(f"{names[k]} = {float(v):g}" for k, v in params.items() if v is not None)


def _id(base: str, w=None, r=None) -> str:
    """A claim's id: its number in the issue, then the exit width and rate it is tested at."""
    return base + (f"-w{float(w):g}" if w is not None else "") + (f"-r{float(r):g}" if r is not None else "")


def _alpha_claim(cid, figure, scene, quantity, paper: float, words: str, test: str, ds, name, **sel) -> Claim:
    """A quantitative alpha claim: the runs' mean alpha within the fit systematic of the paper's value, the
    systematic measured, not asserted: the largest move of the runs' mean alpha between x_min by KS and x_min
    fixed at each cut a reader could choose (observables.ALPHA_CUTS), at this point (shown with the scene; the
    band's rule, not its numbers, is the claim's definition)."""
    alpha = mean_of(ds, name, **sel)
    moves = np.array([mean_of(ds, f"{name}_cut{q:g}", **sel).value - alpha.value for q in obs.ALPHA_CUTS])
    sys = float(np.nanmax(np.abs(moves))) if np.isfinite(moves).any() else math.nan
    band = Band(paper - sys, paper + sys, rule=f"[{paper:g} - sys, {paper:g} + sys]")
    shown = f"{scene}; fit systematic sys = {sys:.2g}"
    if math.isfinite(sys):  # sys is measured on the same runs: its own noise, shown beside it, not in the band
        q = obs.ALPHA_CUTS[int(np.nanargmax(np.abs(moves)))]
        d = (np.asarray(ds[f"{name}_cut{q:g}_per_seed"].sel(sel).values, float)
             - np.asarray(ds[f"{name}_per_seed"].sel(sel).values, float))
        d = d[np.isfinite(d)]
        if d.size >= 2:
            shown += f" ± {d.std(ddof=1) / math.sqrt(d.size):.1g} (its standard error over runs)"
    return Claim(cid, figure, shown, quantity, words, ALPHA_SYSTEMATIC_TEXT, test, band, alpha)


ALPHA_SYSTEMATIC_TEXT = ("|alpha - paper| <= sys, the fit systematic: the largest move of the runs' mean alpha "
                         "between x_min by KS and x_min at the 50th, 70th or 90th percentile of each run's intervals")
PER_RUN = ("mean over runs of each run's own fit (x_min by KS in each run); interval: Student t over runs (a pooled "
           "fit's bootstrap over runs misses 3-4 times too often: docs/generated/calibration.md)")
MEAN = "mean over runs; interval: Student t over runs (delta method for a function of means)"
P_CLOG = ("P_clog per point: clogs over droplets passed, summed over runs (censored); interval: Student t from the "
          "runs, the sum and ratio by the delta method")


def _trend(kind: str) -> str:
    return (f"sign of Spearman rho over the points' estimates ({kind}); exact permutation test of the points "
            f"(no interval), decided only where their standard errors differ at most {TREND_SPREAD_LIMIT:g}-fold")


# ---- the claims, figure by figure ---------------------------------------------------------
def simpic_claims(sums: Mapping) -> list[Claim]:
    """Claim 1: the simpic scene's runs (every seed; its figure draws the first), with the scene's own model."""
    sp = sums["simpic"]
    w, r, s = sp.attrs["exit_width_d"], sp.attrs["rate"], sp.attrs["stiffness"]
    source = "the simpic scene's runs"
    scene = _scene(w=w, r=r, s=s)
    # the paper's 500 of 553 is one window of one run: a fluctuation, while compliance holds the long-run
    # ratio at 1; the claim is that the model's windows spread that far, not that their mean is 0.90
    need = (1.0 - PAPER_WINDOW_RATIO) / WINDOW_Z
    return [
        _alpha_claim("1a", "simpic", scene, "alpha", 1.7, "1.7", f"{PER_RUN} ({source})", sp, "pooled_alpha"),
        Claim("1b", "simpic", scene, "standard deviation over runs of exits in 553/r after the transient over 553 "
              "(window cut to the run)", "only 500 of 553 for this particular time interval (a window 0.096 short)",
              f"sd >= (1 - 500/553)/{WINDOW_Z:g}: 500/553 inside the central 95% of the model's windows",
              f"standard deviation over runs; interval: chi-square at n - 1 (normal per-run ratios) ({source})",
              Band(need, math.inf), spread_of(sp, "exit_ratio")),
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
    out = [_alpha_claim("3a", "simpdf (c)", _scene(w=w, r=rates[0], s=s), "alpha at the lowest rate", 2.1, "2.1",
                        PER_RUN, sd, "alpha", rate=rates[0])]
    if rates.size >= 3:
        mid = rates[rates.size // 2]
        out.append(_alpha_claim("3b", "simpdf (b)", _scene(w=w, r=mid, s=s), "alpha at the middle rate", 6.5,
                                "6.5 (a bit hard to characterize)", PER_RUN, sd, "alpha", rate=mid))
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
        low = r == rates[0] or r <= LOW_RATE  # the low-r side the paper speaks of: the lowest and all up to 1e-3
        if not low and r <= HIGH_RATE:
            continue
        on_curve = ratio(mean_of(gr, "mean_g", exit_width=w, rate=r), _fixed_g_at(r, gs, fluxes))
        cid = (_id("4a", w) if r == rates[0] else _id("4a", w, r)) if low else _id("4b", w, r)
        out.append(Claim(cid, "gravity (a)", _scene(w=w, r=r, s=s), curve,
                         "above the fixed-g curve" if low else "on the fixed-g curve",
                         f"ratio > {ON_CURVE_RATIO:g}" if low else f"ratio within a factor {ON_CURVE_RATIO:g}",
                         MEAN, Band(ON_CURVE_RATIO, math.inf, open_low=True) if low
                         else Band(1 / ON_CURVE_RATIO, ON_CURVE_RATIO), on_curve))
    if rates.size >= 2:
        spread = ratio(mean_of(gr, "g_log_spread", exit_width=w, rate=rates[0]),
                        mean_of(gr, "g_log_spread", exit_width=w, rate=rates[1]))
        out.append(Claim(_id("5", w), "gravity (a)", f"{scene}, r = {rates[0]:g} / {rates[1]:g}",
                         "10-90% spread of g on a log axis, ln(p90/p10), at the lowest rate over that at the next",
                         "nearly constant (~ 1)",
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
    out.append(Claim(_id("10b", w), "ava (g-i)", _scene(w=w, r=rates[0], s=s),
                     "skewness of exits per window at the lowest rate",
                     "avalanche cases have positive skewness (beyond counting noise)",
                     f"skewness > {POISSON_SKEWNESS:.3g} (Poisson counts of mean 10 per window)", MEAN,
                     Band(POISSON_SKEWNESS, math.inf, open_low=True),
                     mean_of(gr, "count_skewness", exit_width=w, rate=rates[0])))
    out += _g_claims(gr, w, rates, scene)
    out += _unclog_claims(gr, w, rates, _fixed_g_at(rates[0], gs, fluxes))
    return out


def _unclog_claims(gr, w, rates, g_needed: Measured) -> list[Claim]:
    """Claims 14, 14b, 15: where and how variably the clogs break at the lowest rate, none at the fastest (the
    compliance runs' clogs: observables.unclog_stats, compliance_clog_counts)."""
    s = gr.attrs["stiffness"]
    low, fast = _scene(w=w, r=rates[0], s=s), _scene(w=w, r=rates[-1], s=s)
    if "g_unclog_per_seed" in gr:
        at_break = ratio(mean_of(gr, "g_unclog", exit_width=w, rate=rates[0]), g_needed)
        varies = mean_of(gr, "g_unclog_cv", exit_width=w, rate=rates[0])
        never = poisson_rate_of(gr, "compliance_clogs", "compliance_exits", exit_width=w, rate=rates[-1])
    else:  # a summary made before these were stored
        at_break, varies, never = (replace(MISSING, declared=m) for m in ("Student t on the log", "Student t",
                                                                         "exact Poisson and t"))
    return [
        Claim(_id("14", w), "gravity (a), gravtime", low, "g where a clog breaks (mean over the run's clogs, mean "
              "over runs) over the g fixed-g runs need for the same flux (as claim 4a)",
              "g rises until the clog breaks, although at that point g is larger than needed for the desired flux "
              "rate r", f"ratio > {ON_CURVE_RATIO:g}", MEAN, Band(ON_CURVE_RATIO, math.inf, open_low=True),
              at_break),
        Claim(_id("14b", w), "gravtime", low, "sd/mean of g where a clog breaks, over a run's clogs, mean over runs",
              "the particular yielding point (value of g for which the system unclogs) varies from clog to clog",
              f"> {UNCLOG_VARIES:g} (a single yield point gives 0)", MEAN,
              Band(UNCLOG_VARIES, math.inf, open_low=True), varies),
        Claim(_id("15", w), "gravity (a), conclusions", fast, "clogs per droplet at the fastest rate (clog cycles "
              "over steady exits, every run pooled)", "for fast flow rates the sample never clogs",
              f"<= {NEVER_CLOGS:g}", "clog cycles over steady exits pooled over runs; interval: exact Poisson "
              "(Garwood), decided where the Poisson test and Student t over the runs' rates both decide (with no "
              "clog, the Poisson test alone); assumes clogs that come one at a time", Band(0.0, NEVER_CLOGS),
              never),
    ]


def _g_claims(gr, w, rates, scene) -> list[Claim]:
    """Claims 11 and 13: where g lies, and how its fluctuations grow as r falls (the model section's words)."""
    out = []
    for r, end in ((rates[0], "lowest"), (rates[-1], "highest")):
        out.append(Claim(_id("11", w, r), "gravity (a)", _scene(w=w, r=r, s=gr.attrs["stiffness"]),
                         f"<g> at the {end} rate", "g ~ 1e-4 - 1e-1", f"within [{G_RANGE[0]:g}, {G_RANGE[1]:g}]",
                         MEAN, Band(*G_RANGE), mean_of(gr, "mean_g", exit_width=w, rate=r)))
    if rates.size >= 2:
        rel = [combine(lambda a, b: a / b, mean_of(gr, "g_spread", exit_width=w, rate=r),
                       mean_of(gr, "mean_g", exit_width=w, rate=r)) for r in (rates[0], rates[-1])]
        out.append(Claim(_id("13", w), "gravity (a)", f"{scene}, r = {rates[0]:g} / {rates[-1]:g}",
                         "10-90% spread of g over <g> at the lowest rate over that at the highest",
                         "the fluctuations are more significant when r is small (> 1)", "ratio > 1",
                         MEAN, Band(1.0, math.inf, open_low=True), ratio(*rel)))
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
                         "sign", _trend("fixed g") + " (relative errors: P_clog's noise grows with it); P_clog "
                         "censored: clogs over every droplet passed", NEGATIVE,
                         spearman(gs, pc, log=True)))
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
                err = ratio(mean_of(al, "alpha_vs_rate_fit_err", exit_width=w, rate=near),
                            mean_of(al, "alpha_vs_rate_fit_err", exit_width=w, rate=rates[0]))
                out.append(Claim(_id("7b", w), "alpha (a)", _scene(w=w, s=s) + f", r = {near:g} / {rates[0]:g}",
                                 "a one-run fit's error bar on alpha, (alpha - 1)/sqrt(n_tail), near r = 1e-2 over "
                                 "that at the lowest rate", "larger uncertainty near r ~ 1e-2 (> 1)", "ratio > 1",
                                 f"{MEAN} (each run's own fit error)", Band(1.0, math.inf, open_low=True), err))
        if rates.size >= 2:
            out.append(_rise("7c", w, al, "alpha_vs_rate", "rate", rates, _scene(w=w, s=s), "r"))
        ratios = al.rate.values[np.isfinite(al["exit_ratio_alpha_vs_rate_per_seed"].sel(exit_width=w).values).any(-1)]
        if ratios.size:
            out.append(Claim(_id("12", w), "model (outflow)", _scene(w=w, r=ratios[0], s=s),
                             "exits in 553/r after the transient over r times that window, at the lowest rate",
                             "dA_out/dt fluctuates around r a0 (ratio ~ 1)", f"|ratio - 1| <= {OUTFLOW_TOLERANCE:g}",
                             f"{MEAN} (the alpha scene's rate sweep)",
                             Band(1 - OUTFLOW_TOLERANCE, 1 + OUTFLOW_TOLERANCE),
                             mean_of(al, "exit_ratio_alpha_vs_rate", exit_width=w, rate=ratios[0])))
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
