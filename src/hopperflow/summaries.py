"""Reduce simulation runs to the numbers one figure shows (one NetCDF per figure).

Each ``summarize_<figure>`` takes run (or packing) files, reads their
parameters from the files themselves, and returns an xarray Dataset.  The
figure scripts read only these summaries, so restyling a figure never
touches a simulation, and every fitted value lives here, not in plotting
code.  Intervals are taken from steady-state exits only (after the run's
transient), pooled over seeds unless stated.

Every quantity over several runs (seeds) of a point comes from the one
ensemble estimator, analysis.ensemble: alpha from one fit of the pooled
intervals with a bootstrap over whole runs, <g>, flux and P_clog as means
over runs with their standard error.  Each is stored with its per-seed
values (dimension ``run``), standard error, 95% interval and number of runs
(and, for pooled fits, the bootstrap replicates, dimension ``replicate``),
which the claims ledger (analysis.claims) reads.

Each summary carries CF-1.8 metadata as the run files do (output.py): the
title "hopperflow figure summary", ``Conventions``, ``history`` and
``references``; the model's dimensionless quantities have units "1" and
their scale in ``long_name``; counts are int32; coordinates have no
``_FillValue``.  Run files are read with runfile.open_run, which also reads
those written before the samples' coordinate was renamed ``sample_time``.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
import xarray as xr

from . import analysis
from .analysis import ensemble
from .analysis import observables as obs
from .analysis.observables import SIMPIC_WINDOW_EXITS, exit_intervals
from .hopper import Hopper
from .output import G_SCALE, L_SCALE, T_SCALE, cf_dataset, int32
from .params import load_params
from .provenance import file_attrs, provenance
from .runfile import open_run, run_config

TITLE = "hopperflow figure summary"
T, L, G = T_SCALE, L_SCALE, G_SCALE  # scales of dimensionless model quantities (units "1")
RATE = "droplets per unit of b_droplet <R> / F0"
RATE_COORD = {"units": "1", "long_name": f"flux rate r ({RATE})"}
WIDTH_COORD = {"units": "1", "long_name": "exit width w/d (units of the mean droplet diameter d)"}
STIFFNESS_COORD = {"units": "1", "long_name": "stiffness s (per simulation length unit squared)"}
G_COORD = {"units": "1", "long_name": f"fixed driving g ({G})"}
RUN_DIM = "run"  # the runs (seeds) of one parameter point, padded with NaN where a point has fewer
REPLICATE_DIM = "replicate"  # the bootstrap resamples of whole runs (analysis.ensemble)
LR_BROAD = "log-likelihood ratio per interval, power law over exponential, broad sample (> 0: power law)"


def load_run(path):
    ds = open_run(path)
    return ds, load_params(run_config(ds))


def geometry_attrs(p) -> dict:
    h = Hopper.from_params(p)
    return {"half_exit": h.half_exit, "half_channel": h.half_channel, "theta_rad": h.theta, "x_meet": h.x_meet,
            "exit_width_d": p.hopper.exit_width, "channel_width_d": p.hopper.channel_width,
            "angle_deg": p.hopper.angle_deg, "radius_mean": p.droplets.radius_mean,
            # the outlet (figures draw its walls and where droplets are removed)
            "outlet_end": h.outlet_end, "outlet_walls": int(h.outlet_walls)}


def summary_attrs(figure: str, sources) -> dict:
    return {**file_attrs(TITLE), "figure": figure, "sources": "\n".join(str(s) for s in sources), **provenance()}


def var(dims, data, units, long_name, scale=None):
    return (dims, data, {"units": units, "long_name": f"{long_name} ({scale})" if scale else long_name})


def count_var(dims, data, name, long_name):
    """A count or index: int32 when every value is an integer, float when NaN marks a missing one."""
    a = np.asarray(data)
    return var(dims, int32(a, name) if a.dtype.kind in "iu" else a, "1", long_name)


def pad_rows(rows, fill=np.nan):
    width = max((len(r) for r in rows), default=0)
    out = np.full((len(rows), width), fill, float)
    for k, r in enumerate(rows):
        out[k, : len(r)] = r
    return out


# ---- schematics ------------------------------------------------------------
def summarize_chamber(packing_path) -> xr.Dataset:
    ds = xr.load_dataset(packing_path, engine="netcdf4")
    p = load_params(run_config(ds))
    out = cf_dataset(xr.Dataset(
        {"x": var("droplet", ds.x.values, "1", "droplet centre, flow direction", L),
         "y": var("droplet", ds.y.values, "1", "droplet centre, transverse", L),
         "radius": var("droplet", ds.radius.values, "1", "droplet radius", L)},
        attrs={**summary_attrs("chamber", [packing_path]), **geometry_attrs(p), "n_droplets": int(ds.sizes["droplet"])},
    ))
    return out


def _one(x) -> np.ndarray:
    """A grid of one point (0-d object array) holding ``x``."""
    a = np.empty((), object)
    a[()] = x
    return a


def summarize_simpic(run_paths) -> xr.Dataset:
    """The snapshot at the end of the transient of the first seed's run, each droplet with the time it later
    exits; over every seed's run, alpha of their pooled intervals and the exits in the paper's window
    (claim 1 of the ledger)."""
    runs = sorted((load_run(f) + (f,) for f in run_paths), key=lambda x: x[1].run.seed)
    ds, p, run_path = runs[0]
    if ds.sizes["snapshot"] == 0:
        raise ValueError(f"{run_path}: no snapshot (the run never left its transient)")
    ids = ds.snapshot_droplet_id.values[0]
    keep = ids >= 0
    t_exit = obs.exit_time_of(ds, ids[keep])
    fit = analysis.fit_power_law(exit_intervals(ds) * p.driving.rate)
    _, alpha = ensemble.pooled_alpha([exit_intervals(r[0]) * r[1].driving.rate for r in runs],
                                     rng=_rng("simpic", "pooled_alpha"))
    ratio = ensemble.mean_over_runs([obs.exit_ratio(r[0], r[1].driving.rate) for r in runs],
                                    rng=_rng("simpic", "exit_ratio"))
    return cf_dataset(xr.Dataset(
        {**_ensemble_vars("pooled_alpha", (), _one(alpha), len(runs), "power-law exponent of P(Delta t)",
                          replicates=True, estimate="power-law exponent of every seed's intervals pooled"),
         **_alpha_cut_vars("pooled_alpha", (), [({}, [r[0] for r in runs])], "simpic", len(runs)),
         **_ensemble_vars("exit_ratio", (), _one(ratio), len(runs),
                          f"exits in {SIMPIC_WINDOW_EXITS}/r after the transient over r times that window",
                          estimate="that ratio, the mean over runs"),
         **_seed_var("seed", (), _one(runs), len(runs)),
         "x": var("droplet", ds.snapshot_x.values[0][keep], "1", "droplet centre, flow direction", L),
         "y": var("droplet", ds.snapshot_y.values[0][keep], "1", "droplet centre, transverse", L),
         "radius": var("droplet", ds.snapshot_radius.values[0][keep], "1", "droplet radius", L),
         "exit_time": var("droplet", t_exit - float(ds.snapshot_time.values[0]), "1",
                         "time after the snapshot at which the droplet exits (NaN: not within the run)", T)},
        attrs={**summary_attrs("simpic", [r[2] for r in runs]), **geometry_attrs(p), "rate": p.driving.rate,
               "stiffness": p.driving.stiffness, "snapshot_time": float(ds.snapshot_time.values[0]),
               "alpha": fit["alpha"], "alpha_err": fit["alpha_err"], "n_tail": fit["n_tail"]},
    ))


def summarize_intervala(run_path) -> xr.Dataset:
    """Two snapshots, each the last before one of two successive exits."""
    ds, p = load_run(run_path)
    st = ds.snapshot_time.values
    et, eid = obs.steady_exits(ds)
    if st.size < 2:
        raise ValueError(f"{run_path}: needs at least two snapshots")
    choice = None
    for k in range(et.size - 1):
        a = np.nonzero(st < et[k])[0]
        b = np.nonzero((st < et[k + 1]) & (st >= et[k]))[0]
        if a.size and b.size and et[k] < st[-1]:
            choice = (k, a[-1], b[-1])
            break
    if choice is None:
        raise ValueError(f"{run_path}: no two successive exits inside the snapshot window")
    k, sa, sb = choice
    rows = {}
    for name, s in (("first", sa), ("second", sb)):
        ids = ds.snapshot_droplet_id.values[s]
        keep = ids >= 0
        rows[name] = (ds.snapshot_x.values[s][keep], ds.snapshot_y.values[s][keep],
                      ds.snapshot_radius.values[s][keep], ids[keep])
    data = {}
    for name, (x, y, r, ids) in rows.items():
        data[f"{name}_x"] = var(f"{name}_droplet", x, "1", f"droplet centre x, {name} snapshot", L)
        data[f"{name}_y"] = var(f"{name}_droplet", y, "1", f"droplet centre y, {name} snapshot", L)
        data[f"{name}_radius"] = var(f"{name}_droplet", r, "1", f"droplet radius, {name} snapshot", L)
        data[f"{name}_id"] = count_var(f"{name}_droplet", ids, f"{name}_id", f"droplet identifier, {name} snapshot")
    return cf_dataset(xr.Dataset(data, attrs={
        **summary_attrs("intervala", [run_path]), **geometry_attrs(p),
        "first_snapshot_time": float(st[sa]), "second_snapshot_time": float(st[sb]),
        "first_exit_time": float(et[k]), "second_exit_time": float(et[k + 1]),
        "first_exit_id": int(eid[k]), "second_exit_id": int(eid[k + 1]), "delta_t": float(et[k + 1] - et[k]),
        "rate": p.driving.rate, "stiffness": p.driving.stiffness}))


# ---- compliance sweeps -----------------------------------------------------
def _group(paths, key):
    """Load runs and group them by key(params) -> list of (dataset, params, path)."""
    groups = defaultdict(list)
    for path in paths:
        ds, p = load_run(path)
        groups[key(p)].append((ds, p, path))
    return dict(sorted(groups.items()))


def _objects(items) -> np.ndarray:
    """An object array holding ``items`` as they are (numpy would otherwise unpack lists into dimensions)."""
    out = np.empty(len(items), object)
    for i, x in enumerate(items):
        out[i] = x
    return out


def _run_seeds(runs) -> np.ndarray:
    return np.array([p.run.seed for _, p, _ in runs], float)


def _ensemble_vars(name, dims, grid, width: int, long_name: str, units: str = "1", scale=None,
                   replicates: bool = False, estimate: str | None = None, positive: bool = False) -> dict:
    """The stored ensemble of one quantity over a grid of points (``grid``: Ensemble or None per point):
    ``<name>_per_seed`` (one value per run, NaN-padded), ``_se``, the 95% interval ``_ci_low``/``_ci_high``
    (Student t over runs for a mean, NaN below 2 runs; bootstrap over runs for a pooled fit, NaN below
    ensemble.MIN_RUNS_BOOTSTRAP runs), ``_n_runs``; with ``replicates``
    the bootstrap replicates, from which the claims compute functions of several points; with
    ``estimate`` (its long name) the estimate itself as ``<name>``. A ``positive`` quantity's lower end is
    clipped at 0 (a t interval over 2 runs can reach below it): the interval then holds the same positive
    values, so its coverage is unchanged."""
    arr = ensemble.grid_arrays(grid, width)
    level = f"{ensemble.CONFIDENCE:.0%} {ensemble.grid_method(grid)}"
    if positive:
        np.clip(arr["ci_low"], 0.0, None, out=arr["ci_low"])
        level += ", clipped at 0"
    out = {f"{name}_per_seed": var(dims + (RUN_DIM,), arr["per_run"], units, f"{long_name}, each run", scale),
           f"{name}_se": var(dims, arr["se"], units, f"standard error over runs of {long_name}", scale),
           f"{name}_ci_low": var(dims, arr["ci_low"], units, f"{long_name}: lower end of the {level}", scale),
           f"{name}_ci_high": var(dims, arr["ci_high"], units, f"{long_name}: upper end of the {level}", scale),
           f"{name}_n_runs": var(dims, arr["n"], "1", f"runs (seeds) behind {long_name}")}
    if replicates:
        out[f"{name}_replicates"] = var(dims + (REPLICATE_DIM,), arr["replicates"], units,
                                       f"{long_name}, refitted on runs drawn with replacement", scale)
    if estimate:
        out[name] = var(dims, arr["estimate"], units, estimate, scale)
    return out


def _alpha_cut_vars(name, dims, points, figure, width: int) -> dict:
    """Each run's alpha at the fixed cuts observables.ALPHA_CUTS, as ``<name>_cut<q>`` ensembles: the fit
    systematic the alpha claims measure.  ``points``: (its parameters, its run datasets) per grid point, in
    grid order; with ``dims`` () exactly one."""
    out = {}
    for k, q in enumerate(obs.ALPHA_CUTS):
        es = [ensemble.mean_over_runs([obs.run_alpha_cuts(ds)[k] for ds in runs],
                                      rng=_rng(figure, f"{name}_cut{q:g}", **key)) for key, runs in points]
        out.update(_ensemble_vars(f"{name}_cut{q:g}", dims, _one(es[0]) if not dims else _objects(es), width,
                                  f"power-law exponent, one run's fit with x_min at its intervals' {q:g}th "
                                  "percentile"))
    return out


def _estimates_of(grid) -> np.ndarray:
    return np.array([np.nan if e is None else e.estimate for e in grid.flat], float).reshape(grid.shape)


def _seed_var(name, dims, grid_runs, width: int) -> dict:
    per = np.full(grid_runs.shape + (width,), np.nan)
    for idx in np.ndindex(grid_runs.shape):
        if grid_runs[idx]:
            s = _run_seeds(grid_runs[idx])
            per[idx][: s.size] = s
    return {name: var(dims + (RUN_DIM,), per, "1", "seed of each run (NaN: no run)")}


def summarize_gravtime(run_paths) -> xr.Dataset:
    """g(t) against r t for each rate (first seed of each), and each run's sawtooth statistics."""
    groups = _group(run_paths, lambda p: p.driving.rate)
    rates = list(groups)
    rt, g = [], []
    for r in rates:
        t, trace = obs.g_trace(groups[r][0][0])
        rt.append(t * r)
        g.append(trace)
    width = max(len(v) for v in groups.values())
    grids = {k: np.full(len(rates), None, object) for k in ("cv", "max")}
    runs = np.full(len(rates), None, object)
    for j, r in enumerate(rates):
        runs[j] = groups[r]
        stats = [obs.g_stats(ds) for ds, _, _ in groups[r]]
        for k in grids:
            grids[k][j] = ensemble.mean_over_runs([s[k] for s in stats], rng=_rng("gravtime", f"g_{k}", rate=r))
    s = groups[rates[0]][0][1].driving.stiffness
    return cf_dataset(xr.Dataset(
        {"rt": var(("rate", "sample"), pad_rows(rt), "1", "normalised time r t (droplets pumped in)"),
         "g": var(("rate", "sample"), pad_rows(g), "1", "driving force per R^2", G),
         **_seed_var("seed", ("rate",), runs, width),
         **_ensemble_vars("g_cv", ("rate",), grids["cv"], width, "relative spread of g in steady state, sd/mean"),
         **_ensemble_vars("g_max", ("rate",), grids["max"], width, "largest g in steady state", scale=G,
                         positive=True)},
        coords={"rate": ("rate", np.array(rates), RATE_COORD)},
        attrs={**summary_attrs("gravtime", run_paths), "stiffness": s,
               "exit_width_d": groups[rates[0]][0][1].hopper.exit_width},
    ))


def _rng(figure: str, quantity: str, **point):
    """The resampling stream of one quantity at one point, keyed by the point's parameter values (not its place
    in the grid): adding a point to a sweep leaves every other point's numbers bit for bit."""
    return ensemble.keyed_rng(figure, quantity, point)


def _interval_fits(groups, figure: str, names: tuple[str, ...], bootstrap: int = 0):
    """Per group: (key, pooled normalised intervals, pooled fit, alpha Ensemble, broad-LR Ensemble, runs);
    ``names`` name the parts of a group's key (its parameters)."""
    out = []
    for key, runs in groups.items():
        r = runs[0][1].driving.rate
        point = dict(zip(names, key if isinstance(key, tuple) else (key,), strict=True))
        per_run = [exit_intervals(ds) * r for ds, _, _ in runs]
        fit, alpha = ensemble.pooled_alpha(per_run, rng=_rng(figure, "alpha", **point), bootstrap=bootstrap)
        lr = ensemble.pooled_broad_lr(per_run, rng=_rng(figure, "lr_broad", **point))
        out.append((key, np.concatenate(per_run), fit, alpha, lr, runs))
    return out


def summarize_simpdf(run_paths, bootstrap: int = 0) -> xr.Dataset:
    """P(Delta t r) for each rate with power-law and exponential fits and the flow class."""
    groups = _group(run_paths, lambda p: p.driving.rate)
    centres, dens, fits = [], [], []
    fitted = _interval_fits(groups, "simpdf", ("rate",), bootstrap)
    for rate, pooled, fit, _, _, _ in fitted:
        c, d, _ = analysis.log_binned_pdf(pooled)
        centres.append(c)
        dens.append(d)
        fits.append((rate, fit, fit["exponential"], pooled.size, analysis.fit_exponential(pooled)))
    rates = np.array([f[0] for f in fits])
    width = max(len(v) for v in groups.values())
    alpha_grid, lr_grid, runs = (_objects([f[i] for f in fitted]) for i in (3, 4, 5))
    p0 = next(iter(groups.values()))[0][1]
    return cf_dataset(xr.Dataset(
        {"bin_centre": var(("rate", "bin"), pad_rows(centres), "1", "normalised interval r Delta t (log-bin centre)"),
         "pdf": var(("rate", "bin"), pad_rows(dens), "1", "probability density of r Delta t"),
         "alpha": var("rate", np.array([f[1]["alpha"] for f in fits]), "1", "power-law tail exponent"),
         "alpha_err": var("rate", np.array([f[1]["alpha_err"] for f in fits]), "1", "standard error of alpha"),
         "xmin": var("rate", np.array([f[1]["xmin"] for f in fits]), "1", "start of the power-law tail (r Delta t)"),
         "n_tail": count_var("rate", np.array([f[1]["n_tail"] for f in fits]), "n_tail", "intervals in the tail"),
         "exp_rate": var("rate", np.array([f[4]["rate"] for f in fits]), "1",
                        "exponential fit to all intervals: decay rate of p(r Delta t)"),
         "n_intervals": count_var("rate", np.array([f[3] for f in fits]), "n_intervals", "intervals pooled over seeds"),
         "flow_class": var("rate", np.array([f[1]["class"] for f in fits], object), "1",
                          "power law / intermediate / exponential (analysis.classify)"),
         "p_pl_exp": var("rate", np.array([f[1]["pl_vs_exp"]["p"] for f in fits]), "1",
                        "Vuong p-value, power law vs exponential on the tail"),
         "lr_pl_exp": var("rate", np.array([f[1]["pl_vs_exp"]["R"] for f in fits]), "1",
                         "log-likelihood ratio, power law vs exponential on the tail"),
         "exp_rate_tail": var("rate", np.array([f[2]["rate"] for f in fits]), "1",
                             "exponential fitted to the tail (x >= xmin): decay rate"),
         "lr_broad": var("rate", np.array([e.estimate for e in lr_grid]), "1", LR_BROAD),
         **_seed_var("seed", ("rate",), runs, width),
         **_ensemble_vars("alpha", ("rate",), alpha_grid, width, "power-law tail exponent", replicates=True),
         **_ensemble_vars("lr_broad", ("rate",), lr_grid, width, LR_BROAD, replicates=True),
         **_alpha_cut_vars("alpha", ("rate",), [({"rate": f[0]}, [ds for ds, _, _ in f[5]]) for f in fitted],
                           "simpdf", width)},
        coords={"rate": ("rate", rates, RATE_COORD)},
        attrs={**summary_attrs("simpdf", run_paths), "stiffness": p0.driving.stiffness,
               "exit_width_d": p0.hopper.exit_width},
    ))


def _gravity_compliance(cg, widths, rates, width):
    """Per (exit width, rate): pooled percentiles of g, and the ensembles of <g>, spread, flux, skewness, LR."""
    shape = (len(widths), len(rates))
    p10, p90 = np.full(shape, np.nan), np.full(shape, np.nan)
    names = ("mean_g", "g_spread", "g_log_spread", "compliance_flux", "count_skewness", "lr_broad_compliance",
             "g_unclog", "g_unclog_cv")
    grids = {k: np.full(shape, None, object) for k in names + ("runs",)}
    clogs_per = np.full(shape + (width, 2), np.nan)
    for (w, r), runs in cg.items():
        ij = (widths.index(w), rates.index(r))
        p10[ij], p90[ij] = obs.percentiles_pooled([obs.steady_g(ds) for ds, _, _ in runs])
        st = [obs.g_stats(ds) for ds, _, _ in runs]
        un = [obs.unclog_stats(ds) for ds, _, _ in runs]
        clogs_per[ij][: len(runs)] = [obs.compliance_clog_counts(ds) for ds, _, _ in runs]
        for name, values in (("mean_g", [s["mean"] for s in st]), ("g_spread", [s["spread"] for s in st]),
                             ("g_log_spread", [s["log_spread"] for s in st]),
                             ("compliance_flux", [obs.compliance_flux(ds) for ds, _, _ in runs]),
                             ("count_skewness", [obs.count_skewness(ds) for ds, _, _ in runs]),
                             ("g_unclog", [u["mean"] for u in un]), ("g_unclog_cv", [u["cv"] for u in un])):
            grids[name][ij] = ensemble.mean_over_runs(values, rng=_rng("gravity", name, w=w, rate=r))
        grids["lr_broad_compliance"][ij] = ensemble.pooled_broad_lr(
            [exit_intervals(ds) * r for ds, _, _ in runs], rng=_rng("gravity", "lr_broad_compliance", w=w, rate=r))
        grids["runs"][ij] = runs
    dims = ("exit_width", "rate")
    return {
        "g_p10": var(dims, p10, "1", "10th percentile of g, runs pooled", G),
        "g_p90": var(dims, p90, "1", "90th percentile of g, runs pooled", G),
        **_seed_var("seed_compliance", dims, grids["runs"], width),
        **_ensemble_vars("mean_g", dims, grids["mean_g"], width, "time-averaged g in steady state", scale=G,
                         positive=True,
                         estimate="time-averaged g in steady state, mean over runs"),
        **_ensemble_vars("g_spread", dims, grids["g_spread"], width, "90th minus 10th percentile of g", scale=G,
                         positive=True),
        **_ensemble_vars("g_log_spread", dims, grids["g_log_spread"], width, "ln of the 90th over the 10th "
                         "percentile of g", positive=True),
        **_ensemble_vars("compliance_flux", dims, grids["compliance_flux"], width, "steady outflow rate",
                         scale=RATE, positive=True, estimate="measured steady outflow rate, mean over runs"),
        **_ensemble_vars("count_skewness", dims, grids["count_skewness"], width, "skewness of exits per window",
                         estimate="skewness of exits per window (10 on average), mean over runs"),
        **_ensemble_vars("lr_broad_compliance", dims, grids["lr_broad_compliance"], width, LR_BROAD,
                         replicates=True, estimate=LR_BROAD),
        **_ensemble_vars("g_unclog", dims, grids["g_unclog"], width, "g where a clog breaks, mean over the run's "
                         "clogs", scale=G, positive=True),
        **_ensemble_vars("g_unclog_cv", dims, grids["g_unclog_cv"], width, "sd/mean of g where a clog breaks, "
                         "over the run's clogs", positive=True),
        "compliance_clogs_per_seed": var(dims + (RUN_DIM,), clogs_per[..., 0], "1", "clog cycles, each run"),
        "compliance_exits_per_seed": var(dims + (RUN_DIM,), clogs_per[..., 1], "1", "steady exits, each run"),
    }


def _gravity_fixed(fg, widths, gs, width):
    """Per (exit width, g): the flux while flowing as a mean over runs; P_clog and <s> as the censored ratio
    over runs (observables.p_clog), with the exact pooled interval and the old estimator beside it; the LR."""
    shape = (len(widths), len(gs))
    nclog, nexit, elo, ehi = (np.full(shape, np.nan) for _ in range(4))
    names = ("fixed_flux", "p_clog", "p_clog_uncensored", "mean_avalanche", "lr_broad_fixed")
    grids = {k: np.full(shape, None, object) for k in names + ("runs",)}
    counts_per = np.full(shape + (width, 2), np.nan)
    avalanches = {key: [obs.avalanche_sizes(ds) for ds, _, _ in runs] for key, runs in fg.items()}
    sizes = np.arange(1 + max((int(s.max(initial=0)) for v in avalanches.values() for s, _ in v), default=0))
    km = np.full(shape + (sizes.size,), np.nan)
    for (w, g), runs in fg.items():
        ij = (widths.index(w), gs.index(g))
        counts = [obs.clog_counts(ds) for ds, _, _ in runs]
        counts_per[ij][: len(runs)] = counts
        grids["fixed_flux"][ij] = ensemble.mean_over_runs([obs.fixed_flux(ds) for ds, _, _ in runs],
                                                          rng=_rng("gravity", "fixed_flux", w=w, g=g))
        grids["p_clog"][ij] = obs.p_clog(counts, rng=_rng("gravity", "p_clog", w=w, g=g))
        grids["p_clog_uncensored"][ij] = ensemble.mean_over_runs(
            [obs.p_clog_uncensored(ds) for ds, _, _ in runs], rng=_rng("gravity", "p_clog_uncensored", w=w, g=g))
        grids["mean_avalanche"][ij] = obs.mean_avalanche_of(grids["p_clog"][ij])
        survival = obs.avalanche_survival(avalanches[(w, g)], sizes)
        if survival is not None:
            km[ij] = survival[1]
        grids["lr_broad_fixed"][ij] = ensemble.pooled_broad_lr([exit_intervals(ds) for ds, _, _ in runs],
                                                                rng=_rng("gravity", "lr_broad_fixed", w=w, g=g))
        grids["runs"][ij] = runs
        nclog[ij], nexit[ij] = sum(k for k, _ in counts), sum(t for _, t in counts)
        elo[ij], ehi[ij] = obs.p_clog_exact(counts)
    dims = ("exit_width", "g")
    per_seed = dims + (RUN_DIM,)
    out = {
        "p_clog_exact_low": var(dims, elo, "1", "P_clog: lower end of the exact 95% Poisson interval, every run's "
                               "droplets pooled (assumes one P for all)"),
        "p_clog_exact_high": var(dims, ehi, "1", "P_clog: upper end of that interval (no clog seen: the one-sided "
                                "95% bound -ln(0.05)/droplets)"),
        "n_clogs": var(dims, nclog, "1", "clogs observed, every run"),
        "n_exits": var(dims, nexit, "1", "droplets passed, every run (after the last clog too)"),
        "n_clogs_per_seed": var(per_seed, counts_per[..., 0], "1", "clogs observed, each run"),
        "n_droplets_per_seed": var(per_seed, counts_per[..., 1], "1", "droplets passed, each run"),
        **_seed_var("seed_fixed", dims, grids["runs"], width),
        **_ensemble_vars("fixed_flux", dims, grids["fixed_flux"], width, "flux over flowing time", scale=RATE,
                         positive=True,
                         estimate="fixed-g mean flux <r> over flowing time, mean over runs"),
        **_ensemble_vars("p_clog", dims, grids["p_clog"], width, "clogging probability per droplet",
                         estimate="clogging probability per droplet: clogs over droplets passed, summed over runs "
                                  "(censored maximum likelihood; 0: no clog seen, see p_clog_exact_high)"),
        **_ensemble_vars("p_clog_uncensored", dims, grids["p_clog_uncensored"], width,
                         "clogs over droplets before the last clog (the biased estimate used before)",
                         estimate="the biased estimate used before, mean over runs (for comparison only)"),
        **_ensemble_vars("mean_avalanche", dims, grids["mean_avalanche"], width, "mean avalanche size <s>",
                         estimate="mean avalanche size: droplets passed over clogs, summed over runs (inf: no clog)"),
        **_ensemble_vars("lr_broad_fixed", dims, grids["lr_broad_fixed"], width, LR_BROAD, replicates=True,
                         estimate=LR_BROAD),
        "avalanche_survival": var(dims + ("avalanche_size",), km, "1", "Kaplan-Meier P(S >= s) of the avalanche "
                                 "sizes, every run pooled, the stretch after a run's last clog censored"),
    }
    # probabilities keep to [0, 1]; with no clog at all the interval is [0, the exact upper bound]
    lo, hi = out["p_clog_ci_low"][1], out["p_clog_ci_high"][1]
    np.clip(lo, 0.0, None, out=lo)
    none = nclog == 0
    lo[none], hi[none] = 0.0, ehi[none]
    return out


def summarize_gravity(run_paths) -> xr.Dataset:
    """(a) <g> and its 10th-90th percentiles versus r; fixed-g mean flux. (b) P_clog versus g."""
    every = _group(run_paths, lambda p: (p.driving.mode, p.hopper.exit_width,
                                         p.driving.rate if p.driving.mode == "compliance" else p.driving.g))
    cg = {(w, v): runs for (m, w, v), runs in every.items() if m == "compliance"}
    fg = {(w, v): runs for (m, w, v), runs in every.items() if m == "fixed"}
    widths = sorted({k[0] for k in cg} | {k[0] for k in fg})
    rates = sorted({k[1] for k in cg})
    gs = sorted({k[1] for k in fg})
    width = max(len(v) for v in every.values())
    a0 = next(iter(cg.values()))[0][1] if cg else next(iter(fg.values()))[0][1]
    fixed = _gravity_fixed(fg, widths, gs, width)
    return cf_dataset(xr.Dataset(
        {**_gravity_compliance(cg, widths, rates, width), **fixed},
        coords={"exit_width": ("exit_width", np.array(widths), WIDTH_COORD),
                "rate": ("rate", np.array(rates), RATE_COORD),
                "g": ("g", np.array(gs), G_COORD),
                "avalanche_size": ("avalanche_size", np.arange(fixed["avalanche_survival"][1].shape[-1]),
                                   {"units": "1", "long_name": "avalanche size s (droplets between clogs)"})},
        attrs={**summary_attrs("gravity", run_paths), "stiffness": a0.driving.stiffness},
    ))


def _alpha_axis(name, axis, fits, widths, axis_vals, key_of, width) -> dict:
    """The variables of alpha against one axis (rate or stiffness), every exit width."""
    shape = (len(widths), len(axis_vals))
    a, e, sd, n, bs = (np.full(shape, np.nan) for _ in range(5))
    grids = {k: np.full(shape, None, object) for k in ("alpha", "ratio", "fit_err", "runs")}
    for i, w in enumerate(widths):
        for j, v in enumerate(axis_vals):
            got = fits.get(key_of(w, v))
            if got:
                fit, alpha, runs = got
                a[i, j], e[i, j], n[i, j] = fit["alpha"], fit["alpha_err"], fit["n_tail"]
                per = alpha.per_run[np.isfinite(alpha.per_run)]
                sd[i, j] = per.std(ddof=1) if per.size > 1 else np.nan
                bs[i, j] = fit.get("alpha_boot_std", np.nan)
                grids["alpha"][i, j], grids["runs"][i, j] = alpha, runs
                ratios = [obs.exit_ratio(ds, p.driving.rate) for ds, p, _ in runs]
                point = dict(zip(("w", "rate", "stiffness"), key_of(w, v), strict=True))  # as _interval_fits keys
                grids["ratio"][i, j] = ensemble.mean_over_runs(ratios, rng=_rng("alpha", "exit_ratio", **point))
                errs = [obs.run_alpha_fit(ds)[1] for ds, _, _ in runs]
                grids["fit_err"][i, j] = ensemble.mean_over_runs(errs, rng=_rng("alpha", "fit_err", **point))
    dims = ("exit_width", axis)
    return {name: var(dims, a, "1", "power-law exponent of P(Delta t), pooled seeds"),
            f"{name}_err": var(dims, e, "1", "standard error of the pooled fit"),
            f"{name}_seed_sd": var(dims, sd, "1", "spread of alpha over seeds"),
            f"{name}_n_tail": var(dims, n, "1", "intervals in the fitted tail"),
            f"{name}_boot_std": var(dims, bs, "1", "bootstrap spread of alpha, x_min re-chosen"),
            **_seed_var(f"{name}_seed", dims, grids["runs"], width),
            **_ensemble_vars(name, dims, grids["alpha"], width, "power-law exponent of P(Delta t)", replicates=True),
            **_ensemble_vars(f"exit_ratio_{name}", dims, grids["ratio"], width,
                             f"exits in {SIMPIC_WINDOW_EXITS}/r after the transient over r times that window"),
            **_ensemble_vars(f"{name}_fit_err", dims, grids["fit_err"], width,
                             "standard error of one run's own alpha fit, (alpha - 1)/sqrt(n_tail)", positive=True)}


def summarize_alpha(run_paths, rate: float, stiffness: float, bootstrap: int = 0) -> xr.Dataset:
    """alpha versus r (at stiffness) and versus s (at rate), for each exit width."""
    groups = _group(run_paths, lambda p: (p.hopper.exit_width, p.driving.rate, p.driving.stiffness))
    fits = {k: (fit, alpha, runs) for k, _, fit, alpha, _, runs in
            _interval_fits(groups, "alpha", ("w", "rate", "stiffness"), bootstrap)}
    widths = sorted({k[0] for k in fits})
    rates = sorted({k[1] for k in fits if math.isclose(k[2], stiffness)})
    stiffs = sorted({k[2] for k in fits if math.isclose(k[1], rate)})
    width = max(len(v) for v in groups.values())
    return cf_dataset(xr.Dataset(
        {**_alpha_axis("alpha_vs_rate", "rate", fits, widths, rates, lambda w, r: (w, r, stiffness), width),
         **_alpha_axis("alpha_vs_stiffness", "stiffness", fits, widths, stiffs, lambda w, s: (w, rate, s), width)},
        coords={"exit_width": ("exit_width", np.array(widths), WIDTH_COORD),
                "rate": ("rate", np.array(rates), RATE_COORD),
                "stiffness": ("stiffness", np.array(stiffs), STIFFNESS_COORD)},
        attrs={**summary_attrs("alpha", run_paths), "fixed_stiffness": stiffness, "fixed_rate": rate,
               "bootstrap": bootstrap},
    ))
