"""Heavy-tail fits of exit intervals, after Clauset, Shalizi & Newman (SIAM Rev. 51, 661, 2009).

Models on the tail x >= x_min (continuous):
- power law       p(x) = (alpha - 1)/x_min (x/x_min)^-alpha
- exponential     p(x) = lambda exp(-lambda (x - x_min))
- truncated power law (power law with exponential cutoff)
                  p(x) = x^-alpha e^-lambda x / Z,  Z = lambda^(alpha-1) Gamma(1 - alpha, lambda x_min)

Power law: for a given x_min the maximum-likelihood exponent is
alpha = 1 + n / sum ln(x_i/x_min) (their Eq. 3.1); we use n - 1 in the
numerator, the small-sample (unbiased) form, with standard error
(alpha - 1)/sqrt(n).  x_min is the candidate minimising the
Kolmogorov-Smirnov distance D between the tail and the fit (their Sec. 3.3);
the scan (``xmin``) runs in numba over at most ``max_candidates``
candidates (all distinct values when there are fewer, else evenly spaced
in rank), pruned but with the full scan's result.

Uncertainty: the bootstrap redoes the x_min choice on resampled data
(their Sec. 3.4).  Goodness of fit: the semi-parametric bootstrap p-value
(their Sec. 4.1).  Both are in ``resampling``.  Model comparison: Vuong's normalised log-likelihood
ratio for non-nested models (power law vs exponential), Wilks' chi^2 with
one degree of freedom for nested ones (power law inside the truncated power
law) (their Sec. 5).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize, special, stats

from ..errors import ConfigError
from .gamma import log_upper_gamma
from .resampling import Progress, bootstrap_alpha, full_scan_bootstrap, full_scan_gof, gof_pvalue, power_law_sample
from .xmin import MAX_CANDIDATES, MIN_TAIL, NO_FIT, distinct, exact_full_scan, scan_weighted

__all__ = ["MAX_CANDIDATES", "MIN_TAIL", "bootstrap_alpha", "gof_pvalue", "power_law_sample"]  # re-exported


def power_law_alpha(x, xmin: float) -> tuple[float, float, int]:
    """MLE exponent (small-sample form) of the tail x >= xmin: (alpha, standard error, n_tail)."""
    tail = np.asarray(x, float)
    tail = tail[tail >= xmin]
    n = tail.size
    if n < 2:
        return math.nan, math.nan, n
    s = np.log(tail / xmin).sum()
    a = 1.0 + (n - 1) / s
    return a, (a - 1.0) / math.sqrt(n), n


def fit_power_law(x, xmin: float | None = None, max_candidates: int = MAX_CANDIDATES) -> dict:
    """alpha, alpha_err, xmin, n_tail, ks of the power-law tail (x_min scanned unless given)."""
    x = np.sort(np.asarray(x, float))
    x = x[x > 0]
    nan = dict(NO_FIT)
    if x.size < MIN_TAIL:
        return nan
    if xmin is not None:
        k = int(np.searchsorted(x, xmin, "left"))
        a, err, n = power_law_alpha(x, xmin)
        tail = x[k:]
        if n < 2:
            return nan
        F = 1.0 - (tail / xmin) ** (1.0 - a)
        j = np.arange(tail.size)
        d = float(max(((j + 1) / n - F).max(), (F - j / n).max()))
        return {"alpha": a, "alpha_err": err, "xmin": float(xmin), "n_tail": int(n), "ks": d}
    u, w = distinct(x)
    return scan_weighted(u, np.log(u), w, max_candidates)


# ---- log-likelihoods on a tail ---------------------------------------------------
def loglik_power_law(tail, alpha, xmin):
    return np.log(alpha - 1.0) - np.log(xmin) - alpha * np.log(tail / xmin)


def fit_exponential(x, xmin: float = 0.0) -> dict:
    """MLE of p(x) = lambda exp(-lambda (x - xmin)) on x >= xmin."""
    tail = np.asarray(x, float)
    tail = tail[tail >= xmin]
    if tail.size < 2 or tail.mean() <= xmin:
        return {"rate": math.nan, "rate_err": math.nan}
    lam = 1.0 / (tail.mean() - xmin)
    return {"rate": float(lam), "rate_err": float(lam / math.sqrt(tail.size))}


def loglik_exponential(tail, lam, xmin):
    return np.log(lam) - lam * (tail - xmin)


def _log_z_truncated(alpha, lam, xmin):
    return (alpha - 1.0) * math.log(lam) + log_upper_gamma(1.0 - alpha, lam * xmin)


def loglik_truncated(tail, alpha, lam, xmin):
    return -alpha * np.log(tail) - lam * tail - _log_z_truncated(alpha, lam, xmin)


def fit_truncated_power_law(x, xmin: float, alpha0: float | None = None) -> dict:
    """MLE of the power law with exponential cutoff on x >= xmin: alpha, lambda (and errors)."""
    tail = np.asarray(x, float)
    tail = tail[tail >= xmin]
    n = tail.size
    if n < MIN_TAIL:
        return {"alpha": math.nan, "rate": math.nan, "alpha_err": math.nan, "rate_err": math.nan, "loglik": math.nan}
    slog, sx = np.log(tail).sum(), tail.sum()

    def nll(q):
        a, loglam = q
        lam = math.exp(loglam)
        try:
            return a * slog + lam * sx + n * _log_z_truncated(a, lam, xmin)
        except (ArithmeticError, ValueError, OverflowError):
            return math.inf

    a0 = alpha0 if alpha0 is not None and np.isfinite(alpha0) else 1.5
    best = None
    for lam0 in (0.1 / tail.mean(), 1.0 / tail.mean(), 1e-3 / tail.mean()):
        r = optimize.minimize(nll, [a0, math.log(lam0)], method="Nelder-Mead",
                              options={"xatol": 1e-9, "fatol": 1e-10, "maxiter": 4000})
        if best is None or r.fun < best.fun:
            best = r
    a, lam = float(best.x[0]), float(math.exp(best.x[1]))
    # standard errors from the numerical Hessian of the log-likelihood in (alpha, lambda)
    err_a = err_l = math.nan
    try:
        h = 1e-4

        def f2(a_, l_):
            return nll([a_, math.log(l_)])

        da, dl = h * max(1.0, abs(a)), h * lam
        faa = (f2(a + da, lam) - 2 * f2(a, lam) + f2(a - da, lam)) / da**2
        fll = (f2(a, lam + dl) - 2 * f2(a, lam) + f2(a, lam - dl)) / dl**2
        fal = ((f2(a + da, lam + dl) - f2(a + da, lam - dl) - f2(a - da, lam + dl) + f2(a - da, lam - dl))
               / (4 * da * dl))
        cov = np.linalg.inv(np.array([[faa, fal], [fal, fll]]))
        err_a, err_l = float(math.sqrt(cov[0, 0])), float(math.sqrt(cov[1, 1]))
    except (np.linalg.LinAlgError, ValueError):
        pass
    return {"alpha": a, "rate": lam, "alpha_err": err_a, "rate_err": err_l, "loglik": float(-best.fun)}


def truncated_power_law_sample(rng, alpha: float, lam: float, xmin: float, n: int) -> np.ndarray:
    """n draws by rejection: a power-law (alpha > 1) or exponential proposal, accepted by the other factor."""
    out = np.empty(0)
    while out.size < n:
        m = 2 * (n - out.size) + 16
        if alpha > 1.0:
            prop = power_law_sample(rng, alpha, xmin, m)
            keep = rng.random(m) < np.exp(-lam * (prop - xmin))
        else:
            prop = xmin + rng.exponential(1.0 / lam, m)
            keep = rng.random(m) < (prop / xmin) ** (-alpha)
        out = np.concatenate([out, prop[keep]])
    return out[:n]


# ---- model comparison ------------------------------------------------------------
def likelihood_ratio(l1, l2, nested: bool = False) -> dict:
    """R = sum(l1 - l2) and its p-value: Vuong (non-nested) or Wilks chi^2, 1 dof (nested).

    R > 0 favours model 1.  For nested models model 2 is the larger one.
    """
    d = np.asarray(l1) - np.asarray(l2)
    n = d.size
    R = float(d.sum())
    if nested:
        return {"R": R, "p": float(stats.chi2.sf(abs(2 * R), 1)), "normalized": math.nan}
    sd = float(d.std())
    if sd == 0 or n == 0:
        return {"R": R, "p": 1.0, "normalized": 0.0}
    return {"R": R, "p": float(special.erfc(abs(R) / (sd * math.sqrt(2 * n)))), "normalized": R / (sd * math.sqrt(n))}


# ---- classification --------------------------------------------------------------
CLASS_RULE = {
    "p_lr": 0.1,  # a likelihood-ratio decision needs p below this
    # a power law steeper than this is not called one (the paper: alpha > 3 signals the crossover)
    "alpha_power_max": 3.0,
    "alpha_exponential_min": 6.0,  # a tail steeper than this is called exponential outright
    "p_gof_min": 0.1,  # with a goodness-of-fit test: a power law needs p at least this
    "body_quantile": 0.1,  # the broad comparison uses the data above this quantile
}


def classify(result: dict, rule: dict | None = None) -> str:
    """'power law', 'exponential', 'intermediate' or 'unfit' from a ``fit_intervals`` result.

    Two Vuong comparisons of power law against exponential: on the
    power-law tail (x >= x_min) and on the broad sample (x above the
    ``body_quantile`` quantile, both models refitted there).  The tail alone
    cannot tell a steep power law from an exponential when x_min sits far
    out; the broad sample can.
    - unfit: no power-law tail could be fitted (alpha not finite);
    - power law: the tail favours the power law (R > 0, p < p_lr),
      alpha <= alpha_power_max, and (if computed) the goodness-of-fit p-value
      is at least p_gof_min;
    - exponential: alpha > alpha_exponential_min, or the broad sample
      favours the exponential (R < 0, p < p_lr) while the tail does not
      significantly favour the power law;
    - intermediate: everything else.
    """
    r = {**CLASS_RULE, **(rule or {})}
    a = result["alpha"]
    if a is None or not np.isfinite(a):
        return "unfit"
    tail, broad = result["pl_vs_exp"], result["pl_vs_exp_broad"]
    tail_pl = tail["R"] > 0 and tail["p"] < r["p_lr"]
    gof = result.get("gof_p", math.nan)
    gof_ok = gof is None or not np.isfinite(gof) or gof >= r["p_gof_min"]
    if tail_pl and a <= r["alpha_power_max"] and gof_ok:
        return "power law"
    if a > r["alpha_exponential_min"] or (broad["R"] < 0 and broad["p"] < r["p_lr"] and not tail_pl):
        return "exponential"
    return "intermediate"


def broad_comparison(x, quantile: float) -> dict:
    """Power law vs exponential, each fitted by ML on x >= the given quantile of x."""
    xb = float(np.quantile(x, quantile))
    xb = xb if xb > 0 else float(x[x > 0].min())
    b = x[x >= xb]
    a, _, n = power_law_alpha(b, xb)
    ex = fit_exponential(b, xb)
    if n < MIN_TAIL or not np.isfinite(a) or not np.isfinite(ex["rate"]):
        return {"R": math.nan, "p": math.nan, "normalized": math.nan, "xmin": xb}
    return {**likelihood_ratio(loglik_power_law(b, a, xb), loglik_exponential(b, ex["rate"], xb)), "xmin": xb}


def check_fit_options(bootstrap, gof, max_candidates, seed=0) -> None:
    """ConfigError (one line, naming the option) unless the counts are whole numbers in range."""
    for name, flag, v, least in (("bootstrap", "--bootstrap", bootstrap, 0), ("gof", "--gof", gof, 0),
                                 ("max_candidates", "--max-candidates", max_candidates, 2),
                                 ("seed", "--seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < least:
            raise ConfigError(f"fit option {name} ({flag}) must be an integer >= {least}, not {v!r}")


def unfit_reason(x) -> str | None:
    """Why no power-law tail can be fitted to the positive values of x (None: it can be tried)."""
    x = np.asarray(x, float)
    x = x[x > 0]
    if x.size < MIN_TAIL:
        return f"{x.size} positive interval{'' if x.size == 1 else 's'}: a tail fit needs at least {MIN_TAIL}"
    if x.min() == x.max():
        return f"all {x.size} positive intervals are equal ({x.min():g}): a power-law tail needs spread"
    return None


_NO_LR = {"R": math.nan, "p": math.nan, "normalized": math.nan}
_NO_TRUNCATED = {"alpha": math.nan, "rate": math.nan, "alpha_err": math.nan, "rate_err": math.nan, "loglik": math.nan}


def fit_intervals(x, rng=None, bootstrap: int = 0, gof: int = 0, max_candidates: int = MAX_CANDIDATES,
                  rule: dict | None = None, *, progress: Progress | None = None, method: str = "pruned") -> dict:
    """Every fit and comparison of one sample, as a dict (``report.fit_report`` makes it JSON).

    Without a fit (too few or all-equal positive values) the class is
    'unfit' with a 'reason'.  method 'full' runs the original full x_min
    scan instead of the pruned one: same results, slower (tests, benchmark).
    """
    check_fit_options(bootstrap, gof, max_candidates)
    if method not in ("pruned", "full"):
        raise ValueError(f"method must be 'pruned' or 'full', not {method!r}")
    rng = np.random.default_rng(0) if rng is None else rng
    x = np.asarray(x, float)
    x = x[x > 0]
    reason = unfit_reason(x)
    scan = exact_full_scan if method == "full" else fit_power_law
    pl = dict(NO_FIT) if reason else scan(x, max_candidates=max_candidates)
    out = {"n": int(x.size), **pl}
    if not np.isfinite(pl["alpha"]):
        out.update({"exponential": {"rate": math.nan, "rate_err": math.nan}, "truncated_power_law": _NO_TRUNCATED,
                    "pl_vs_exp": _NO_LR, "pl_vs_exp_broad": {**_NO_LR, "xmin": math.nan},
                    "pl_vs_truncated": _NO_LR, "class": "unfit",
                    "reason": reason or f"no x_min candidate leaves a tail of {MIN_TAIL} or more with spread"})
        return out
    xmin = pl["xmin"]
    tail = x[x >= xmin]
    ex = fit_exponential(tail, xmin)
    tp = fit_truncated_power_law(tail, xmin, alpha0=pl["alpha"])
    l_pl = loglik_power_law(tail, pl["alpha"], xmin)
    out["exponential"] = ex
    out["truncated_power_law"] = tp
    out["pl_vs_exp"] = likelihood_ratio(l_pl, loglik_exponential(tail, ex["rate"], xmin))
    if np.isfinite(tp["alpha"]):
        out["pl_vs_truncated"] = likelihood_ratio(l_pl, loglik_truncated(tail, tp["alpha"], tp["rate"], xmin),
                                                  nested=True)
    else:
        out["pl_vs_truncated"] = _NO_LR
    out["pl_vs_exp_broad"] = broad_comparison(x, {**CLASS_RULE, **(rule or {})}["body_quantile"])
    if bootstrap:
        out.update(full_scan_bootstrap(x, rng, bootstrap, max_candidates) if method == "full" else
                   bootstrap_alpha(x, rng, bootstrap, max_candidates, progress, hint=xmin))
    if gof:
        out["gof_p"] = (full_scan_gof(x, pl, rng, gof, max_candidates) if method == "full" else
                        gof_pvalue(x, pl, rng, gof, max_candidates, progress))
        out["gof_count"] = gof
    out["class"] = classify(out, rule)
    return out
