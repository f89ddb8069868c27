"""The tail exponent alpha of ensembles of runs: pooled, per run, and against the fit's lower cut x_min.

    python -m hopperflow.studies.lowrate --group LABEL=GLOB [--group ...] [--compare A B ...] [--markdown FILE]

Each group is the run files one glob matches (the seeds of one parameter
point under one model).  Per group: the steady exit intervals of every run
(analysis.observables.exit_intervals) pooled into one tail fit with x_min chosen by
the KS scan (analysis.tails.fit_power_law), its uncertainty from a
bootstrap over whole runs (analysis.ensemble.pooled_alpha), and each run's
own fit, whose spread shows the run-to-run noise.  Then alpha at fixed
cuts: x_min at the 50th to 95th percentile of the pooled intervals, each
with the whole-run bootstrap's standard deviation, so a dependence on the
fit range shows as a trend across the row rather than a single number.
``--compare A B`` states alpha(A) - alpha(B) with the two bootstraps'
combined standard deviation, at the KS-chosen cut and at each fixed one.
"""

from __future__ import annotations

import argparse
import glob
import math
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis.ensemble import bootstrap_runs, pooled_alpha
from ..analysis.observables import exit_intervals
from ..analysis.tails import power_law_alpha
from ..output import write_text_atomic
from ..provenance import module_command

QUANTILES = (50, 70, 80, 90, 95)
REPLICATES = 1000


def load_intervals(paths) -> list[np.ndarray]:
    out = []
    for f in sorted(paths):
        with xr.open_dataset(f, engine="netcdf4") as ds:
            out.append(np.asarray(exit_intervals(ds), float))
    return out


def group_alpha(runs: list[np.ndarray], seed: int = 0) -> dict:
    """Pooled alpha (KS-chosen x_min) with its whole-run bootstrap, per-run alphas, alpha at fixed cuts."""
    fit, ens = pooled_alpha(runs, replicates=REPLICATES, rng=np.random.default_rng(seed))
    pooled = np.concatenate(runs)
    cuts = {}
    for q in QUANTILES:
        xmin = float(np.percentile(pooled, q))
        a, _, n_tail = power_law_alpha(pooled, xmin)
        reps = bootstrap_runs(runs, lambda rs, xm=xmin: power_law_alpha(np.concatenate(rs), xm)[0], REPLICATES,
                              np.random.default_rng(seed + 1 + q))
        cuts[q] = {"xmin": xmin, "alpha": float(a), "n_tail": int(n_tail), "sd": _sd(reps), "reps": reps}
    per_run = ens.per_run
    return {"n_runs": len(runs), "n_intervals": int(pooled.size), "alpha": float(fit["alpha"]),
            "xmin": float(fit["xmin"]), "n_tail": int(fit["n_tail"]), "sd": ens.se, "reps": ens.replicates,
            "per_run": per_run, "per_run_mean": float(np.nanmean(per_run)),
            "per_run_se": float(np.nanstd(per_run, ddof=1) / math.sqrt(np.isfinite(per_run).sum()))
            if np.isfinite(per_run).sum() > 1 else math.nan, "cuts": cuts}


def _sd(reps) -> float:
    r = np.asarray(reps, float)
    r = r[np.isfinite(r)]
    return float(r.std(ddof=1)) if r.size > 1 else math.nan


def markdown(groups: dict[str, dict], compares: list[tuple[str, str]], command: str) -> str:
    out = ["# The tail exponent alpha of run ensembles", "",
           f"Written by `{command}`.", "",
           "Pooled: every run's steady exit intervals in one fit, x_min chosen by the KS scan, ± the standard "
           "deviation of 1000 refits of resampled runs (x_min re-chosen each time). Per run: each run's own "
           "fit, mean ± standard error, and the range.", "",
           "| group | runs | intervals | pooled α ± bootstrap | x_min | tail | per-run α: mean ± SE | range |",
           "|---|---|---|---|---|---|---|---|"]
    for label, g in groups.items():
        pr = g["per_run"][np.isfinite(g["per_run"])]
        out.append(f"| {label} | {g['n_runs']} | {g['n_intervals']} | {g['alpha']:.3f} ± {g['sd']:.3f} | "
                   f"{g['xmin']:.4g} | {g['n_tail']} | {g['per_run_mean']:.3f} ± {g['per_run_se']:.3f} | "
                   f"{pr.min():.2f} to {pr.max():.2f} |")
    out += ["", "α at fixed lower cuts (x_min at a percentile of the pooled intervals), ± the whole-run "
            "bootstrap's standard deviation:", "",
            "| group | " + " | ".join(f"x_min at P{q}" for q in QUANTILES) + " |",
            "|---|" + "---|" * len(QUANTILES)]
    for label, g in groups.items():
        cells = [f"{c['alpha']:.2f} ± {c['sd']:.2f} (x_min {c['xmin']:.3g}, n {c['n_tail']})"
                 for c in g["cuts"].values()]
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    if compares:
        out += ["", "Differences, α(A) − α(B) ± the combined bootstrap standard deviation (z = difference / sd):",
                "", "| A | B | KS-chosen cut | " + " | ".join(f"P{q}" for q in QUANTILES) + " |",
                "|---|---|---|" + "---|" * len(QUANTILES)]
        for a, b in compares:
            ga, gb = groups[a], groups[b]
            cells = [_diff(ga["alpha"], ga["sd"], gb["alpha"], gb["sd"])]
            cells += [_diff(ga["cuts"][q]["alpha"], ga["cuts"][q]["sd"], gb["cuts"][q]["alpha"], gb["cuts"][q]["sd"])
                      for q in QUANTILES]
            out.append(f"| {a} | {b} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def _diff(a, sa, b, sb) -> str:
    d, s = a - b, math.hypot(sa, sb)
    return f"{d:+.2f} ± {s:.2f} (z {d / s:+.1f})" if s > 0 else f"{d:+.2f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.studies.lowrate", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--group", action="append", required=True, metavar="LABEL=GLOB")
    ap.add_argument("--compare", nargs=2, action="append", default=[], metavar=("A", "B"))
    ap.add_argument("--markdown", type=Path, default=None)
    args = ap.parse_args(argv)
    groups = {}
    for spec in args.group:
        label, _, pattern = spec.rpartition("=")  # the label may hold "=", a run-file glob does not
        files = glob.glob(pattern)
        if not label or not files:
            ap.error(f"--group {spec!r}: write LABEL=GLOB, the glob matching run files (it matched none)")
        groups[label] = group_alpha(load_intervals(files))
    for a, b in args.compare:
        if a not in groups or b not in groups:
            ap.error(f"--compare {a} {b}: both must be group labels ({', '.join(groups)})")
    text = markdown(groups, [tuple(c) for c in args.compare], module_command("hopperflow.studies.lowrate", argv))
    if args.markdown:
        write_text_atomic(text, args.markdown)
    print(text, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
