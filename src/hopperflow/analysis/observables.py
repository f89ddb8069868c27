"""Every observable the project publishes, defined once: per run, and over the runs of a parameter point.

The figures' summaries (summaries.py), the claims ledger (claims.py), the
numerical studies (studies/), the tables and ``hopperflow fit`` read these
functions and no others, so a model certified by a study on an observable is
published with that same observable.  ``CATALOGUE`` lists each one: its
function, the runs it applies to, its units, when it is undefined, and how
runs are combined; ``catalogue_markdown`` writes that list as the table of
``docs/generated/observables.md``.

Conventions, which the catalogue repeats entry by entry:

- *Steady* means after the run's transient (``transient_end_time``; the
  ``steady`` flag of each exit).  A compliance run that never leaves its
  transient has no steady state: its observables are NaN, never taken over
  the whole run.
- Exit intervals of a compliance run are every interval between successive
  steady exits: its clogs are the paper's avalanches.  Those of a fixed-g
  run are *flowing* intervals only: an interval that spans a clog (its
  detection, ``clog.quiet_time`` of no exit, and the arch's reset) is the
  clog's duration, not a flowing interval, and is left out.
- Clogging is censored counting.  Each droplet that passes the exit is one
  trial, a clog an event (clogging as a Poisson process in the droplets,
  Thomas & Durian 2015): the droplets after a run's last clog are a
  right-censored avalanche, and count.  P_clog = clogs / droplets passed is
  the maximum-likelihood estimate under censoring (the estimate used before,
  clogs / droplets before the last clog, dropped them and is biased upward:
  ``p_clog_uncensored`` keeps it for the comparison only).  No clog seen
  gives P_clog = 0, always with its upper bound.
- Over runs: uncertainties come from the spread between independent runs
  (analysis.ensemble).  A per-run number is averaged over runs; a fit or a
  distribution is pooled (one fit of every run's intervals: the tail of one
  run is too short) with a bootstrap over whole runs; P_clog and the mean
  avalanche size are ratios of sums (the maximum-likelihood estimate of one
  P for every run, each run weighted by its droplets), with a standard
  error from the runs.  ``p_clog_exact`` pools the droplets of all runs into
  one exact Poisson interval: a stronger assumption (every droplet of every
  run independent, one P), stated where it is drawn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from ..runfile import SAMPLE_TIME, run_config
from . import ensemble
from .intervals import intervals, windowed_counts
from .tails import fit_power_law

SIMPIC_WINDOW_EXITS = 553  # the paper's Fig. simpic: 5.53e5 time units at r = 1e-3, 553 exits expected
MIN_RUN_ALPHA_INTERVALS = 20  # fewest intervals one run's own alpha is fitted from (its spread over seeds)
STUDY_REPLICATES = 400  # bootstrap replicates where only a standard error is needed (the studies)


# ---- per run: what a run file holds, read one way ------------------------------------------------
def is_fixed(ds) -> bool:
    return ds.attrs["driving_mode"] == "fixed"


def transient_end(ds) -> float:
    """When the run's transient ended (NaN: it never did)."""
    return float(ds.attrs.get("transient_end_time", math.nan))


def steady_exit_times(ds) -> np.ndarray:
    """Exit times after the transient, in order."""
    return np.sort(ds.exit_time.values[ds.steady.values == 1])


def flowing_intervals(ds) -> np.ndarray:
    """Intervals between successive steady exits that span no clog (no arch reset between the two exits)."""
    t = steady_exit_times(ds)
    dt = intervals(t)
    if not dt.size or "unclog_time" not in ds or not ds.unclog_time.size:
        return dt
    u = np.sort(ds.unclog_time.values)
    # the interval (t[i], t[i+1]] holds an unclog when the count of unclogs before each end differs
    spans = np.searchsorted(u, t[1:], side="left") > np.searchsorted(u, t[:-1], side="right")
    return dt[~spans]


def exit_intervals(ds) -> np.ndarray:
    """The run's exit intervals Delta t: compliance every steady interval, fixed g the flowing ones."""
    return flowing_intervals(ds) if is_fixed(ds) else intervals(steady_exit_times(ds))


def exit_times(ds) -> np.ndarray:
    """Every exit time of the run, transient included, in order (a run's cumulative exits)."""
    return np.sort(ds.exit_time.values)


def clog_stretches(ds) -> tuple[np.ndarray, np.ndarray]:
    """(start, end) of each fixed-g clog: the last exit before it, and its detection and arch reset."""
    if "clog_time" not in ds:
        return np.zeros(0), np.zeros(0)
    return ds.clog_time.values, ds.unclog_time.values


def steady_exits(ds) -> tuple[np.ndarray, np.ndarray]:
    """(times, droplet ids) of the exits after the transient, in time order (what Fig. intervala picks from)."""
    keep = ds.steady.values == 1
    t, ids = ds.exit_time.values[keep], ds.droplet_id.values[keep]
    order = np.argsort(t, kind="stable")
    return t[order], ids[order]


def exit_time_of(ds, droplet_ids) -> np.ndarray:
    """When each of ``droplet_ids`` exits (NaN: not within the run): Fig. simpic colours a snapshot by it."""
    when = dict(zip(ds.droplet_id.values.tolist(), ds.exit_time.values.tolist()))
    return np.array([when.get(int(i), math.nan) for i in droplet_ids], float)


def g_trace(ds) -> tuple[np.ndarray, np.ndarray]:
    """(sample times, g): the whole run's g(t), transient included (Fig. gravtime draws it)."""
    return ds[SAMPLE_TIME].values, ds.g.values


def steady_g(ds) -> np.ndarray:
    """The g samples after the transient (none if the run never left it)."""
    t0 = transient_end(ds)
    if not math.isfinite(t0):
        return np.zeros(0)
    return ds.g.values[ds[SAMPLE_TIME].values > t0]


def steady_phi(ds) -> float:
    """Area fraction near the exit averaged after the transient (NaN if the run never left it, or has none)."""
    t0 = transient_end(ds)
    if "phi_exit" not in ds or not math.isfinite(t0):
        return math.nan
    return float(ds.phi_exit.values[ds[SAMPLE_TIME].values > t0].mean())


def g_stats(ds) -> dict:
    """Steady-state g of one run: mean, 10th/90th percentiles, their spread (and on a log axis, ln(p90/p10),
    as Fig. gravity (a) draws it), maximum, relative spread sd/mean."""
    g = steady_g(ds)
    if not g.size:
        return dict.fromkeys(("mean", "p10", "p90", "spread", "log_spread", "max", "cv"), math.nan)
    p10, p90 = np.percentile(g, [10, 90])
    m = float(g.mean())
    return {"mean": m, "p10": float(p10), "p90": float(p90), "spread": float(p90 - p10),
            "log_spread": float(math.log(p90 / p10)) if p10 > 0 else math.nan, "max": float(g.max()),
            "cv": float(g.std() / m) if m > 0 else math.nan}


def compliance_flux(ds) -> float:
    """Steady outflow rate: (n - 1) / (t_last - t_first) of the n steady exits (NaN below 2)."""
    t = steady_exit_times(ds)
    return float((t.size - 1) / (t[-1] - t[0])) if t.size > 1 and t[-1] > t[0] else math.nan


def flowing_flux(exit_times, clog_time, unclog_time, t_start: float, t_end: float) -> float:
    """Exits in (t_start, t_end] per unit of flowing time (the clogged stretches, clog to unclog, removed)."""
    t = np.asarray(exit_times, float)
    n = ((t > t_start) & (t <= t_end)).sum()
    clogged = sum(max(0.0, min(b, t_end) - max(a, t_start)) for a, b in zip(clog_time, unclog_time))
    flowing = t_end - t_start - clogged
    return float(n / flowing) if flowing > 0 else math.nan


def fixed_flux(ds) -> float:
    """A fixed-g run's flux: exits after the transient per unit of flowing time, to the run's end."""
    t0 = transient_end(ds)
    t0 = 0.0 if not math.isfinite(t0) else t0
    return flowing_flux(ds.exit_time.values, ds.clog_time.values, ds.unclog_time.values, t0, float(ds.final_time))


def count_skewness(ds) -> float:
    """Skewness of the steady exits per window (windows holding 10 exits on average); NaN below 20 exits."""
    try:
        return windowed_counts(steady_exit_times(ds))[2]
    except ValueError:
        return math.nan


def exit_ratio(ds, rate: float) -> float:
    """Exits within SIMPIC_WINDOW_EXITS / r after the transient over those the rate predicts (the paper's
    Fig. simpic: 500 exits where 553 are expected); the window is the run's steady span if that is shorter."""
    t0 = transient_end(ds)
    if not math.isfinite(t0):
        return math.nan
    window = min(SIMPIC_WINDOW_EXITS / rate, float(ds.final_time) - t0)
    t = steady_exit_times(ds)
    return float(((t > t0) & (t <= t0 + window)).sum() / (rate * window)) if window > 0 else math.nan


def discharge_rates(ds, n: int, counts_left) -> np.ndarray:
    """A draining run of ``n`` droplets: droplets removed per unit time between successive ``counts_left``
    (droplets still in the hopper, from n down), by the removal times; NaN where a count was never reached."""
    t = np.sort(ds.removal_time.values[np.isfinite(ds.removal_time.values)])
    t_at = [0.0 if k == n else (t[n - k - 1] if n - k - 1 < t.size else math.nan) for k in counts_left]
    return np.array([(a - b) / (t1 - t0) for a, b, t0, t1 in zip(counts_left, counts_left[1:], t_at, t_at[1:])])


def quiet_time(ds) -> float:
    return float(run_config(ds)["clog"]["quiet_time"])


def clog_cycles(ds) -> float:
    """A compliance run's clog cycles: steady exit intervals longer than clog.quiet_time (0 if none; NaN if the
    run never left its transient)."""
    if not math.isfinite(transient_end(ds)):
        return math.nan
    return float((exit_intervals(ds) > quiet_time(ds)).sum())


def g_at_unclog(ds) -> np.ndarray:
    """g where each compliance clog (an interval longer than clog.quiet_time) breaks, interpolated at the exit
    that ends it; none for fixed g (its g does not change)."""
    if is_fixed(ds):
        return np.zeros(0)
    t = steady_exit_times(ds)
    if t.size < 2:
        return np.zeros(0)
    ends = t[1:][np.diff(t) > quiet_time(ds)]
    return np.interp(ends, ds[SAMPLE_TIME].values, ds.g.values)


def unclog_stats(ds) -> dict:
    """A compliance run's unclogging g (g_at_unclog): its mean over the run's clogs, and its relative spread
    sd/mean over them (NaN below 2 clogs); NaN mean without a clog."""
    g = g_at_unclog(ds)
    mean = float(g.mean()) if g.size else math.nan
    cv = float(g.std(ddof=1) / mean) if g.size >= 2 and mean > 0 else math.nan
    return {"mean": mean, "cv": cv}


def compliance_clog_counts(ds) -> tuple[int, int]:
    """(clog cycles, steady exits) of a compliance run: clogs per droplet as the chamber drives it (0, 0 if the
    run never left its transient)."""
    if not math.isfinite(transient_end(ds)):
        return 0, 0
    return int(clog_cycles(ds)), int(steady_exit_times(ds).size)


def clog_counts(ds) -> tuple[int, int]:
    """(clogs, droplets passed) of a run: every exit counts, those after the last clog too (censored)."""
    return int(ds.clog_exits.size) if "clog_exits" in ds else 0, int(ds.exit_time.size)


def avalanche_sizes(ds) -> tuple[np.ndarray, np.ndarray]:
    """(sizes, observed): droplets between clogs; the last stretch, from the last clog to the run's end, is
    censored (observed 0) unless the run ended on a clog.  Sizes of 0 (a clog right after an unclog) kept."""
    k, total = clog_counts(ds)
    sizes = ds.clog_exits.values.astype(np.int64)
    tail = total - int(sizes.sum())
    ended_on_clog = str(ds.attrs.get("stop_reason", "")) in ("clogs", "clogged", "stalled") and tail == 0
    if ended_on_clog:
        return sizes, np.ones(k, bool)
    return np.r_[sizes, tail], np.r_[np.ones(k, bool), False]


def mean_arch_size(ds) -> float:
    """Droplets in the arch that blocked the exit, averaged over a run's clogs (NaN without a clog)."""
    sizes = ds.arch_size.values if "arch_size" in ds else np.zeros(0)
    return float(np.mean(sizes)) if sizes.size else math.nan


def _per_droplet(k, t):
    """clogs / droplets, elementwise: 1 where clogs came before any droplet passed, NaN with neither."""
    k, t = np.asarray(k, float), np.asarray(t, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(t > 0, k / t, np.where(k > 0, 1.0, math.nan))


def p_clog_run(ds) -> float:
    """One run's P_clog: clogs / droplets passed (0 with no clog; 1 if it clogged before any droplet passed;
    NaN with neither)."""
    return float(_per_droplet(*clog_counts(ds)))


def p_clog_uncensored(ds) -> float:
    """The estimate used before: clogs / droplets before the last clog, 0 with no clog.  It drops the censored
    droplets after the last clog, so it is biased upward; kept only to show the difference."""
    n = ds.clog_exits.values
    return n.size / max(n.sum(), n.size) if n.size else 0.0


def run_alpha(ds) -> float:
    """One run's own alpha (fit of its exit intervals; NaN below MIN_RUN_ALPHA_INTERVALS): the claims' alpha is
    the mean of these over runs (Student t); the figures draw the pooled fit."""
    return run_alpha_fit(ds)[0]


# fixed x_min a reader could choose instead of KS: these percentiles of a run's intervals; the fit systematic
# of the alpha claims is the largest move of alpha between them and KS
ALPHA_CUTS = (50.0, 70.0, 90.0)


def run_alpha_cuts(ds) -> list[float]:
    """One run's alpha with x_min fixed at each ALPHA_CUTS percentile of its own intervals (NaN below
    MIN_RUN_ALPHA_INTERVALS intervals)."""
    iv = exit_intervals(ds)
    if iv.size < MIN_RUN_ALPHA_INTERVALS:
        return [math.nan] * len(ALPHA_CUTS)
    return [float(fit_power_law(iv, xmin=float(np.percentile(iv, q)))["alpha"]) for q in ALPHA_CUTS]


def run_alpha_fit(ds) -> tuple[float, float]:
    """One run's own alpha and its fit's standard error, (alpha - 1)/sqrt(n_tail) (the error bar of a one-run
    fit, as the paper's Fig. alpha draws them); NaN below MIN_RUN_ALPHA_INTERVALS intervals."""
    iv = exit_intervals(ds)
    if iv.size < MIN_RUN_ALPHA_INTERVALS:
        return math.nan, math.nan
    fit = fit_power_law(iv)
    return float(fit["alpha"]), float(fit["alpha_err"])


# ---- over the runs of one point ------------------------------------------------------------------
def _ratio_se(k: np.ndarray, t: np.ndarray, est: float) -> float:
    """The standard error of sum k / sum t from the runs (the ratio estimator's linearisation); NaN below
    MIN_RUNS_SE runs or with no event (no spread to measure: the exact bound says how small)."""
    n = k.size
    if n < ensemble.MIN_RUNS_SE or not math.isfinite(est) or k.sum() <= 0:
        return math.nan
    return float(math.sqrt(((k - est * t) ** 2).sum() / (n * (n - 1))) / t.mean())


def pooled_rate(counts) -> ensemble.PoissonRate:
    """Events per trial over runs, ``counts`` an (events, trials) pair per run, judged by the exact Poisson test
    and by Student t from the runs together (ensemble.PoissonRate; the t only with an event seen): exact for
    Poisson counts, events that come one at a time.  Counts that come in bursts (over-dispersed) make it miss
    too often, the t beside it reducing the excess but not removing it (the calibration study's ``poisson``
    rows); with no event seen it is safe against them too (docs/reproduction.md)."""
    c = np.asarray(counts, float).reshape(-1, 2)
    c = c[np.isfinite(c).all(axis=1) & (c[:, 1] > 0)]
    k, t = c[:, 0], c[:, 1]
    total = float(t.sum())
    est = float(k.sum() / total) if total > 0 else math.nan
    se = _ratio_se(k, t, est)
    runs = ensemble.StudentT(est, se, float(k.size - 1)) if math.isfinite(se) and se > 0 else None
    return ensemble.PoissonRate(int(k.sum()), int(total), runs, int(k.size))


def p_clog(counts, replicates: int = ensemble.RUN_REPLICATES, rng=None) -> ensemble.Ensemble:
    """P_clog over runs, ``counts`` a (clogs, droplets) pair per run: sum of clogs over sum of droplets (the
    censored maximum-likelihood estimate of one P for every run), its standard error from the runs (the
    ratio estimator's linearisation, sqrt(sum (k_i - P T_i)^2 / (n (n - 1))) / mean T, t at n - 1), each
    run's own k/T, and bootstrap replicates of the ratio over resampled runs."""
    c = np.asarray(counts, float).reshape(-1, 2)
    c = c[np.isfinite(c).all(axis=1)]
    k, t = c[:, 0], c[:, 1]
    n = k.size
    est = float(k.sum() / t.sum()) if n and t.sum() > 0 else math.nan
    per_run = _per_droplet(k, t)
    se = _ratio_se(k, t, est)
    if n >= ensemble.MIN_RUNS_BOOTSTRAP:
        idx = ensemble.resample_indices(n, replicates, ensemble.default_rng(rng))
        with np.errstate(divide="ignore", invalid="ignore"):
            reps = k[idx].sum(axis=1) / t[idx].sum(axis=1)
    else:
        reps = np.full(replicates, math.nan)
    return ensemble.Ensemble(est, per_run, reps, n, se, float(n - 1) if n >= ensemble.MIN_RUNS_SE else math.nan)


def poisson_interval(clogs: int, droplets: int, confidence: float = ensemble.CONFIDENCE) -> tuple[float, float]:
    """The exact (Garwood) interval of a rate per droplet from ``clogs`` events in ``droplets`` trials: chi^2
    quantiles.  With no clog the lower end is 0 and the upper the one-sided bound -ln(1 - confidence)/T (3/T
    at 95%, the rule of three)."""
    if droplets <= 0:
        return math.nan, math.nan
    a = 1.0 - confidence
    if clogs == 0:
        return 0.0, -math.log(a) / droplets
    return ensemble.dist_interval(ensemble.PoissonRate(clogs, droplets), confidence)


def p_clog_exact(counts, confidence: float = ensemble.CONFIDENCE) -> tuple[float, float]:
    """``poisson_interval`` of every run's clogs and droplets pooled (assumes one P for every droplet of every
    run; the interval over runs, ``p_clog``, does not)."""
    c = np.asarray(counts, float).reshape(-1, 2)
    c = c[np.isfinite(c).all(axis=1)]
    return poisson_interval(int(c[:, 0].sum()), int(c[:, 1].sum()), confidence)


def mean_avalanche(counts, replicates: int = ensemble.RUN_REPLICATES, rng=None) -> ensemble.Ensemble:
    """<s>, droplets between clogs, over runs: droplets / clogs summed (the censored maximum-likelihood mean of
    a geometric size, 1/P_clog); infinite where no clog was seen (its lower bound is then the droplets).  Its
    standard error by the delta method from P_clog's, t at n - 1."""
    return mean_avalanche_of(p_clog(counts, replicates, rng))


def mean_avalanche_of(pc: ensemble.Ensemble) -> ensemble.Ensemble:
    """``mean_avalanche`` from the P_clog Ensemble of the same runs (its replicates the same resamples)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        est = 1.0 / pc.estimate if pc.estimate > 0 else (math.inf if pc.estimate == 0 else math.nan)
        reps = np.where(pc.replicates > 0, 1.0 / pc.replicates, np.where(pc.replicates == 0, math.inf, math.nan))
        per = np.where(pc.per_run > 0, 1.0 / pc.per_run, np.where(pc.per_run == 0, math.inf, math.nan))
    se = pc.se / pc.estimate**2 if pc.estimate > 0 else math.nan
    return ensemble.Ensemble(float(est), per, reps, pc.n, float(se), pc.t_dof)


def avalanche_survival(runs_sizes, sizes=None):
    """Kaplan-Meier survival P(S >= s) of avalanche sizes pooled over runs, ``runs_sizes`` a (sizes, observed)
    pair per run (``avalanche_sizes``): scipy.stats.ecdf of right-censored data.  Sizes are whole droplets from
    0 (a clog right after an unclog, before any droplet passed).  Returns (s, P(S >= s)) at ``sizes`` (default:
    every distinct size, observed or censored), or None if no avalanche completed."""
    every = np.concatenate([np.asarray(s, float) for s, _ in runs_sizes]) if runs_sizes else np.zeros(0)
    seen = np.concatenate([np.asarray(o, bool) for _, o in runs_sizes]) if runs_sizes else np.zeros(0, bool)
    if not seen.any():
        return None
    sf = stats.ecdf(stats.CensoredData(uncensored=every[seen], right=every[~seen])).sf
    s = np.unique(every) if sizes is None else np.asarray(sizes, float)
    # ecdf's sf is P(S > x); for whole sizes P(S >= s) = P(S > s - 1)
    return s, sf.evaluate(s - 1.0)


def avalanche_tail_form(runs_sizes, s_min: int = 1) -> dict:
    """The form of the avalanche sizes' tail (sizes >= ``s_min``) pooled over runs, ``runs_sizes`` a (sizes,
    observed) pair per run (``avalanche_sizes``): exponential, power law or stretched exponential by likelihood
    with the censored stretches counted (analysis.size_tails.tail_form)."""
    from .size_tails import tail_form

    sizes = np.concatenate([np.asarray(s) for s, _ in runs_sizes]) if runs_sizes else np.zeros(0)
    seen = np.concatenate([np.asarray(o, bool) for _, o in runs_sizes]) if runs_sizes else np.zeros(0, bool)
    return tail_form(sizes, seen, s_min)


def percentiles_pooled(samples, q=(10, 90)) -> np.ndarray:
    """Percentiles of every run's samples pooled (NaN if none): the g percentiles of the gravity figure."""
    x = np.concatenate([np.asarray(s, float) for s in samples]) if len(samples) else np.zeros(0)
    return np.percentile(x, q) if x.size else np.full(len(q), math.nan)


def pooled_percentile(samples, q: float, replicates: int = STUDY_REPLICATES, rng=None) -> ensemble.Ensemble:
    """One percentile of every run's samples pooled, each run's own, and bootstrap replicates over runs."""
    runs = [np.asarray(s, float) for s in samples]
    est = float(percentiles_pooled(runs, (q,))[0])
    per = np.array([np.percentile(r, q) if r.size else math.nan for r in runs], float)
    reps = ensemble.bootstrap_runs(runs, lambda rs: float(percentiles_pooled(rs, (q,))[0]), replicates,
                                   ensemble.default_rng(rng))
    return ensemble.Ensemble(est, per, reps, len(runs), ensemble.replicate_sd(reps))


# ---- one estimate per point, for the studies: the same estimators the figures publish ---------------
PER_RUN = {  # kind of run -> the per-run number a study reads, by name
    "fixed": {"flux": fixed_flux, "p_clog": p_clog_run},
    "compliance": {"mean_g": lambda ds: g_stats(ds)["mean"], "flux": compliance_flux, "alpha": run_alpha,
                   "g_p10": lambda ds: g_stats(ds)["p10"], "g_p90": lambda ds: g_stats(ds)["p90"],
                   "g_max": lambda ds: g_stats(ds)["max"], "n_cycles": clog_cycles},
}


def run_value(ds, name: str) -> float:
    """One per-run number of one run (``PER_RUN``)."""
    return PER_RUN["fixed" if is_fixed(ds) else "compliance"][name](ds)


def run_values(ds) -> dict:
    """Every per-run number a study reads from one run (the per-run parts of ``point_estimate``)."""
    return {name: run_value(ds, name) for name in kind_observables(ds)}


def kind_observables(ds) -> tuple[str, ...]:
    """The names ``run_values`` gives for a run of this kind."""
    return tuple(PER_RUN["fixed" if is_fixed(ds) else "compliance"])


def run_samples(ds) -> dict:
    """Samples for two-sample tests: the exit intervals, and g where compliance clogs break."""
    return {"intervals": exit_intervals(ds), "g_break": g_at_unclog(ds)}


POOLED = {"alpha", "g_p10", "g_p90"}  # estimated from every run's samples pooled (bootstrap over runs)


def point_estimate(name: str, runs, rng=None, replicates: int = STUDY_REPLICATES) -> ensemble.Ensemble:
    """The estimate of observable ``name`` over the runs (Datasets) of one point, as the figures publish it:
    alpha pooled (the exponent of every run's intervals in one fit), the g percentiles pooled, P_clog the
    censored ratio; every other one the mean over runs."""
    rng = ensemble.default_rng(rng)
    if name == "alpha":
        return ensemble.pooled_alpha([exit_intervals(ds) for ds in runs], replicates, rng)[1]
    if name in ("g_p10", "g_p90"):
        return pooled_percentile([steady_g(ds) for ds in runs], float(name[3:]), replicates, rng)
    if name == "p_clog":
        return p_clog([clog_counts(ds) for ds in runs], replicates, rng)
    if name == "arch_size":  # the clogging figure's: the mean over runs of each run's mean arch
        return ensemble.mean_over_runs([mean_arch_size(ds) for ds in runs], replicates, rng)
    return ensemble.mean_over_runs([run_value(ds, name) for ds in runs], replicates, rng)


# ---- the catalogue -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Observable:
    """One published observable: what it is, where it is read, its units, its undefined rule, how runs combine."""

    name: str
    function: str
    runs: str
    units: str
    definition: str
    undefined: str
    over_runs: str
    used_in: str


_MEAN = "mean over runs (one number per run; runs are independent, samples within one are not): Student t"
_POOLED = ("pooled: one fit of every run's intervals (one run's tail is too short), bootstrap over whole runs; "
           "each run's own fit kept as the spread over seeds")
CATALOGUE = (
    Observable("exit intervals Δt", "exit_intervals", "both", "time (b_droplet ⟨R⟩ / F0); r Δt in figures",
               "compliance: between successive steady exits, clogs included (the avalanches); fixed g: flowing "
               "only, an interval spanning a clog left out", "none if fewer than 2 steady exits",
               "pooled into fits", "simpdf, alpha, simpic, intervalhist; claims 1, 3, 7, 8, 9; every study"),
    Observable("α", "point_estimate('alpha') / ensemble.pooled_alpha", "both", "1",
               "power-law exponent of P(Δt) above x_min, x_min by the KS scan", "NaN if no tail can be fitted",
               _POOLED, "simpdf, alpha, simpic; claims 1a, 3, 7, 8; scenes, accuracy, compare, lowrate studies"),
    Observable("broad likelihood ratio", "ensemble.pooled_broad_lr", "both", "1 (per interval)",
               "log-likelihood ratio per interval, power law over exponential, above the body quantile",
               "NaN below 2 positive intervals", _POOLED, "simpdf, gravity; claims 3c, 9"),
    Observable("⟨g⟩", "g_stats()['mean']", "compliance", "F0 / R²",
               "time average of the g samples after the transient",
               "NaN if the transient never ends (never over the whole run)", _MEAN,
               "gravity; claim 4; scenes, accuracy, compare studies"),
    Observable("g percentiles p10, p90", "percentiles_pooled / pooled_percentile", "compliance", "F0 / R²",
               "10th and 90th percentiles of every run's steady g samples pooled", "NaN without steady samples",
               "pooled (the figure's bars describe the distribution of g, not one run's)", "gravity; scenes study"),
    Observable("g spread", "g_stats()['spread']", "compliance", "F0 / R²", "p90 − p10 of one run's steady g",
               "NaN without steady samples", _MEAN, "claim 13"),
    Observable("alpha at fixed cuts, one run", "run_alpha_cuts", "compliance", "1",
               "one run's alpha with x_min at the 50th, 70th and 90th percentile of its intervals",
               f"NaN below {MIN_RUN_ALPHA_INTERVALS} intervals", _MEAN, "claims 1a, 3a, 3b (their fit systematic)"),
    Observable("alpha fit error, one run", "run_alpha_fit()[1]", "compliance", "1",
               "(alpha - 1)/sqrt(n_tail) of one run's own fit", f"NaN below {MIN_RUN_ALPHA_INTERVALS} intervals",
               _MEAN, "claim 7b"),
    Observable("g log spread", "g_stats()['log_spread']", "compliance", "1", "ln(p90 / p10) of one run's steady g "
               "(the height of Fig. gravity (a)'s bars on its log axis)", "NaN without steady samples or at p10 = 0",
               _MEAN, "claim 5"),
    Observable("g_max, sd(g)/⟨g⟩", "g_stats()['max'], ['cv']", "compliance", "F0 / R², 1",
               "largest steady g; relative spread of steady g", "NaN without steady samples; cv NaN at ⟨g⟩ = 0",
               _MEAN, "gravtime; claim 2; scenes study"),
    Observable("clog cycles", "clog_cycles", "compliance", "1 (per run)",
               "steady exit intervals longer than clog.quiet_time", "0 if none; NaN if the transient never ends",
               _MEAN, "scenes study (gravtime)"),
    Observable("compliance flux", "compliance_flux", "compliance", "droplets per b_droplet ⟨R⟩ / F0",
               "(n − 1)/(t_last − t_first) of the n steady exits", "NaN below 2 steady exits", _MEAN,
               "gravity; scenes, accuracy, compare studies"),
    Observable("fixed-g flux", "fixed_flux", "fixed", "droplets per b_droplet ⟨R⟩ / F0",
               "exits after the transient per unit of flowing time (clog to unclog removed)",
               "NaN with no flowing time", _MEAN, "gravity; claims 4, 9a; scenes, accuracy, compare studies"),
    Observable("P_clog", "p_clog / p_clog_run", "fixed", "1 (per droplet)",
               "clogs / droplets passed, those after the last clog included (censored maximum likelihood)",
               "0 when no clog is seen, with its exact upper bound −ln(0.05)/T; a run's own: 1 if it clogged "
               "before any droplet passed, NaN with neither",
               "ratio of sums over runs (one P, runs weighted by droplets); standard error from the runs "
               "(linearised ratio), t at n − 1; exact Poisson interval of the pooled droplets beside it (a "
               "stronger assumption)", "gravity; claims 6a, 6b; scenes, accuracy, compare studies"),
    Observable("⟨s⟩ (mean avalanche size)", "mean_avalanche", "fixed", "droplets",
               "droplets passed / clogs, 1/P_clog", "∞ when no clog is seen (lower bound: the droplets)",
               "ratio of sums over runs, standard error by the delta method from P_clog's", "gravity"),
    Observable("avalanche survival P(S ≥ s)", "avalanche_sizes, avalanche_survival", "fixed", "1",
               "Kaplan–Meier over every run's avalanches, the stretch after the last clog right-censored "
               "(scipy.stats.ecdf)", "None if no avalanche completed", "pooled over runs", "gravity"),
    Observable("arch size", "mean_arch_size", "fixed", "1 (droplets)",
               "droplets in the arch that blocked the exit (hopperflow.arches), averaged over a run's clogs",
               "NaN without a clog", _MEAN, "clogarch; claim B3"),
    Observable("avalanche tail form", "avalanche_tail_form", "fixed", "1",
               "exponential, power law or stretched exponential on the sizes ≥ s_min (default 1), each a survival "
               "function discretised to whole droplets, censored stretches counted; exponential against each "
               "alternative by likelihood ratio (Vuong; Wilks for the nested stretched exponential), 5% each",
               "undecided below 10 completed avalanches in the tail", "pooled over runs",
               "the clogging summary (clogsurvival's legend); no claim yet"),
    Observable("exit-count skewness", "count_skewness", "compliance", "1",
               "skewness of steady exits per window holding 10 on average", "NaN below 20 steady exits",
               _MEAN, "gravity, ava; claim 10"),
    Observable("exit ratio", "exit_ratio", "compliance", "1",
               "steady exits in 553/r after the transient over r times that window (cut to the run)",
               "NaN if the transient never ends", _MEAN, "simpic, alpha; claim 1b"),
    Observable("g at unclog", "g_at_unclog", "compliance", "F0 / R²",
               "g where a compliance clog breaks (interpolated at the exit that ends it)", "none without clogs",
               "pooled samples, compared by permuting whole runs", "accuracy, compare studies"),
    Observable("unclogging g, mean and spread", "unclog_stats", "compliance", "F0 / R², 1",
               "mean of a run's g_at_unclog over its clogs; sd/mean over them", "NaN without a clog; the spread "
               "NaN below 2", _MEAN, "gravity; claims 14, 14b"),
    Observable("compliance clogs per droplet", "compliance_clog_counts", "compliance", "1 (per droplet)",
               "clog cycles over steady exits", "0 of 0 if the transient never ends",
               "pooled over runs, exact Poisson interval", "gravity; claim 15"),
)


def catalogue_markdown() -> str:
    """The catalogue as the Markdown table of docs/generated/observables.md."""
    lines = ["# Observables: one definition each", "",
             "Generated by `hopperflow observables` from `hopperflow.analysis.observables.CATALOGUE`; regenerate "
             "it rather than editing it. Every figure, claim and study reads these functions "
             "(tests/test_observables.py checks that no other module computes one from a run's variables).", "",
             "| observable | function | runs | units | definition | undefined | over runs | used in |",
             "|---|---|---|---|---|---|---|---|"]
    for o in CATALOGUE:
        cells = [o.name, f"`{o.function}`", o.runs, o.units, o.definition, o.undefined, o.over_runs, o.used_in]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"
