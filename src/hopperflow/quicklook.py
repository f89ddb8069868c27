"""One run at a glance (``hopperflow show RUN.nc``): the run reduced to what one page draws (figures/show.py).

Every number comes from analysis.observables, as the figures' summaries read them: g(t) (compliance) or the
exit rate over time (fixed g) with the transient's end and the clogs; the exits against time; P(Delta t) of the
run's exit intervals with the power-law tail and the exponential fitted by maximum likelihood; one snapshot of
the droplets (the last unless another is chosen).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from . import analysis
from .analysis import observables as obs
from .errors import DataError
from .output import cf_dataset
from .summaries import RATE, G, L, T, geometry_attrs, load_run, summary_attrs, var

EXITS_PER_WINDOW = 10  # fixed g: the exit rate over time in windows holding this many exits on average
MIN_WINDOWS, MAX_WINDOWS = 5, 100


def _exit_rate(t: np.ndarray, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Exits per unit time in equal windows of (0, t_end] holding EXITS_PER_WINDOW on average (between
    MIN_WINDOWS and MAX_WINDOWS of them): (window centres, rates)."""
    edges = np.linspace(0.0, t_end, min(MAX_WINDOWS, max(MIN_WINDOWS, t.size // EXITS_PER_WINDOW)) + 1)
    counts, _ = np.histogram(t, edges)
    return 0.5 * (edges[1:] + edges[:-1]), counts / np.diff(edges)


def summarize_run(path, snapshot: int = -1) -> xr.Dataset:
    """The quick-look summary of one run file; ``snapshot`` indexes the run's snapshots (-1: the last)."""
    ds, p = load_run(path)
    n_snap = ds.sizes.get("snapshot", 0)
    if n_snap and not -n_snap <= snapshot < n_snap:
        raise DataError(f"{path}: snapshot {snapshot} does not exist (the run has {n_snap}: 0 to {n_snap - 1}, "
                        "or -1 for the last)")
    fixed = obs.is_fixed(ds)
    t_end = float(ds.final_time)
    t_s, g = obs.g_trace(ds)
    exits = obs.exit_times(ds)
    iv = obs.exit_intervals(ds)
    fit = analysis.fit_power_law(iv)
    lam = analysis.fit_exponential(iv)["rate"]
    centres, dens, _ = analysis.log_binned_pdf(iv)
    c0, c1 = obs.clog_stretches(ds)
    data = {
        "g": var("sample_time", g, "1", "driving force per R^2, g", G),
        "exit_time": var("exit", exits, "1", "exit time, transient included", T),
        "pdf_x": var("bin", centres, "1", "exit interval Delta t (log-bin centre)", T),
        "pdf": var("bin", dens, "1", "probability density of Delta t"),
        "clog_start": var("clog", np.asarray(c0, float), "1", "last exit before each clog", T),
        "clog_end": var("clog", np.asarray(c1, float), "1", "detection and arch reset of each clog", T),
    }
    if fixed:
        wc, rate = _exit_rate(exits, t_end)
        data["window_time"] = var("window", wc, "1", "centre of the window", T)
        data["exit_rate"] = var("window", rate, "1", "exits per unit time in the window", RATE)
    snap = {}
    if n_snap:
        ids = ds.snapshot_droplet_id.values[snapshot]
        keep = ids >= 0
        data.update({k: var("droplet", ds[f"snapshot_{k}"].values[snapshot][keep], "1", f"snapshot: droplet {k}", L)
                     for k in ("x", "y", "radius")})
        snap = {"snapshot_time": float(ds.snapshot_time.values[snapshot])}
    g_mean = obs.g_stats(ds)["mean"]
    attrs = {**summary_attrs("run", [path]), **geometry_attrs(p), **snap, "driving_mode": p.driving.mode,
             "rate": p.driving.rate if not fixed else math.nan, "stiffness": p.driving.stiffness,
             "fixed_g": p.driving.g if fixed else math.nan, "seed": p.run.seed, "final_time": t_end,
             "transient_end_time": obs.transient_end(ds), "stop_reason": str(ds.attrs.get("stop_reason", "")),
             "flux": obs.fixed_flux(ds) if fixed else obs.compliance_flux(ds),
             "mean_g": math.nan if fixed else g_mean, "p_clog": obs.p_clog_run(ds) if fixed else math.nan,
             "n_clogs": obs.clog_counts(ds)[0], "n_exits": int(exits.size), "n_intervals": int(iv.size),
             "alpha": fit["alpha"], "alpha_err": fit["alpha_err"], "xmin": fit["xmin"], "n_tail": fit["n_tail"],
             "exp_rate": lam}
    coords = {"sample_time": ("sample_time", t_s, {"units": "1", "long_name": f"sample time ({T})"})}
    return cf_dataset(xr.Dataset(data, coords=coords, attrs=attrs))
