"""The calibration study: each interval method's measured miss rate at the levels the ledger judges at, on
synthetic ensembles with a known truth shaped like the real data (snakemake study_calibration; config key
``calibration``; docs/analysis.md, "The calibration study").

The statistics, as the ledger has them (and as its first version had them, for comparison):
- ``mean``: the mean over n runs of per-run values with a given spread and skewness (skew-normal), n the
  ledger's seed counts; each method of ``analysis.coverage`` (Student t, which the ledger uses; the
  percentile bootstrap its first version used, bootstrap-t, BCa; the jackknife of a mean is Student t);
  two-sided misses.
- ``rank``: Spearman's rho over K sweep points of per-point means of n runs each, with no trend (every point
  the same population): how often a sign claim would be decided ("rho < 0"), against its nominal
  (1 - level)/2. Methods: the exact permutation distribution of rho over K points (the point means
  exchangeable without a trend), which the ledger uses, and the bootstrap over the runs at every point,
  deciding as the first ledger did (its Monte Carlo p-value 2 (k + 1)/(R + 1), floored at 2 n^(1 - n)).
- ``alpha``: the power-law exponent of n runs' exit intervals (each run a sample of the real size from a
  power law above x_min, optionally mixed with an exponential body), x_min by KS; the truth is the generating
  exponent. Student t on the runs' own fits (the ledger's), and the pooled fit refitted on every bootstrap
  resample of the runs. Refits are dear, so fewer ensembles at a looser level (0.99 by default): a method
  that misses too often there does so at the ledger's stricter levels too (its tails only get thinner
  relative to nominal), one that delivers at 0.99 is not thereby shown to deliver at 0.999.
  With ``spread``, the same test when the points' runs spread differently (rank_spread_rows).
- ``poisson`` (the exact Poisson test of a pooled rate, with Student t from the runs), ``ratio`` (Student t on
  the log of a ratio of means), ``sd`` (the chi-square interval of one spread) and
  ``ledger`` (the surrogate ledger's family-wise error): see their functions.
- ``tails`` and ``laws``: the clogging family's tail-form and law-choice tests (studies.calibration_clogging).

A method "delivers" at a level when the exact (Clopper-Pearson) 95% interval of its true miss rate reaches down
to the nominal rate (coverage.Coverage.delivers).  Everything is drawn from one seed, so the table is
bit-identical for a config.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from ..analysis import claim_rules, coverage, ensemble, rank_trend
from ..analysis import observables as obs
from ..analysis.coverage import Row
from ..analysis.resampling import power_law_sample

RANK_METHODS = ("percentile bootstrap", "permutation")
ALPHA_METHODS = ("percentile bootstrap", "Student t on per-run alpha", "bootstrap-t")


def mean_rows(spec: dict, rng) -> list[Row]:
    out = []
    for n in spec["seeds"]:
        for skew in spec["skewness"]:
            draw = coverage.skew_normal(0.0, 1.0, skew)
            for level in spec["levels"]:
                for method in spec["methods"]:
                    c = coverage.miss_rate(method, draw, 0.0, n, level, spec["ensembles"], rng,
                                           replicates=spec["replicates"])
                    out.append(Row(method, n, level, c.ensembles, c.misses, statistic="mean",
                                   shape=f"skew-normal, skewness {skew:g}"))
    return out


def _spearman_rows(y: np.ndarray) -> np.ndarray:
    """Spearman's rho of each row of ``y`` (..., K) against 0..K-1 (ties: no ties in continuous draws)."""
    k = y.shape[-1]
    ranks = y.argsort(-1).argsort(-1).astype(float)
    x = np.arange(k, dtype=float)
    d = ranks - x
    return 1.0 - 6.0 * (d**2).sum(-1) / (k * (k * k - 1))


def rank_rows(spec: dict, rng) -> list[Row]:
    out = []
    for k in spec["points"]:
        null = rank_trend.untied_null(k)
        for n in spec["seeds"]:
            levels = [float(v) for v in spec["levels"]]
            m_total, replicates = spec["ensembles"], spec["replicates"]
            miss = {(m, v): 0 for m in RANK_METHODS for v in levels}
            done = 0
            while done < m_total:  # one set of ensembles and replicates judged at every level
                m_ = min(40, m_total - done)
                x = rng.standard_normal((m_, k, n))  # no trend: every point the same population
                rho = _spearman_rows(x.mean(-1))
                idx = rng.integers(0, n, (m_, replicates, k, n))
                xs = np.take_along_axis(x[:, None, :, :].repeat(replicates, 1), idx, axis=3)
                reps = _spearman_rows(xs.mean(-1))
                # "rho < 0" decided as the ledger decided it with its bootstrap: the Monte Carlo p-value of the
                # replicates on the wrong side, 2 (k + 1) / (R + 1), floored
                p_boot = ensemble.monte_carlo_p((reps >= 0.0).sum(1), replicates, n)
                # exact one-sided p-value of rho this low under exchangeability
                p = rank_trend.tail_counts(null, rho)[1] / null.size
                for v in levels:
                    miss["percentile bootstrap", v] += int(np.count_nonzero(p_boot <= 1.0 - v))
                    miss["permutation", v] += int(np.count_nonzero(p <= (1.0 - v) / 2.0))
                done += m_
            for v in levels:
                for method in RANK_METHODS:
                    out.append(Row(method, n, v, m_total, miss[method, v], sided=True, statistic="rank",
                                   shape=f"{k} points, no trend"))
    return out


def rank_spread_rows(spec: dict) -> list[Row]:
    """The permutation test of a trend when the points are not exchangeable: the same means at every point
    but spreads that rise across the sweep (the runs' standard deviation ``spread``-fold from the first point
    to the last, geometrically), as a sweep's points differ in how well their runs pin them down (P_clog from
    a few clogs at one end, many at the other).  The ranks of the point means are then not uniform over the
    permutations (the loose points reach the extremes more often), so exactness is lost and the miss rate is
    measured: of the test alone, and of the ledger's rule, which decides a trend only where the points'
    observed standard errors differ at most claim_rules.TREND_SPREAD_LIMIT-fold (observed from the same runs,
    so noisy: with equal spreads, 8 runs a point, the ratio is 2 or more in half the draws over 6 points), with
    the fraction of sweeps it decides at all.  The runs are normal, the errors compared as they are; a claim
    comparing relative errors (``spearman(log=True)``) is the same test on the log of its values, to first
    order, the rank correlation being unchanged by the log.  Its own stream (seed and "rank spread"), so these
    rows leave every other row as it was."""
    out = []
    rng = ensemble.keyed_rng("calibration", "rank spread", spec.get("seed", 0))
    levels = [float(v) for v in spec["levels"]]
    limit = claim_rules.TREND_SPREAD_LIMIT
    methods = ("permutation", f"permutation, decided within {limit:g}-fold")
    for f in spec["spread"]:
        for k in spec["points"]:
            null = rank_trend.untied_null(k)
            scale = float(f) ** (np.arange(k) / (k - 1))
            for n in spec["seeds"]:
                m_total, done = spec["ensembles"], 0
                miss = {(m, v): 0 for m in methods for v in levels}
                admitted = 0
                while done < m_total:
                    m_ = min(2000, m_total - done)
                    x = rng.standard_normal((m_, k, n)) * scale[:, None]
                    p = rank_trend.tail_counts(null, _spearman_rows(x.mean(-1)))[1] / null.size
                    sd = x.std(-1, ddof=1)
                    within = sd.max(-1) / sd.min(-1) <= limit
                    admitted += int(np.count_nonzero(within))
                    for v in levels:
                        wrong = p <= (1.0 - v) / 2.0
                        miss[methods[0], v] += int(np.count_nonzero(wrong))
                        miss[methods[1], v] += int(np.count_nonzero(wrong & within))
                    done += m_
                shape = f"{k} points, no trend, " + (
                    "even spread" if f == 1 else f"spread rising {float(f):g}-fold across them")
                gated = f"{shape}; the rule decides in {admitted / m_total:.1%} of sweeps"
                out += [Row(m, n, v, m_total, miss[m, v], sided=True, statistic="rank",
                            shape=gated if m == methods[1] else shape)
                        for m in methods for v in levels]
    return out


def poisson_rows(spec: dict) -> list[Row]:
    """The exact Poisson test of a rate pooled over runs (claim 15: clogs per droplet at the fastest rate): each
    of ``seeds`` runs passes ``trials`` droplets with clogs at ``rate`` per droplet, the truth on the band's
    edge (so any decision is an error); the runs' counts Poisson, or over-dispersed by each factor of
    ``dispersion`` (negative binomial of variance that many times the mean: clogs that come in bursts).  Its own
    stream (seed and "poisson")."""
    out = []
    rng = ensemble.keyed_rng("calibration", "poisson", spec.get("seed", 0))
    n, trials, rate = int(spec["seeds"]), int(spec["trials"]), float(spec["rate"])
    mu = rate * trials
    for f in spec.get("dispersion", [1.0]):
        f = float(f)
        if f == 1.0:
            k = rng.poisson(mu, (spec["ensembles"], n))
        else:  # negative binomial of mean mu and variance f mu
            k = rng.negative_binomial(mu / (f - 1.0), 1.0 / f, (spec["ensembles"], n))
        t = np.full(n, float(trials))
        p = np.array([min(obs.pooled_rate(np.stack([row, t], axis=-1)).p_values(0.0, rate)) for row in k])
        for v in spec["levels"]:
            out.append(Row(ensemble.PoissonRate.method, n, float(v), int(spec["ensembles"]),
                           int(np.count_nonzero(np.asarray(p) <= 1.0 - float(v))), statistic="rate",
                           shape=f"{n} runs of {trials} droplets at {rate:g} per droplet, " +
                                 ("Poisson counts" if f == 1.0 else f"counts over-dispersed {f:g}-fold")))
    return out


def _run_sample(rng, alpha: float, size: int, body: float) -> np.ndarray:
    """One run's intervals: ``size`` of them, a fraction ``body`` from an exponential of scale 0.3 truncated
    below x_min = 1, the rest a power law of exponent ``alpha`` above it."""
    n_body = int(round(body * size))
    tail = power_law_sample(rng, alpha, 1.0, size - n_body)
    if not n_body:
        return tail
    scale = 0.3
    u = rng.uniform(size=n_body)
    return np.concatenate([-scale * np.log1p(-u * (1.0 - math.exp(-1.0 / scale))), tail])


def alpha_rows(spec: dict, rng) -> list[Row]:
    out = []
    for shape in spec["shapes"]:
        alpha, body, size = float(shape["alpha"]), float(shape.get("body", 0.0)), int(shape["size"])
        for n in spec["seeds"]:
            level = float(spec["level"])
            a = (1.0 - level) / 2.0
            miss = dict.fromkeys(ALPHA_METHODS, 0)
            for _ in range(spec["ensembles"]):
                runs = [_run_sample(rng, alpha, size, body) for _ in range(n)]
                est = ensemble.alpha_of_runs(runs)
                per_run = np.array([ensemble.alpha_of_runs([r]) for r in runs])
                idx = rng.integers(0, n, (spec["replicates"], n))
                reps = np.array([ensemble.alpha_of_runs([runs[i] for i in row]) for row in idx])
                lo, hi = np.quantile(reps, [a, 1.0 - a])
                miss["percentile bootstrap"] += not lo <= alpha <= hi
                q = stats.t.ppf(1.0 - a, n - 1)
                m, se = per_run.mean(), per_run.std(ddof=1) / math.sqrt(n)
                miss["Student t on per-run alpha"] += not m - q * se <= alpha <= m + q * se
                # bootstrap-t: each resample's standard error from its runs' own alphas
                pr = per_run[idx]
                bse = pr.std(1, ddof=1) / math.sqrt(n)
                with np.errstate(divide="ignore", invalid="ignore"):
                    tstar = np.where(bse > 0, (reps - est) / bse, np.nan)
                t_lo, t_hi = np.nanquantile(tstar, [a, 1.0 - a])
                miss["bootstrap-t"] += not est - t_hi * se <= alpha <= est - t_lo * se
            words = f"power law alpha {alpha:g}" + (f", {body:.0%} exponential body" if body else "") + \
                f", {size} intervals a run"
            for method in ALPHA_METHODS:
                out.append(Row(method, n, level, spec["ensembles"], miss[method], statistic="alpha", shape=words))
    return out


def _t_p(x: np.ndarray) -> np.ndarray:
    """Two-sided Student t p-values of the mean 0, over the last axis (each claim's runs)."""
    n = x.shape[-1]
    return 2.0 * stats.t.sf(np.abs(x.mean(-1) / (x.std(-1, ddof=1) / math.sqrt(n))), n - 1)


def _trend_p(null: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Two-sided permutation p-values of a trend over the points of ``x`` (ensembles, points, runs), judged on
    the points' means as the ledger judges it (rank_trend.RankTrend)."""
    up, down = rank_trend.tail_counts(null, _spearman_rows(x.mean(-1)))
    return np.minimum(1.0, 2.0 * np.minimum(up, down) / null.size)


def ledger_rows(spec: dict, rng) -> list[Row]:
    """The surrogate ledger's family-wise error rate: ``claims`` tested claims (Holm's m), every one at its
    band's edge (the truth on the boundary, so any verdict but unresolved is an error), Holm's procedure at
    ``level`` over the family.  Each claim's statistic is drawn, not refitted: the mean of ``seeds`` runs for
    a claim judged by Student t; for a trend claim (one per entry of ``trends``, its number of points) the
    means of ``seeds`` runs at each point with no trend, judged by the exact permutation test
    (rank_trend.RankTrend).  The runs are skew-normal at each of ``skewness`` (default 0: normal), a row each.
    Rows: the ledger as it is (those two methods); as it was (``bootstrap`` of the claims by the percentile
    bootstrap over runs with its Monte Carlo p-value, the rest Student t; normal runs), where ``bootstrap``
    is given; and Student t for every claim (normal runs)."""
    m_total, n, k = spec["ensembles"], spec["seeds"], spec["claims"]
    trends, boot = [int(t) for t in spec.get("trends", [])], int(spec.get("bootstrap", 0))
    level, replicates = spec["level"], spec.get("replicates", 0)
    alpha = 1.0 - level
    nulls = {kp: rank_trend.untied_null(kp) for kp in set(trends)}
    skews = [float(g) for g in spec.get("skewness", [0.0])]
    names = [f"as the ledger is, skewness {g:g}" for g in skews] + (["as the ledger was"] if boot else []) + [
        "Student t for every claim"]
    errors = dict.fromkeys(names, 0)

    def p_of(x, xs_trend):  # the ledger's p-values: Student t, then the trends by permutation
        p = _t_p(x)
        for j, (kp, xt) in enumerate(zip(trends, xs_trend, strict=True)):
            p[:, j] = _trend_p(nulls[kp], xt)
        return p

    done = 0
    while done < m_total:
        m_ = min(20, m_total - done)
        ps = {}
        for g in skews:
            draw = coverage.skew_normal(0.0, 1.0, g)
            x = draw(rng, m_ * k, n).reshape(m_, k, n)
            xt = [draw(rng, m_ * kp, n).reshape(m_, kp, n) for kp in trends]
            ps[f"as the ledger is, skewness {g:g}"] = p_of(x, xt)
        x = rng.standard_normal((m_, k, n))
        p_t = _t_p(x)
        ps["Student t for every claim"] = p_t
        if boot:
            xb = x[:, :boot]
            idx = rng.integers(0, n, (m_, boot, replicates, n))
            reps = np.take_along_axis(xb[:, :, None, :].repeat(replicates, 2), idx, axis=3).mean(-1)
            below, above = (reps < 0).sum(-1), (reps > 0).sum(-1)
            p_b = ensemble.monte_carlo_p(np.minimum(below, above), replicates, n)
            ps["as the ledger was"] = np.concatenate([p_b, p_t[:, boot:]], axis=1)
        for name, p in ps.items():
            # Holm decides anything only if its smallest p-value passes the first step
            errors[name] += int(np.count_nonzero(p.min(1) <= alpha / k))
        done += m_
    points = "/".join(str(t) for t in sorted(set(trends)))
    words = {**{f"as the ledger is, skewness {g:g}": f"{k} claims at their band's edge, {len(trends)} trends by "
                f"permutation over {points} points, the rest Student t, runs skew-normal (skewness {g:g})"
                for g in skews},
             "as the ledger was": f"{k} claims at their band's edge, {boot} by percentile bootstrap, the rest "
                                  "Student t, runs normal",
             "Student t for every claim": f"{k} claims at their band's edge, all Student t, runs normal"}
    return [Row(name, n, level, m_total, e, statistic="ledger", shape=words[name]) for name, e in errors.items()]


def observed_ledger_row(spec: dict, claim_skewness) -> Row:
    """The surrogate ledger with each claim's runs as skewed as the real ones: the claims read from the real
    ledger (``claim_skewness``, the ``run_skewness`` of each claim its Student t, t on the log or chi-square
    decides; NaN counted as 0), each at its band's edge with the mean of ``seeds`` skew-normal runs at that
    skewness (clipped to the family's +-0.99), judged by Student t; the trend claims of ``trends`` by the
    permutation test, whose runs may be drawn normal: the test is exact whatever their shape, the points being
    exchangeable with no trend.  Holm at ``level`` over all of them.  Its own stream (seed and "observed"), so
    adding it leaves every other row as it was."""
    m_total, n = spec["ensembles"], spec["seeds"]
    trends = [int(t) for t in spec.get("trends", [])]
    skews = np.nan_to_num(np.asarray(list(claim_skewness), float), nan=0.0)
    k = skews.size + len(trends)
    alpha = 1.0 - spec["level"]
    nulls = {kp: rank_trend.untied_null(kp) for kp in set(trends)}
    draws = [coverage.skew_normal(0.0, 1.0, g) for g in skews]
    rng = ensemble.keyed_rng("calibration", "observed ledger", spec.get("seed", 0))
    errors = done = 0
    while done < m_total:
        m_ = min(20, m_total - done)
        x = np.stack([d(rng, m_, n) for d in draws], axis=1)  # (ensembles, claims, runs)
        p = _t_p(x)
        for kp in trends:
            p = np.concatenate([p, _trend_p(nulls[kp], rng.standard_normal((m_, kp, n)))[:, None]], axis=1)
        errors += int(np.count_nonzero(p.min(1) <= alpha / k))
        done += m_
    a = np.abs(skews)
    shape = (f"{k} claims at their band's edge, {len(trends)} trends by permutation, the rest Student t, each "
             f"claim's runs skew-normal at the skewness of its real runs (|skewness| median {np.median(a):.2f}, "
             f"90th percentile {np.percentile(a, 90):.2f}, largest {a.max():.2f})")
    return Row("as the ledger is, skewness as observed", n, spec["level"], m_total, errors, statistic="ledger",
               shape=shape)


def ratio_rows(spec: dict, rng) -> list[Row]:
    """A ratio of two means over runs (claims 2b, 4, 5, 6b), by Student t on its log (the delta method,
    ensemble.log_ratio_t): per-run values lognormal with log-spread ``sigma`` at both points, the same mean, so
    the true ratio is 1."""
    out = []
    for n in spec["seeds"]:
        for sigma in spec["sigmas"]:
            x = rng.lognormal(0.0, sigma, (spec["ensembles"], 2, n))
            m, se = x.mean(-1), x.std(-1, ddof=1) / math.sqrt(n)
            for level in spec["levels"]:
                misses = 0
                for i in range(spec["ensembles"]):
                    d = ensemble.log_ratio_t(ensemble.StudentT(m[i, 0], se[i, 0], n - 1.0),
                                             ensemble.StudentT(m[i, 1], se[i, 1], n - 1.0))
                    lo, hi = ensemble.dist_interval(d, level)
                    misses += not lo <= 1.0 <= hi
                skew = (math.exp(sigma**2) + 2.0) * math.sqrt(math.exp(sigma**2) - 1.0)
                out.append(Row("Student t on the log", n, level, spec["ensembles"], misses, statistic="ratio",
                               shape=f"lognormal runs, log-spread {sigma:g} (skewness {skew:.2f}), true ratio 1"))
    return out


def sd_rows(spec: dict, rng) -> list[Row]:
    """A standard deviation over n runs (claim 1b) by its chi-square interval (ensemble.SdChi2): skew-normal
    per-run values of true sd 1, two-sided misses."""
    out = []
    for n in spec["seeds"]:
        for skew in spec["skewness"]:
            x = coverage.skew_normal(0.0, 1.0, skew)(rng, spec["ensembles"], n)
            sd = x.std(1, ddof=1)
            for level in spec["levels"]:
                a = (1.0 - level) / 2.0
                lo = sd * np.sqrt((n - 1) / stats.chi2.isf(a, n - 1))
                hi = sd * np.sqrt((n - 1) / stats.chi2.ppf(a, n - 1))
                misses = int(np.count_nonzero((lo > 1.0) | (hi < 1.0)))
                out.append(Row("chi-square", n, level, spec["ensembles"], misses, statistic="sd",
                               shape=f"skew-normal, skewness {skew:g}, true sd 1"))
    return out


def run_study(spec: dict, claim_skewness=None) -> list[Row]:
    """Every row of the calibration table for a config's ``calibration`` section; with ``claim_skewness``
    (claims_skewness of a real ledger's CSV) and ``ledger: {observed: true}``, the surrogate ledger at the
    observed skewness as the last row."""
    observed = bool(spec.get("ledger", {}).get("observed"))
    if observed and claim_skewness is None:  # before any work
        raise ValueError("calibration.ledger.observed needs the real ledger's CSV (hopperflow study "
                         "calibration --claims results/<config>/claims.csv)")
    if spec.get("tails") or spec.get("laws"):
        from .calibration_clogging import check

        check(spec)  # before any row: one line naming the key
    rng = np.random.default_rng(spec.get("seed", 0))
    rows = mean_rows(spec["mean"], rng) + rank_rows(spec["rank"], rng)
    if spec.get("ledger"):
        rows += ledger_rows(spec["ledger"], rng)
    if spec.get("alpha"):
        rows += alpha_rows(spec["alpha"], rng)
    if spec.get("ratio"):  # after alpha: adding it left every earlier row as it was
        rows += ratio_rows(spec["ratio"], rng)
    if spec.get("sd"):  # last, for the same reason
        rows += sd_rows(spec["sd"], rng)
    if spec.get("poisson"):
        rows += poisson_rows({"seed": spec.get("seed", 0), **spec["poisson"]})
    if spec["rank"].get("spread"):
        rows += rank_spread_rows({"seed": spec.get("seed", 0), **spec["rank"]})
    if spec.get("tails") or spec.get("laws"):  # the clogging family's tests, each on its own stream
        from .calibration_clogging import law_rows, tail_rows

        if spec.get("tails"):
            rows += tail_rows({"seed": spec.get("seed", 0), **spec["tails"]})
        if spec.get("laws"):
            rows += law_rows({"seed": spec.get("seed", 0), **spec["laws"]})
    if observed:
        rows.append(observed_ledger_row({"seed": spec.get("seed", 0), **spec["ledger"]}, claim_skewness))
    return rows


def claims_skewness(csv_text: str) -> list[float]:
    """From a ledger's CSV: the run_skewness of each claim that was tested (a finite ci_level) and is not a
    trend by permutation (those are drawn by the surrogate's ``trends``)."""
    import csv
    import io

    # claims by the pooled rate (exact Poisson and t) come along, drawn as a mean of normal runs: they are
    # decided near 0 clogs, where the Poisson test is conservative
    rows = list(csv.DictReader(io.StringIO(csv_text)))
    if rows and "run_skewness" not in rows[0]:
        raise ValueError("the claims CSV has no run_skewness column: it was written before the calibration "
                         "study read it; rerun hopperflow claims")
    return [float(r["run_skewness"]) for r in rows
            if math.isfinite(float(r["ci_level"])) and r["ci_method"] != rank_trend.RankTrend.method]


def to_csv(rows: list[Row]) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["statistic", "shape", "method", "n", "level", "nominal", "ensembles", "misses", "rate", "mc_se",
                "exact_low", "exact_high", "delivers"])
    for r in rows:
        lo, hi = r.exact_interval()
        w.writerow([r.statistic, r.shape, r.method, r.n, f"{r.level:g}", f"{r.nominal:.6g}", r.ensembles, r.misses,
                    f"{r.rate:.6g}", f"{r.mc_se:.3g}", f"{lo:.6g}", f"{hi:.6g}", int(r.delivers)])
    return buf.getvalue()


def to_markdown(rows: list[Row], command: str) -> str:
    lines = ["# Calibration: measured miss rates of the interval methods", "",
             f"Generated by `{command}` (hopperflow.studies.calibration); regenerate it rather than editing it.", "",
             "Each row: synthetic ensembles with a known truth, the method's interval at `level`, the fraction that "
             "missed (rank: a sign decided with no trend, one-sided), its Monte Carlo standard error at the nominal "
             "rate and the exact 95% interval of the true rate. `delivers`: that interval reaches the nominal rate.",
             "", "| statistic | population | method | n | level | nominal | ensembles | missed | MC se | exact 95% "
             "| delivers |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lo, hi = r.exact_interval()
        lines.append(f"| {r.statistic} | {r.shape} | {r.method} | {r.n} | {r.level:g} | {r.nominal:.3%} | "
                     f"{r.ensembles} | {r.rate:.3%} | {r.mc_se:.2%} | [{lo:.3%}, {hi:.3%}] | "
                     f"{'yes' if r.delivers else '**no**'} |")
    return "\n".join(lines) + "\n"
