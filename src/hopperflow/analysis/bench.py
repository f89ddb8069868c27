"""Benchmark the power-law fits: the pruned x_min scan against the original full scan (and ``powerlaw``).

    python -m hopperflow.analysis.bench [--n 100000] [--repeats 5] [--no-powerlaw]   # one x_min scan
    python -m hopperflow.analysis.bench --mode fit [--n 100000] [--repeats 3]        # hopperflow fit's default

Same data (a power law, alpha 2.5, x_min 1, with a uniform body below it)
for every method.  ``scan`` times one fit with the x_min scan: the pruned
scan (used), the original full scan (``xmin.exact_full_scan``) and the
``powerlaw`` package (one run, wide alpha range).  ``fit`` times
``fit_intervals`` with ``hopperflow fit``'s defaults (100 bootstrap
resamples, 100 goodness-of-fit sets, 1000 candidates, seed 0) with the
original full scan and with the pruned one, in the same process, and checks
that both give the same result.  Times are medians of ``--repeats`` runs
after one warm-up (numba compilation).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
import warnings

import numpy as np

from .resampling import power_law_sample
from .tails import fit_intervals, fit_power_law
from .xmin import exact_full_scan


def _median_time(f, repeats: int):
    """(median seconds, last result) of f() over repeats runs."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def same_result(a, b) -> bool:
    """Equal results, NaN equal to NaN (numbers compared exactly: the scans must agree bit for bit)."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same_result(a[k], b[k]) for k in a)
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    return a == b


def _scan_mode(x, args) -> str:
    fit_power_law(x[:1000])
    exact_full_scan(x[:1000])
    ours, f = _median_time(lambda: fit_power_law(x), args.repeats)
    full, g = _median_time(lambda: exact_full_scan(x), args.repeats)
    print(f"hopperflow (pruned scan): n = {x.size}, alpha = {f['alpha']:.4f}, x_min = {f['xmin']:.4f}, "
          f"{ours:.3f} s (median of {args.repeats})")
    print(f"hopperflow (full scan):   same result: {same_result(f, g)}, {full:.3f} s (median of {args.repeats})")
    line = f"fitbench: n={x.size} hopperflow_s={ours:.3f} full_scan_s={full:.3f}"
    if not args.no_powerlaw:
        import powerlaw

        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = powerlaw.Fit(x, parameter_ranges={"alpha": [1.0, 20.0]}, verbose=False)
            a = ref.power_law.alpha
        dt = time.perf_counter() - t0
        print(f"powerlaw {powerlaw.__version__}: alpha = {a:.4f}, x_min = {ref.xmin:.4f}, {dt:.1f} s (one run)")
        line += f" powerlaw_s={dt:.1f}"
    return line


def _fit_mode(x, args) -> str:
    opts = {"bootstrap": args.bootstrap, "gof": args.gof, "max_candidates": 1000}
    for method in ("full", "pruned"):  # warm-up: compile every kernel
        fit_intervals(x[:2000], rng=np.random.default_rng(0), bootstrap=2, gof=2, method=method)
    res, times = {}, {}
    for method in ("full", "pruned"):
        times[method], res[method] = _median_time(
            lambda m=method: fit_intervals(x, rng=np.random.default_rng(0), method=m, **opts), args.repeats)
        r = res[method]
        print(f"{method:>6} scan: n = {x.size}, bootstrap {args.bootstrap}, gof {args.gof}: {times[method]:.2f} s "
              f"(median of {args.repeats}); alpha = {r['alpha']:.6f} +- {r.get('alpha_boot_std', math.nan):.6f}, "
              f"x_min = {r['xmin']:.6f}, gof p = {r.get('gof_p', math.nan):.2f}, class {r['class']}")
    single, _ = _median_time(lambda: fit_intervals(x), args.repeats)
    same = same_result(res["full"], res["pruned"])
    print(f"same result: {same}; speed-up {times['full'] / times['pruned']:.1f}x; "
          f"one fit without resampling {single:.3f} s")
    return (f"fitbench: mode=fit n={x.size} bootstrap={args.bootstrap} gof={args.gof} full_s={times['full']:.2f} "
            f"pruned_s={times['pruned']:.2f} single_s={single:.3f} same={same}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.analysis.bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mode", choices=("scan", "fit"), default="scan")
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, help="runs per timing (default 5 for scan, 3 for fit)")
    ap.add_argument("--bootstrap", type=int, default=100, help="fit mode: bootstrap resamples")
    ap.add_argument("--gof", type=int, default=100, help="fit mode: goodness-of-fit sets")
    ap.add_argument("--no-powerlaw", action="store_true", help="scan mode: leave out the powerlaw package")
    args = ap.parse_args(argv)
    args.repeats = args.repeats or (5 if args.mode == "scan" else 3)
    rng = np.random.default_rng(0)
    x = np.concatenate([power_law_sample(rng, 2.5, 1.0, int(0.9 * args.n)), rng.uniform(0.1, 1.0, args.n // 10)])
    print((_scan_mode if args.mode == "scan" else _fit_mode)(x, args))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
