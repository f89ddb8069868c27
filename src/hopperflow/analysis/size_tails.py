"""The tail form of censored avalanche sizes: exponential, power law or stretched exponential, by likelihood.

An avalanche size s is a whole number of droplets (between two clogs).  Each model is a continuous survival
function S(x) on x >= s_min, discretised: P(size = s) = S(s) - S(s + 1), and a stretch censored at c (the run
ended c droplets after its last clog, so the avalanche had at least c) contributes P(size >= c) = S(c):

- exponential            S(x) = exp(-lam (x - s_min)): the geometric law, that of clogs arriving as a
                         Poisson process in the droplets that pass (Thomas & Durian, PRL 114, 178001, 2015);
- power law              S(x) = (x / s_min)^(1 - alpha), alpha > 1, s_min >= 1;
- stretched exponential  S(x) = exp(-lam (x^beta - s_min^beta)), beta >= BETA_MIN, the exponential at beta = 1
                         (and a power law as beta -> 0, which the bound keeps apart).

Each is fitted by maximum likelihood on the sizes >= s_min (the exponential in closed form, the others by a
bounded search).  The exponential is compared with the power law by Vuong's normalised log-likelihood ratio
(non-nested) and with the stretched exponential, which nests it, by Wilks' chi^2 with one degree of freedom
(tails.likelihood_ratio); the log-likelihoods are per avalanche, censored stretches counted as observations.
Discreteness matters where sizes are a few droplets (narrow exits), which a continuous fit would distort.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from .tails import likelihood_ratio

P_DECIDE = 0.05  # a likelihood-ratio comparison decides below this p-value
# the stretched exponential tends to a power law as beta -> 0 (x^beta ~ 1 + beta ln x, so S ~ (x/s_min)^-lam beta):
# beta is kept at or above this, where x^beta still doubles over 1 < x < 10^3, so that the two stay apart
BETA_MIN = 0.1
MIN_AVALANCHES = 10  # completed avalanches in the tail below which no form is told


def _tail(sizes, observed, s_min: int):
    s = np.asarray(sizes, float)
    o = np.asarray(observed, bool)
    keep = s >= s_min
    return s[keep], o[keep]


def _log_pmf(log_s, log_s_next):
    """log(S(s) - S(s + 1)) from the two log-survivals, without cancellation."""
    return log_s + np.log(-np.expm1(np.minimum(log_s_next - log_s, -1e-300)))


def _loglik(log_surv, s, observed) -> np.ndarray:
    """Per-avalanche log-likelihood under the survival ``log_surv(x)`` (a log S function)."""
    ls = log_surv(s)
    return np.where(observed, _log_pmf(ls, log_surv(s + 1.0)), ls)


def _exp_log_surv(lam, s_min):
    return lambda x: -lam * (x - s_min)


def _power_log_surv(alpha, s_min):
    return lambda x: (1.0 - alpha) * np.log(x / s_min)


def _stretched_log_surv(lam, beta, s_min):
    return lambda x: -lam * (x**beta - float(s_min) ** beta)


def fit_exponential(s, observed, s_min: int) -> dict:
    """Geometric maximum likelihood with right-censoring: q = A / (A + n_obs), A the droplets past s_min summed
    over every stretch; lam = -ln q (infinite where every completed avalanche is s_min and none is censored)."""
    a, n = float(np.sum(s - s_min)), int(np.sum(observed))
    lam = math.inf if a == 0 else (-math.log(a / (a + n)) if n else 0.0)
    ll = _loglik(_exp_log_surv(lam, s_min), s, observed) if math.isfinite(lam) and lam > 0 else None
    return {"lam": lam, "loglik": ll}


def fit_power_law(s, observed, s_min: int) -> dict:
    """alpha maximising the discretised power law's likelihood on (1, 50]."""
    def nll(alpha):
        return -float(np.sum(_loglik(_power_log_surv(alpha, s_min), s, observed)))

    res = optimize.minimize_scalar(nll, bounds=(1.0 + 1e-6, 50.0), method="bounded",
                                   options={"xatol": 1e-8})
    return {"alpha": float(res.x), "loglik": _loglik(_power_log_surv(res.x, s_min), s, observed)}


def fit_stretched(s, observed, s_min: int, lam0: float) -> dict:
    """(lam, beta) maximising the discretised stretched exponential's likelihood, from the exponential's lam at
    beta = 1 (Nelder-Mead on their logarithms)."""
    def nll(v):
        lam, beta = math.exp(v[0]), math.exp(v[1])
        if beta < BETA_MIN:
            return math.inf
        ll = _loglik(_stretched_log_surv(lam, beta, s_min), s, observed)
        return -float(np.sum(ll)) if np.all(np.isfinite(ll)) else math.inf

    best = None
    for beta0 in (1.0, 0.5, 2.0):  # a few starts: the surface is curved in (lam, beta)
        lam_start = lam0 * float(max(s_min, 1)) ** (1.0 - beta0) / beta0
        res = optimize.minimize(nll, [math.log(lam_start), math.log(beta0)], method="Nelder-Mead",
                                options={"xatol": 1e-9, "fatol": 1e-10, "maxiter": 4000})
        if best is None or res.fun < best.fun:
            best = res
    lam, beta = math.exp(best.x[0]), math.exp(best.x[1])
    return {"lam": lam, "beta": beta, "loglik": _loglik(_stretched_log_surv(lam, beta, s_min), s, observed)}


def tail_form(sizes, observed, s_min: int = 1, p_decide: float = P_DECIDE) -> dict:
    """The avalanche-size tail's form on sizes >= ``s_min``: each model's fit, the two comparisons and a verdict.

    ``verdict``: "exponential" where neither alternative fits better at p < ``p_decide`` (the exponential
    stands, as a null does); "power law" where Vuong's test prefers it to the exponential, "stretched
    exponential" where Wilks' test rejects beta = 1; where both do, the better of the two by Vuong's test between
    them, or "power law or stretched exponential" where it cannot tell; "undecided" below MIN_AVALANCHES
    completed avalanches in the tail, or where every one is s_min (no spread to tell forms apart).  ``R_power`` and
    ``R_stretched``: log-likelihood of the exponential minus the alternative's (> 0 favours the exponential)."""
    s_min = max(1, int(s_min))
    s, o = _tail(sizes, observed, s_min)
    out = {"s_min": s_min, "n_tail": int(s.size), "n_completed": int(o.sum()), "lam": math.nan, "alpha": math.nan,
           "beta": math.nan, "R_power": math.nan, "p_power": math.nan, "R_stretched": math.nan,
           "p_stretched": math.nan, "verdict": "undecided"}
    if out["n_completed"] < MIN_AVALANCHES:
        return out
    ex = fit_exponential(s, o, s_min)
    out["lam"] = ex["lam"]
    if ex["loglik"] is None:
        return out
    pw = fit_power_law(s, o, s_min)
    st = fit_stretched(s, o, s_min, ex["lam"])
    vs_power = likelihood_ratio(ex["loglik"], pw["loglik"])
    # the stretched exponential nests the exponential: its fit is never worse (a search that stopped short is
    # held at the exponential's likelihood)
    ll_st = st["loglik"] if np.sum(st["loglik"]) >= np.sum(ex["loglik"]) else ex["loglik"]
    vs_stretched = likelihood_ratio(ex["loglik"], ll_st, nested=True)
    out.update(alpha=pw["alpha"], beta=st["beta"], R_power=vs_power["R"], p_power=vs_power["p"],
               R_stretched=vs_stretched["R"], p_stretched=vs_stretched["p"])
    power = vs_power["R"] < 0 and vs_power["p"] < p_decide
    stretched = vs_stretched["p"] < p_decide
    if power and stretched:  # both fit better than the exponential: the better of them where Vuong tells them apart
        between = likelihood_ratio(pw["loglik"], ll_st)
        out["verdict"] = (("power law" if between["R"] > 0 else "stretched exponential") if between["p"] < p_decide
                          else "power law or stretched exponential")
    else:
        out["verdict"] = "power law" if power else "stretched exponential" if stretched else "exponential"
    return out
