"""The clogging scene's summary: clogging against exit width and driving force, beyond the paper.

Fixed-g runs with replacement at exit widths w/d and forces g.  Per point (g, w/d), every quantity read from
analysis.observables: the avalanche sizes (droplets between clogs, the stretch after a run's last clog
censored), their Kaplan-Meier survival P(S >= s), <s> with its interval, P_clog per droplet, the arch size at
each clog, and the tail's form (exponential, power law or stretched exponential by likelihood).  Per g: the
published laws of <s>(w/d) fitted by likelihood on the clogs (analysis.clogging_laws), compared by AIC, with a
bootstrap over whole runs for their constants.  The coordinate ``deformation`` is the collapse variable of
Hong et al. (PRE 96, 062605, 2017), the fraction by which one droplet is deformed under its own weight: pressed
on a flat wall by its driving force g R^2 under the linear wall law F0 (1 - h/R) (docs/model.md), it is
1 - h/R = g R^2 / F0, with R the mean radius.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .analysis import clogging_laws as laws
from .analysis import ensemble
from .analysis import observables as obs
from .output import cf_dataset
from .summaries import (
    G_COORD,
    RUN_DIM,
    WIDTH_COORD,
    _ensemble_vars,
    _group,
    _objects,
    _rng,
    _seed_var,
    summary_attrs,
    var,
)

LAW_NAMES = ("thomas_durian", "thomas_durian_a2", "critical")
FORM_NAMES = ("exponential", "power law", "stretched exponential", "power law or stretched exponential", "undecided")
CURVE_POINTS = 60  # widths at which each fitted law's <s> is drawn
S_STAR = 100.0  # droplets: the <s> whose width w* the collapse figure scales by (stated before the runs)
SURVIVAL_POINTS = 40  # avalanche sizes (log-spaced whole droplets) at which the survival is stored


def _survival_sizes(avalanches) -> np.ndarray:
    top = max((int(s.max(initial=0)) for runs in avalanches.values() for s, _ in runs), default=0)
    return np.unique(np.round(np.geomspace(1, max(top, 1), SURVIVAL_POINTS))).astype(float)


def _points(groups, gs, widths, width):
    """Per (g, w/d) grid point: its observables' ensembles and counts."""
    shape = (len(gs), len(widths))
    grids = {k: np.full(shape, None, object) for k in ("p_clog", "mean_avalanche", "arch", "runs")}
    counts = np.full(shape + (width, 2), np.nan)
    avalanches = {key: [obs.avalanche_sizes(ds) for ds, _, _ in runs] for key, runs in groups.items()}
    sizes = _survival_sizes(avalanches)
    km = np.full(shape + (sizes.size,), np.nan)
    form = np.full(shape, "", object)
    form_vals = {k: np.full(shape, np.nan) for k in ("lam", "alpha", "beta", "R_power", "p_power", "R_stretched",
                                                     "p_stretched", "n_completed")}
    for (g, w), runs in groups.items():
        ij = (gs.index(g), widths.index(w))
        c = [obs.clog_counts(ds) for ds, _, _ in runs]
        counts[ij][: len(runs)] = c
        grids["p_clog"][ij] = obs.p_clog(c, rng=_rng("clogging", "p_clog", g=g, w=w))
        grids["mean_avalanche"][ij] = obs.mean_avalanche_of(grids["p_clog"][ij])
        arches = [obs.mean_arch_size(ds) for ds, _, _ in runs]
        grids["arch"][ij] = ensemble.mean_over_runs(arches, rng=_rng("clogging", "arch_size", g=g, w=w))
        grids["runs"][ij] = runs
        surv = obs.avalanche_survival(avalanches[(g, w)], sizes)
        if surv is not None:
            km[ij] = surv[1]
        tf = obs.avalanche_tail_form(avalanches[(g, w)])
        form[ij] = tf["verdict"]
        for k in form_vals:
            form_vals[k][ij] = tf[k]
    return grids, counts, sizes, km, form, form_vals


def _law_vars(groups, gs, widths, bootstrap: int) -> tuple[dict, np.ndarray]:
    """Per g: each law's constants, ln L, AIC and lack of fit (F and p); the AIC differences from the critical
    law with their bootstrap percentile interval; each law's <s> on a fine width grid."""
    fine = np.linspace(min(widths), max(widths), CURVE_POINTS)
    own = {n: laws.LAWS[n].params for n in LAW_NAMES}
    fit_keys = ("loglik", "aic", "lack_of_fit_F", "lack_of_fit_p")
    out = {f"{n}_{k}": np.full(len(gs), np.nan) for n in LAW_NAMES for k in (*own[n], *fit_keys)}
    out.update({f"{n}_{k}_ci_{e}": np.full(len(gs), np.nan) for n in LAW_NAMES for k in own[n]
                for e in ("low", "high")})
    for n in LAW_NAMES[:-1]:
        for k in ("delta_aic", "delta_aic_ci_low", "delta_aic_ci_high"):
            out[f"{n}_{k}"] = np.full(len(gs), np.nan)
    for k in ("w_star", "w_star_ci_low", "w_star_ci_high"):
        out[k] = np.full(len(gs), np.nan)
    curves = np.full((len(gs), len(LAW_NAMES), fine.size), np.nan)
    for i, g in enumerate(gs):
        pts = {w: [obs.clog_counts(ds) for ds, _, _ in runs] for (gg, w), runs in groups.items() if gg == g}
        if not laws.fittable(pts):  # three constants need more widths than that
            continue
        cmp = laws.compare(pts, LAW_NAMES)
        boot = laws.bootstrap(pts, bootstrap, _rng("clogging", "laws", g=g), LAW_NAMES) if bootstrap else None
        for j, n in enumerate(LAW_NAMES):
            f = cmp["fits"][n]
            for k in (*own[n], "loglik", "aic"):
                out[f"{n}_{k}"][i] = f[k]
            lof = laws.lack_of_fit(f, pts)
            out[f"{n}_lack_of_fit_F"][i], out[f"{n}_lack_of_fit_p"][i] = lof["F"], lof["p"]
            if boot:
                for k, reps in boot["params"][n].items():
                    out[f"{n}_{k}_ci_low"][i], out[f"{n}_{k}_ci_high"][i] = _percentile_interval(reps)
            wmin, wmax = float(min(pts)), float(max(pts))
            inside = (fine >= wmin) & (fine <= wmax)  # drawn over the widths this g was fitted on, no further
            curves[i, j] = np.where(inside, laws.curve(f, np.clip(fine, wmin, wmax)), np.nan)
        a2 = cmp["fits"]["thomas_durian_a2"]
        out["w_star"][i] = w_star(a2["ln_s1"], a2["C"])
        if boot:  # each resample's own (ln s1, C): the two are correlated, so w* is computed replicate by replicate
            reps = w_star(boot["params"]["thomas_durian_a2"]["ln_s1"], boot["params"]["thomas_durian_a2"]["C"])
            out["w_star_ci_low"][i], out["w_star_ci_high"][i] = _percentile_interval(reps)
        for n, d in cmp["delta_aic"].items():
            out[f"{n}_delta_aic"][i] = d
            if boot:
                out[f"{n}_delta_aic_ci_low"][i], out[f"{n}_delta_aic_ci_high"][i] = _percentile_interval(
                    boot["delta_aic"][n])
    return out, curves


def _percentile_interval(reps) -> tuple[float, float]:
    """The central 95% of the finite replicates (NaN, NaN where none is: too few runs to resample)."""
    reps = np.asarray(reps, float)
    return tuple(np.nanpercentile(reps, [2.5, 97.5])) if np.isfinite(reps).any() else (math.nan, math.nan)


def w_star(ln_s1, c):
    """w/d where the a = 2 law ln s1 + C ((w/d)^2 - 1) reaches <s> = S_STAR (NaN where it does not)."""
    ln_s1, c = np.asarray(ln_s1, float), np.asarray(c, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = 1.0 + (math.log(S_STAR) - ln_s1) / c
        return np.where((c > 0) & (x > 0), np.sqrt(np.where(x > 0, x, 1.0)), np.nan)


def summarize_clogging(run_paths, laws_bootstrap: int = 0) -> xr.Dataset:
    """Avalanche sizes, <s>, P_clog, arch sizes and tail forms per (g, w/d); the laws of <s>(w/d) per g, with
    ``laws_bootstrap`` resamples of whole runs for their constants (0: none)."""
    bootstrap = laws_bootstrap
    groups = _group(run_paths, lambda p: (p.driving.mode, p.driving.g, p.hopper.exit_width))
    if any(m != "fixed" for m, _, _ in groups):
        raise ValueError("the clogging summary reads fixed-g runs only (a compliance run was given)")
    groups = {(g, w): runs for (_, g, w), runs in groups.items()}
    gs, widths = sorted({g for g, _ in groups}), sorted({w for _, w in groups})
    width = max(len(v) for v in groups.values())
    p0 = next(iter(groups.values()))[0][1]
    every = [p for runs in groups.values() for _, p, _ in runs]
    if len({(p.droplets.radius_mean, p.hopper.wall_force) for p in every}) > 1:
        raise ValueError("the clogging summary reads runs of one droplet size and wall law (its deformation "
                         "coordinate is g R^2 / F0 under one of them)")
    # g R^2 / F0 is the deformation under the linear wall law F0 (1 - h/R); the inverse law deforms otherwise
    deformation = (np.array(gs) * p0.droplets.radius_mean**2 if p0.hopper.wall_force == "linear"
                   else np.full(len(gs), np.nan))
    grids, counts, sizes, km, form, fv = _points(groups, gs, widths, width)
    law_vals, curves = _law_vars(groups, gs, widths, bootstrap)
    dims = ("g", "exit_width")
    per_seed = dims + (RUN_DIM,)
    data = {
        "n_clogs_per_seed": var(per_seed, counts[..., 0], "1", "clogs observed, each run"),
        "n_droplets_per_seed": var(per_seed, counts[..., 1], "1", "droplets passed, each run (after its last clog "
                                   "too)"),
        **_seed_var("seed", dims, grids["runs"], width),
        **_ensemble_vars("p_clog", dims, grids["p_clog"], width, "clogging probability per droplet",
                         estimate="clogs over droplets passed, summed over runs (censored maximum likelihood)"),
        **_ensemble_vars("mean_avalanche", dims, grids["mean_avalanche"], width, "mean avalanche size <s>",
                         estimate="mean avalanche size: droplets passed over clogs, summed over runs (inf: none)"),
        **_ensemble_vars("arch_size", dims, grids["arch"], width, "droplets in a clog's arch, mean over "
                         "the run's clogs", positive=True, estimate="mean arch size, mean over runs"),
        "avalanche_survival": var(dims + ("avalanche_size",), km, "1", "Kaplan-Meier P(S >= s) of the avalanche "
                                  "sizes, every run pooled, the stretch after a run's last clog censored"),
        "tail_form": (dims, _objects(list(form.flat)).reshape(form.shape).astype(str),
                      {"units": "1", "long_name": "the avalanche-size tail's form by likelihood ratio "
                                                  "(analysis.size_tails): "
                                    + ", ".join(FORM_NAMES)}),
        "tail_lam": var(dims, fv["lam"], "1", "exponential tail's rate per droplet"),
        "tail_alpha": var(dims, fv["alpha"], "1", "power-law tail's exponent"),
        "tail_beta": var(dims, fv["beta"], "1", "stretched exponential's exponent (1: the exponential)"),
        "tail_R_power": var(dims, fv["R_power"], "1", "ln L exponential minus power law (> 0: exponential)"),
        "tail_p_power": var(dims, fv["p_power"], "1", "Vuong's p-value of that ratio"),
        "tail_R_stretched": var(dims, fv["R_stretched"], "1", "ln L exponential minus stretched exponential (<= 0)"),
        "tail_p_stretched": var(dims, fv["p_stretched"], "1", "Wilks' p-value of that ratio (1 dof)"),
        "tail_n_completed": var(dims, fv["n_completed"], "1", "completed avalanches in the tail"),
        "law_mean_avalanche": var(("g", "law", "width_fine"), curves, "1", "each law's fitted <s> (droplets)"),
        **{f"law_{k}": var(("g",), v, "1", _law_long_name(k)) for k, v in law_vals.items()},
    }
    coords = {"g": ("g", np.array(gs), G_COORD), "exit_width": ("exit_width", np.array(widths), WIDTH_COORD),
              "deformation": ("g", deformation, {
                  "units": "1", "long_name": "fractional deformation of one droplet pressed on a flat wall by its "
                                             "driving force, g R^2 / F0 under the linear wall law (NaN under "
                                             "another; Hong et al. 2017's softness variable)"}),
              "law": ("law", np.array(LAW_NAMES)),
              "width_fine": ("width_fine", np.linspace(min(widths), max(widths), CURVE_POINTS), WIDTH_COORD),
              "avalanche_size": ("avalanche_size", sizes, {"units": "1", "long_name": "avalanche size s (droplets)"})}
    return cf_dataset(xr.Dataset(data, coords=coords, attrs={**summary_attrs("clogging", run_paths),
                                                             "law_bootstrap": int(bootstrap), "s_star": S_STAR,
                                                             "radius_mean": p0.droplets.radius_mean}))


def _law_long_name(key: str) -> str:
    if key.startswith("w_star"):
        end = "" if key == "w_star" else f": {key.rsplit('_', 1)[1]} end of the 95% percentile bootstrap over runs"
        return f"w/d where the thomas_durian_a2 law reaches <s> = {S_STAR:g}, its own fit per resample" + end
    law = next(n for n in sorted(LAW_NAMES, key=len, reverse=True) if key.startswith(n + "_"))
    what = key[len(law) + 1:]
    if what.startswith("lack_of_fit"):
        return (f"{law} law: lack of fit against one <s> per width over the runs' scatter, "
                f"{'F' if what.endswith('F') else 'p of F'} (clogging_laws.lack_of_fit)")
    if what.startswith("delta_aic"):
        return f"AIC(critical) - AIC({law}) (> 0 favours {law})" + (
            "" if what == "delta_aic" else f": {what[-4:] if what.endswith('high') else what[-3:]} end of the "
                                             "95% percentile bootstrap over whole runs")
    return f"{law} law: {what}"
