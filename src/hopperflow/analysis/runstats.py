"""Per-run observables of a hopperflow run file (a Dataset as ``runfile.open_run`` gives it).

One number (or sample) per run, for the ensemble estimator (``ensemble``)
to combine over runs: the steady exits and their intervals, the steady
g(t) and its statistics, the flux, the windowed-count skewness, P_clog and
the exit deficit of the paper's Fig. simpic.  Steady means after the run's
transient (``transient_end_time``, the ``steady`` flag of each exit).
"""

from __future__ import annotations

import numpy as np

from ..runfile import SAMPLE_TIME
from .clogging import flowing_flux
from .intervals import intervals, windowed_counts

SIMPIC_WINDOW_EXITS = 553  # the paper's Fig. simpic: 5.53e5 time units at r = 1e-3, 553 exits expected


def steady_exit_times(ds) -> np.ndarray:
    return ds.exit_time.values[ds.steady.values == 1]


def steady_intervals(ds) -> np.ndarray:
    return intervals(steady_exit_times(ds))


def steady_g(ds) -> np.ndarray:
    """The g samples after the transient (none if the run never left it)."""
    t0 = ds.attrs.get("transient_end_time", np.nan)
    if not np.isfinite(t0):
        return np.zeros(0)
    return ds.g.values[ds[SAMPLE_TIME].values > t0]


def g_stats(ds) -> dict:
    """Steady-state statistics of one run's g(t): mean, 10th/90th percentiles, maximum, relative spread."""
    g = steady_g(ds)
    if not g.size:
        return dict.fromkeys(("mean", "p10", "p90", "max", "cv"), np.nan)
    p10, p90 = np.percentile(g, [10, 90])
    m = g.mean()
    return {"mean": m, "p10": p10, "p90": p90, "max": g.max(), "cv": g.std() / m if m > 0 else np.nan}


def compliance_stats(ds) -> dict:
    """One compliance run's numbers for the gravity figure and its claims."""
    t = steady_exit_times(ds)
    try:
        skew = windowed_counts(t)[2]
    except ValueError:
        skew = np.nan
    flux = (t.size - 1) / (t[-1] - t[0]) if t.size > 1 and t[-1] > t[0] else np.nan
    return {**g_stats(ds), "flux": flux, "skew": skew}


def fixed_stats(ds) -> dict:
    """One fixed-g run's flux over flowing time and its P_clog = clogs / droplets out between clogs (0: none)."""
    t0 = ds.attrs.get("transient_end_time", 0.0)
    t0 = 0.0 if not np.isfinite(t0) else t0
    flux = flowing_flux(ds.exit_time.values, ds.clog_time.values, ds.unclog_time.values, t0, float(ds.final_time))
    n = ds.clog_exits.values
    return {"flux": flux, "p_clog": n.size / max(n.sum(), n.size) if n.size else 0.0}


def exit_ratio(ds, rate: float) -> float:
    """Exits within SIMPIC_WINDOW_EXITS / r after the transient over those the rate predicts (the paper's
    Fig. simpic: 500 exits where 553 are expected); the window is the run's steady span if that is shorter."""
    t0 = ds.attrs.get("transient_end_time", np.nan)
    if not np.isfinite(t0):
        return np.nan
    window = min(SIMPIC_WINDOW_EXITS / rate, float(ds.final_time) - t0)
    t = steady_exit_times(ds)
    return float(((t > t0) & (t <= t0 + window)).sum() / (rate * window)) if window > 0 else np.nan
