"""The experimental-analysis figures' summary (the paper's Figs. ava, intervalhist, phase, intervalfitting).

``summarize_experiments`` reads experiments (user data in the formats of config/README.md, or simulation runs,
through experiments.load_experiment) and fits each one's exit intervals; the registry names this module as the
summary's maker.  The variables and their metadata follow summaries.py.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
import yaml

from . import analysis
from .experiments import load_experiment
from .output import cf_dataset
from .summaries import T, count_var, pad_rows, summary_attrs, var

SECONDS = ("s", "second", "seconds")


EXAMPLE_CLASSES = ("exponential", "intermediate", "power law")  # smooth, intermediate, avalanche
EXAMPLE_LABELS = ("smooth", "intermediate", "avalanche")


def _pick_examples(exps, fits):
    """One experiment per class (the one with most exits); gaps filled by flux order."""
    chosen = []
    for cls in EXAMPLE_CLASSES:
        ok = [k for k, f in enumerate(fits) if f["class"] == cls and k not in chosen]
        chosen.append(max(ok, key=lambda k: exps[k].exit_times.size) if ok else None)
    by_flux = sorted(range(len(exps)), key=lambda k: -exps[k].flux)
    fallback = {0: by_flux[0], 1: by_flux[len(by_flux) // 2], 2: by_flux[-1]}
    for slot in range(3):
        if chosen[slot] is None:
            chosen[slot] = fallback[slot]
    return chosen


def summarize_experiments(inputs, bootstrap: int = 50, gof: int = 0, seed: int = 0) -> xr.Dataset:
    """Fits, classes, windowed counts and PDFs of every experiment (runs or user data)."""
    exps = [load_experiment(p) for p in inputs]
    rng = np.random.default_rng(seed)
    fits = [analysis.fit_intervals(e.intervals, rng=rng, bootstrap=bootstrap, gof=gof)
            for e in exps]
    skews, windows = [], []
    for e in exps:
        try:
            w, _, sk = analysis.windowed_counts(e.exit_times)
        except ValueError:
            w, sk = np.nan, np.nan
        windows.append(w)
        skews.append(sk)
    picks = _pick_examples(exps, fits)
    cum_t, cum_n, counts, pdf_x, pdf_y = [], [], [], [], []
    for k in picks:
        e = exps[k]
        t, n = analysis.cumulative_exits(e.exit_times)
        cum_t.append(t - t[0])
        cum_n.append(n)
        try:
            counts.append(analysis.windowed_counts(e.exit_times)[1])
        except ValueError:
            counts.append(np.zeros(0))
        dt = e.intervals
        mean = dt.mean() if dt.size else 1.0
        c, d, _ = analysis.log_binned_pdf(dt / mean)
        pdf_x.append(c)
        pdf_y.append(d)

    def col(key, sub=None):
        return np.array([(f[key][sub] if sub else f[key]) if key in f else np.nan for f in fits], float)

    ex = np.arange(len(exps), dtype=np.int32)
    units = exps[0].time_units
    tu, ts, ru, rs = _time_units(units)
    data = {
        "experiment_id": var("experiment", np.array([e.id for e in exps], object), "1", "experiment identifier"),
        "source": var("experiment", np.array([e.source for e in exps], object), "1", "simulation or experiment"),
        "phi": var("experiment", np.array([e.phi for e in exps]), "1", "area fraction near the exit"),
        "flux": var("experiment", np.array([e.flux for e in exps]), ru, "mean exit rate", rs),
        "n_exits": count_var("experiment", np.array([e.exit_times.size for e in exps]), "n_exits", "exits analysed"),
        "alpha": var("experiment", col("alpha"), "1", "power-law exponent of P(Delta t) (x_min by KS)"),
        "alpha_err": var("experiment", col("alpha_err"), "1", "standard error of alpha at the chosen x_min"),
        "alpha_boot_std": var("experiment", col("alpha_boot_std"), "1",
                             "bootstrap spread of alpha, x_min re-chosen each time"),
        "xmin": var("experiment", col("xmin"), tu, "start of the power-law tail", ts),
        "n_tail": var("experiment", col("n_tail"), "1", "intervals in the tail"),
        "exp_rate": var("experiment", col("exponential", "rate"), ru, "exponential fit on the tail", rs),
        "tpl_alpha": var("experiment", col("truncated_power_law", "alpha"), "1", "truncated power law: exponent"),
        "tpl_rate": var("experiment", col("truncated_power_law", "rate"), ru,
                       "truncated power law: cutoff rate", rs),
        "lr_pl_exp": var("experiment", col("pl_vs_exp", "R"), "1",
                        "log-likelihood ratio power law / exponential (tail)"),
        "p_pl_exp": var("experiment", col("pl_vs_exp", "p"), "1", "Vuong p-value of lr_pl_exp"),
        "lr_pl_exp_broad": var("experiment", col("pl_vs_exp_broad", "R"), "1",
                              "log-likelihood ratio power law / exponential (broad sample)"),
        "p_pl_exp_broad": var("experiment", col("pl_vs_exp_broad", "p"), "1", "Vuong p-value of lr_pl_exp_broad"),
        "lr_pl_tpl": var("experiment", col("pl_vs_truncated", "R"), "1",
                        "log-likelihood ratio power law / truncated power law"),
        "p_pl_tpl": var("experiment", col("pl_vs_truncated", "p"), "1", "chi^2 (1 dof) p-value of lr_pl_tpl"),
        "flow_class": var("experiment", np.array([f["class"] for f in fits], object), "1",
                         "power law / intermediate / exponential (analysis.classify)"),
        "window": var("experiment", np.array(windows), tu, "window holding 10 exits on average", ts),
        "count_skewness": var("experiment", np.array(skews), "1", "skewness of exits per window"),
        "example_index": count_var("example", np.array(picks), "example_index",
                                "experiment shown as smooth / intermediate / avalanche"),
        "example_time": var(("example", "exit_rank"), pad_rows(cum_t), tu, "exit time from the first exit", ts),
        "example_cumulative": var(("example", "exit_rank"), pad_rows(cum_n), "1", "droplets out"),
        "example_counts": var(("example", "window_index"), pad_rows(counts), "1", "exits per window"),
        "example_pdf_x": var(("example", "bin"), pad_rows(pdf_x), "1", "Delta t / <Delta t> (log-bin centre)"),
        "example_pdf": var(("example", "bin"), pad_rows(pdf_y), "1", "probability density of Delta t / <Delta t>"),
    }
    coords = {"experiment": ("experiment", ex, {"units": "1", "long_name": "experiment number, in input order"}),
              "example": ("example", list(EXAMPLE_LABELS), {"long_name": "kind of flow the example shows"})}
    return cf_dataset(xr.Dataset(data, coords=coords,
                                 attrs={**summary_attrs("experiments", inputs), "time_units": units,
                                        "classification_rule": yaml.safe_dump(analysis.CLASS_RULE),
                                        "bootstrap": bootstrap, "gof": gof}))


def _time_units(units: str):
    """(units, scale) of a time and of a rate in ``units``: seconds, or the model's dimensionless time."""
    if str(units).lower() in SECONDS:
        return "s", None, "s-1", None
    return "1", T, "1", "per unit of b_droplet <R> / F0"
