"""The mean avalanche size against exit width: the published laws fitted by maximum likelihood on the clogs.

At one driving g the runs at exit width w (in droplet diameters) pass T droplets and clog k times.  A clog
as a Bernoulli trial at each droplet's turn, with probability p, makes the sizes geometric, P(s) = p (1 - p)^s
with mean <s> = (1 - p)/p, and the censored log-likelihood of every size, the stretch after the last clog
included, sum_w [k ln p + T ln(1 - p)]: the likelihood of the avalanche sizes themselves (a geometric size's
depends on its droplets and clogs only), not a fit to binned means.  Its maximum at one width is <s> = T/k,
observables.mean_avalanche.  Widths where no clog was seen count, as droplets that did not clog.

Laws of <s>(w):
- Thomas & Durian (PRL 114, 178001, 2015): the fraction of flowing configurations that clog is
  F = exp[-C (w^a - 1)], and <s> is proportional to 1/F: ln <s> = ln s1 + C (w^a - 1), C > 0, with a free
  ("thomas_durian") or a = 2, the dimension ("thomas_durian_a2");
- a critical outlet (Zuriguel et al., PRE 71, 051303, 2005): <s> = A / (w_c - w)^gamma, w_c above every
  width fitted, gamma > 0 ("critical").

They are compared by AIC = 2 k - 2 ln L (k the law's parameters; the two three-parameter laws differ by
2 ln L alone); the constants' and the AIC difference's spread come from a bootstrap over whole runs within each
width (``bootstrap``), the runs being the independent units.

AIC ranks laws but does not say that either fits.  ``lack_of_fit`` tests one law against the model with one
<s> per width (its lack of fit, a likelihood ratio on the pooled clogs) scaled by how much the runs at one
width scatter about their width's <s> (the pure error, Pearson's statistic over the runs): the F test of a
regression with replicates, which packings that clog more or less than each other (overdispersion) do not fool.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, special, stats

MIN_WIDTHS = 4  # widths a law is fitted on at the least (three constants)
MIN_CLOGGED_WIDTHS = 3  # of them with a clog


def fittable(points: dict) -> bool:
    """Whether ``points`` (width -> list of (clogs, droplets) per run) has widths enough to fit a law to."""
    clogged = sum(sum(c for c, _ in runs) > 0 for runs in points.values())
    return len(points) >= MIN_WIDTHS and clogged >= MIN_CLOGGED_WIDTHS


@dataclass(frozen=True)
class Law:
    name: str
    params: tuple[str, ...]
    # ln <s> at widths w from the unconstrained vector v (and the widths' maximum, for w_c's bound)
    log_mean: object
    # v from named values, for starting points and to report them
    unpack: object


def _td_log_mean(v, w, _wmax):
    return v[0] + math.exp(v[1]) * (w ** math.exp(v[2]) - 1.0)


def _td2_log_mean(v, w, _wmax):
    return v[0] + math.exp(v[1]) * (w**2 - 1.0)


def _crit_log_mean(v, w, wmax):
    wc = wmax + math.exp(v[1])
    return v[0] - math.exp(v[2]) * np.log(wc - w)


LAWS = {
    "thomas_durian": Law("thomas_durian", ("ln_s1", "C", "a"), _td_log_mean,
                         lambda v, wmax: {"ln_s1": v[0], "C": math.exp(v[1]), "a": math.exp(v[2])}),
    "thomas_durian_a2": Law("thomas_durian_a2", ("ln_s1", "C"), _td2_log_mean,
                            lambda v, wmax: {"ln_s1": v[0], "C": math.exp(v[1]), "a": 2.0}),
    "critical": Law("critical", ("ln_A", "w_c", "gamma"), _crit_log_mean,
                    lambda v, wmax: {"ln_A": v[0], "w_c": wmax + math.exp(v[1]), "gamma": math.exp(v[2])}),
}


def _counts(points):
    """(w, k, T) arrays summed over each width's runs from ``points``: width -> list of (clogs, droplets)."""
    w = np.array(sorted(points), float)
    k = np.array([sum(c for c, _ in points[x]) for x in sorted(points)], float)
    t = np.array([sum(d for _, d in points[x]) for x in sorted(points)], float)
    return w, k, t


def log_likelihood(log_mean, k, t) -> float:
    """sum [k ln p + T ln(1 - p)] with p = 1/(1 + <s>) from ln <s> (k clogs, T droplets passed)."""
    m = np.asarray(log_mean, float)
    if not np.all(np.isfinite(m)):
        return -math.inf
    log_p = -np.logaddexp(0.0, m)  # ln 1/(1 + e^m)
    return float(np.sum(k * log_p + t * (m + log_p)))


def _starts(name, w, k, t):
    """Starting vectors from a straight line through the observed ln <s> (clogless widths at T droplets)."""
    s = np.log(np.maximum(t, 1.0) / np.maximum(k, 1.0))
    wmax = float(w.max())
    out = []
    if name.startswith("thomas_durian"):
        for a in ((2.0,) if name == "thomas_durian_a2" else (1.0, 2.0, 4.0)):
            x = w**a - 1.0
            slope = max(np.polyfit(x, s, 1)[0], 1e-3) if np.ptp(x) > 0 else 1.0
            v = [float(s[0] - slope * x[0]), math.log(slope)]
            out.append(v if name == "thomas_durian_a2" else v + [math.log(a)])
    else:
        for gap in (0.05, 0.3, 1.0, 3.0):
            x = -np.log(wmax + gap - w)
            slope = max(np.polyfit(x, s, 1)[0], 1e-2) if np.ptp(x) > 0 else 1.0
            out.append([float(np.mean(s - slope * x)), math.log(gap), math.log(slope)])
    return out


def fit(name: str, points: dict) -> dict:
    """Maximum-likelihood fit of law ``name`` to ``points`` (width -> list of (clogs, droplets) per run):
    its constants, ln L, AIC and <s> at each width."""
    law = LAWS[name]
    w, k, t = _counts(points)
    wmax = float(w.max())

    def nll(v):
        ll = log_likelihood(law.log_mean(v, w, wmax), k, t)
        return -ll if math.isfinite(ll) else 1e300

    best = None
    for v0 in _starts(name, w, k, t):
        res = optimize.minimize(nll, v0, method="Nelder-Mead",
                                options={"xatol": 1e-8, "fatol": 1e-9, "maxiter": 20000, "maxfev": 20000})
        if best is None or res.fun < best.fun:
            best = res
    ll = -float(best.fun)
    return {"law": name, **law.unpack(best.x, wmax), "loglik": ll, "aic": 2 * len(law.params) - 2 * ll,
            "widths": w, "mean": np.exp(law.log_mean(best.x, w, wmax)), "converged": bool(best.success),
            "vector": np.array(best.x), "wmax": wmax}


def curve(f: dict, widths) -> np.ndarray:
    """A fitted law's <s> at ``widths`` (within those it was fitted on: the critical law has no value past w_c)."""
    return np.exp(LAWS[f["law"]].log_mean(f["vector"], np.asarray(widths, float), f["wmax"]))


def run_logliks(f: dict, points: dict) -> np.ndarray:
    """Each run's ln L under the fitted law ``f`` (its clogs and droplets at its width's <s>), the runs in
    ``points``' order of sorted widths, then as listed: the units of a Vuong test between laws."""
    out = []
    for w, mean in zip(f["widths"], f["mean"]):
        log_p = -math.log1p(mean)  # p = 1/(1 + <s>)
        log_q = math.log(mean) + log_p
        out += [k * log_p + t * log_q for k, t in points[float(w)]]
    return np.array(out, float)


def lack_of_fit(f: dict, points: dict) -> dict:
    """Law fit ``f`` (from ``fit``, on ``points``: width -> list of (clogs, droplets) per run) against one <s>
    per width: ``deviance`` 2 [ln L(one <s> per width) - ln L(law)] on ``dof`` = widths - constants; the runs'
    ``dispersion``, Pearson's sum over the runs of (k - T h)^2 / (T h), h = K/T the hazard per droplet of the
    run's width, over ``dof_runs`` = runs - widths (widths where no run clogged add nothing and count no
    degree of freedom: their runs all match their width's h = 0); ``F`` = (deviance/dof) / dispersion with
    ``p`` its upper tail at (dof, dof_runs).  Under the law F is about 1; a law whose <s> misses the widths'
    by more than the runs scatter gives a small p.  p is NaN with no degree of freedom either side or no
    scatter to scale by."""
    w, k, t = _counts(points)
    n_params = len(LAWS[f["law"]].params)
    # one <s> per width: p = K/(K + T), 1 - p = T/(K + T) (0 ln 0 = 0 for a width without clogs)
    tot = np.maximum(k + t, 1.0)
    sat = float(np.sum(special.xlogy(k, k / tot) + special.xlogy(t, t / tot)))
    deviance = max(0.0, 2.0 * (sat - log_likelihood(np.log(f["mean"]), k, t)))
    dof = len(w) - n_params
    pearson, dof_runs = 0.0, 0
    for x, kw, tw in zip(w, k, t):
        runs = [(kr, tr) for kr, tr in points[float(x)] if kr + tr > 0]
        if kw <= 0 or tw <= 0 or len(runs) < 2:
            continue
        kr, tr = np.array(runs, float).T
        expected = tr * (kw / tw)
        seen = expected > 0  # a run that clogged before any droplet passed has nothing to scatter about
        pearson += float(np.sum((kr[seen] - expected[seen]) ** 2 / expected[seen]))
        dof_runs += len(runs) - 1
    dispersion = pearson / dof_runs if dof_runs > 0 else math.nan
    ok = dof > 0 and dof_runs > 0 and dispersion > 0
    f_stat = (deviance / dof) / dispersion if ok else math.nan
    p = float(stats.f.sf(f_stat, dof, dof_runs)) if ok else math.nan
    return {"deviance": deviance, "dof": dof, "dispersion": dispersion, "dof_runs": dof_runs, "F": f_stat, "p": p}


def mean_at(name: str, params: dict, widths) -> np.ndarray:
    """Law ``name``'s <s> at ``widths`` from its named constants (those ``fit`` reports): the truths the
    calibration study draws runs from."""
    w = np.asarray(widths, float)
    wmax = float(w.max())
    if name == "critical":
        if not params["w_c"] > wmax:
            raise ValueError(f"critical law: w_c = {params['w_c']} must exceed every width (largest {wmax})")
        v = [params["ln_A"], math.log(params["w_c"] - wmax), math.log(params["gamma"])]
    else:
        v = [params["ln_s1"], math.log(params["C"])] + ([math.log(params["a"])] if name == "thomas_durian" else [])
    return np.exp(LAWS[name].log_mean(v, w, wmax))


def compare(points: dict, laws=("thomas_durian", "thomas_durian_a2", "critical")) -> dict:
    """Every law fitted to the same points, by name, and each AIC's difference from the critical law's
    (``delta_aic[name]`` = AIC(critical) - AIC(name): > 0 favours ``name``)."""
    fits = {n: fit(n, points) for n in laws}
    ref = fits.get("critical")
    delta = {n: (ref["aic"] - f["aic"]) if ref else math.nan for n, f in fits.items() if n != "critical"}
    return {"fits": fits, "delta_aic": delta}


def bootstrap(points: dict, replicates: int, rng, laws=("thomas_durian", "thomas_durian_a2", "critical")) -> dict:
    """The comparison refitted on ``replicates`` resamples of whole runs within each width: per law each
    constant's replicates, and each ``delta_aic``'s; NaN throughout where a width has fewer than
    ensemble.MIN_RUNS_BOOTSTRAP runs (fewer cannot show the spread over runs: one run resamples to itself)."""
    from .ensemble import MIN_RUNS_BOOTSTRAP

    names = {n: LAWS[n].params for n in laws}
    if min(len(runs) for runs in points.values()) < MIN_RUNS_BOOTSTRAP:
        nan = np.full(replicates, math.nan)
        return {"params": {n: {p: nan.copy() for p in ps} for n, ps in names.items()},
                "delta_aic": {n: nan.copy() for n in laws if n != "critical"}}
    out = {"params": {n: {p: [] for p in ps} for n, ps in names.items()},
           "delta_aic": {n: [] for n in laws if n != "critical"}}
    for _ in range(replicates):
        res = {w: [runs[i] for i in rng.integers(0, len(runs), len(runs))] for w, runs in points.items()}
        c = compare(res, laws)
        for n, f in c["fits"].items():
            for p in names[n]:
                out["params"][n][p].append(f[p] if p in f else math.nan)
        for n, d in c["delta_aic"].items():
            out["delta_aic"][n].append(d)
    return {"params": {n: {p: np.array(v) for p, v in ps.items()} for n, ps in out["params"].items()},
            "delta_aic": {n: np.array(v) for n, v in out["delta_aic"].items()}}
