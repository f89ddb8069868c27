"""Beyond the paper: the clogging scene's findings as claims, a family of their own.

The published results the clogging scene tests (docs/clogging.md), each a claim fixed before the scene's
runs, judged by the ledger's rules (claim_rules: the exact permutation test of a trend over the points'
estimates, decided only where their standard errors differ at most TREND_SPREAD_LIMIT-fold) with Holm's
procedure over this family alone at 95%, so that it cannot move the paper's verdicts:

- B1, at each g: <s> rises with w/d (Hong et al., PRE 96, 062605, 2017: a wider exit clogs less), tested as
  P_clog = 1/<s> falling, on the log (its noise grows with it);
- B2, at each w/d that three or more g share: <s> rises with g (the same paper: a larger force clogs less);
- B3, at each g: the mean arch size grows with w/d (To, Lai & Pak, PRL 86, 71, 2001).

A trend over K points can be decided only where the permutation test's smallest p-value, 1/K!, is below the
claim's Holm level: with this family's claims that needs six or more widths a g.  Not yet claims, for want
of a calibrated method (no verdict comes from a bootstrap): that the tail is exponential at every point
(the summary's ``tail_form``, two likelihood-ratio tests whose false-alarm rate is measured in
tests/test_size_tails.py) and which law of <s>(w/d) the data prefer (the summary's AIC differences with
their bootstrap intervals).
"""

from __future__ import annotations

import numpy as np

from .claim_rules import NEGATIVE, POSITIVE, TREND_SPREAD_LIMIT, Claim, holm, mean_of, p_clog_of, spearman

MIN_POINTS = 3  # a trend needs three points with runs


def _trend(kind: str) -> str:
    return (f"sign of Spearman rho over the points' estimates ({kind}); exact permutation test of the points, "
            f"decided only where their standard errors differ at most {TREND_SPREAD_LIMIT:g}-fold; Holm over "
            "this family alone")


def _has_runs(s, **sel) -> bool:
    return bool(np.isfinite(s["n_droplets_per_seed"].sel(sel).values).sum() >= 2)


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
        if len(gs) < MIN_POINTS:
            continue
        claims.append(Claim(
            f"B2-w{w:g}", "clogmean", f"w/d = {w:g}, g {min(gs):g} to {max(gs):g}",
            "Spearman rho of P_clog against g (<s> rises as it falls)", "<s> rises with the force (Hong et al. 2017)",
            "rho < 0", _trend("P_clog, on the log"), NEGATIVE,
            spearman(gs, [p_clog_of(s, g=g, exit_width=w) for g in gs], log=True)))
    return holm(claims)
