"""Beyond the paper: the clogging scene's findings as claims, a family of their own.

The published results the clogging scene tests (docs/clogging.md), each a claim fixed before the scene's
runs, judged by the ledger's rules (claim_rules: the exact permutation test of a trend over the points'
estimates, decided only where their standard errors differ at most TREND_SPREAD_LIMIT-fold) with Holm's
procedure over this family alone at 95%, so that it cannot move the paper's verdicts:

- B1, at each g: <s> rises with w/d (Hong et al., PRE 96, 062605, 2017: a wider exit clogs less), tested as
  P_clog = 1/<s> falling, on the log (its noise grows with it);
- B2, at each w/d that two or more g share, for each pair of neighbouring g: <s> rises with g (the same paper: a
  larger force clogs less), as the ratio of the two P_clog below 1 (Student t on the log of a ratio of means,
  calibrated by the study; a trend by permutation over the few forces a width has could never be decided);
- B3, at each g: the mean arch size grows with w/d (To, Lai & Pak, PRL 86, 71, 2001);
- B4: the avalanche-size tail is exponential, not a power law, at every point whose form can be told
  (Zuriguel et al., PRE 71, 051303, 2005; Janda et al., EPL 84, 44002, 2008): the exponential beats the power law
  by Vuong's test at every point (intersection-union), and disagrees where the power law beats it at one
  (Bonferroni over the points; clogging_tests.TailDeparture);
- B4s: no point's tail departs from the exponential towards a stretched exponential (Wilks, beta = 1): decided
  only by a departure, Bonferroni over the points, since a nested null cannot be shown;
- B5, at each g: which law of <s>(w/d) the data prefer, Thomas & Durian's (its exponent a free: no critical outlet,
  Janda 2008, Thomas & Durian 2015) or the critical divergence (Zuriguel 2005), by the AIC difference with Vuong's
  test over the runs (clogging_tests.VuongChoice; both laws have three constants), a law preferred only where its
  lack-of-fit test against one <s> per width passes (clogging_laws.lack_of_fit).  The band is "Thomas &
  Durian's": disagrees means the critical law is preferred, unresolved that neither is decisively or that the
  law ahead does not fit.

A trend over K points can be decided only where the permutation test's smallest (two-sided) p-value, 2/K!, is
below the claim's Holm level: with this family's twenty-odd claims that needs seven or more widths a g (2/6! =
2.8e-3 is above the first level, 0.05/20).  The tail and law tests are
asymptotic: the calibration study measures their error rates at the scene's sizes (its ``tails`` and ``laws``
rows).  No verdict reads the summary's bootstrap intervals (the laws' constants, their AIC differences).
"""

from __future__ import annotations

import math

import numpy as np

from . import clogging_laws as laws
from .claim_rules import (
    NEGATIVE,
    POSITIVE,
    TREND_SPREAD_LIMIT,
    Band,
    Claim,
    Measured,
    _nan_replicates,
    holm,
    mean_of,
    p_clog_of,
    ratio,
    spearman,
)
from .clogging_tests import TailDeparture, VuongChoice

MIN_POINTS = 3  # a trend needs three points with runs


def _trend(kind: str) -> str:
    return (f"sign of Spearman rho over the points' estimates ({kind}); exact permutation test of the points, "
            f"decided only where their standard errors differ at most {TREND_SPREAD_LIMIT:g}-fold; Holm over "
            "this family alone")


def _runs(s, **sel) -> int:
    return int(np.isfinite(s["n_droplets_per_seed"].sel(sel).values).sum())


def _has_runs(s, **sel) -> bool:
    return _runs(s, **sel) >= 2


EXPONENTIAL_WINS = Band(0.0, math.inf, open_low=True, rule="ln L(exponential) - ln L(power law) > 0")
RATIO_BELOW_1 = Band(0.0, 1.0, open_high=True)
NO_DEPARTURE = Band(1.0, 1.0, rule="beta = 1, Wilks' p above the Bonferroni level (only a departure decides, "
                                     "as disagreement)")


def tail_claims(s) -> list[Claim]:
    """B4 and B4s over every point whose tail form could be told (the summary's tail_form is not "undecided")."""
    told = [(float(g), float(w)) for g in s.g.values for w in s.exit_width.values
            if str(s["tail_form"].sel(g=g, exit_width=w).values) not in ("", "undecided")
            and np.isfinite(float(s["tail_p_power"].sel(g=g, exit_width=w)))]
    if told:
        vals = {k: np.array([float(s[f"tail_{k}"].sel(g=g, exit_width=w)) for g, w in told])
                for k in ("R_power", "p_power", "p_stretched")}
        forms = [str(s["tail_form"].sel(g=g, exit_width=w).values) for g, w in told]
        n = min(_runs(s, g=g, exit_width=w) for g, w in told)
        at = f"{len(told)} points (g, w/d) whose tail form could be told"
    else:
        vals = {k: np.zeros(0) for k in ("R_power", "p_power", "p_stretched")}
        forms, n, at = [], 0, "no point whose tail form could be told"
    claims = []
    for cid, against, quantity, paper, tolerance, band in (
            ("B4", "power law", "the least, over the points, of ln L(exponential) - ln L(power law)",
             "exponential tails (Zuriguel et al. 2005, Janda et al. 2008)", "at every point:", EXPONENTIAL_WINS),
            ("B4s", "stretched exponential", "the least, over the points, of Wilks' p for beta = 1",
             "exponential tails (Zuriguel et al. 2005, Janda et al. 2008)", "at every point:", NO_DEPARTURE)):
        dist = TailDeparture(vals["R_power"], vals["p_power"], vals["p_stretched"], against)
        key = "R_power" if against == "power law" else "p_stretched"
        est = float(np.min(vals[key])) if forms else math.nan
        m = Measured(est, _nan_replicates(), n, dist if dist.defined() else None, dist.method)
        claims.append(Claim(cid, "clogsurvival", at, quantity, paper, tolerance, dist.method, band, m))
    return claims


def law_claims(s) -> list[Claim]:
    """B5 at each g with widths enough to fit both laws."""
    claims = []
    for g in s.g.values:
        pts = {}
        for w in s.exit_width.values:
            c = s[["n_clogs_per_seed", "n_droplets_per_seed"]].sel(g=g, exit_width=w)
            runs = [(float(k), float(t)) for k, t in zip(c.n_clogs_per_seed.values, c.n_droplets_per_seed.values)
                    if np.isfinite(t)]
            if runs:
                pts[float(w)] = runs
        if not laws.fittable(pts):
            continue
        cmp = laws.compare(pts, ("thomas_durian", "critical"))
        td, crit = cmp["fits"]["thomas_durian"], cmp["fits"]["critical"]
        dist = VuongChoice(laws.run_logliks(td, pts) - laws.run_logliks(crit, pts),
                           len(laws.LAWS["critical"].params) - len(laws.LAWS["thomas_durian"].params),
                           fit_p=(laws.lack_of_fit(td, pts)["p"], laws.lack_of_fit(crit, pts)["p"]))
        n = min(len(r) for r in pts.values())
        m = Measured(dist.delta_aic, _nan_replicates(), n, dist if dist.defined() else None, dist.method)
        claims.append(Claim(
            f"B5-g{float(g):g}", "clogmean", f"g = {float(g):g}, w/d {min(pts):g} to {max(pts):g}",
            "AIC(critical) - AIC(Thomas-Durian, a free), by likelihood on every run's clogs and droplets",
            "an open question: Thomas & Durian 2015 (no critical outlet) or Zuriguel et al. 2005 (critical)",
            ("> 0: Thomas & Durian's law preferred and fitting (disagrees: the critical law; unresolved: neither "
             "decisively, or the law ahead does not fit)"),
            dist.method, POSITIVE, m))
    return claims


def clogging_claims(s) -> list[Claim]:
    """Every claim of the family read from a clogging summary, with its Holm verdict within the family."""
    claims = []
    for g in s.g.values:
        ws = [float(w) for w in s.exit_width.values if _has_runs(s, g=g, exit_width=w)]
        if len(ws) < MIN_POINTS:
            continue
        at = f"g = {g:g}, w/d {min(ws):g} to {max(ws):g}"
        claims.append(Claim(
            f"B1-g{g:g}", "clogmean", at, "Spearman rho of P_clog against w/d (<s> = 1/P_clog rises as it falls)",
            "<s> rises with the exit width (Hong et al. 2017)", "rho < 0", _trend("P_clog, on the log"), NEGATIVE,
            spearman(ws, [p_clog_of(s, g=g, exit_width=w) for w in ws], log=True)))
        claims.append(Claim(
            f"B3-g{g:g}", "clogarch", at, "Spearman rho of the mean arch size against w/d",
            "the mean arch grows with the exit (To, Lai & Pak 2001)", "rho > 0", _trend("mean arch size"), POSITIVE,
            spearman(ws, [mean_of(s, "arch_size", g=g, exit_width=w) for w in ws])))
    for w in s.exit_width.values:
        gs = [float(g) for g in s.g.values if _has_runs(s, g=g, exit_width=w)]
        for lo, hi in zip(gs, gs[1:]):  # each pair of neighbouring forces at this width
            claims.append(Claim(
                f"B2-w{w:g}-g{lo:g}-{hi:g}", "clogmean", f"w/d = {w:g}, g {lo:g} and {hi:g}",
                f"P_clog(g = {hi:g}) / P_clog(g = {lo:g}) (<s> rises as it falls)",
                "<s> rises with the force (Hong et al. 2017)", "ratio < 1",
                "Student t on the log of the ratio of the two points' P_clog (each the censored ratio over runs); "
                "Holm over this family alone", RATIO_BELOW_1,
                ratio(p_clog_of(s, g=hi, exit_width=w), p_clog_of(s, g=lo, exit_width=w))))
    return holm(claims + tail_claims(s) + law_claims(s))
