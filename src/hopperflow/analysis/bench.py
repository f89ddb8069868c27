"""Benchmark one power-law fit with the x_min scan, ours against the ``powerlaw`` package.

    python -m hopperflow.analysis.bench [--n 100000] [--repeats 5] [--no-powerlaw]

Same data (a power law, alpha 2.5, x_min 1, with a uniform body below it)
for both; ours is the median of several runs after one warm-up (numba
compilation), the package's one run with a wide alpha range.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np

from .tails import fit_power_law, power_law_sample


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.analysis.bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-powerlaw", action="store_true")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    x = np.concatenate([power_law_sample(rng, 2.5, 1.0, int(0.9 * args.n)), rng.uniform(0.1, 1.0, args.n // 10)])
    fit_power_law(x[:1000])
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        f = fit_power_law(x)
        times.append(time.perf_counter() - t0)
    ours = statistics.median(times)
    print(f"hopperflow: n = {x.size}, alpha = {f['alpha']:.4f}, x_min = {f['xmin']:.4f}, "
          f"{ours:.3f} s (median of {args.repeats})")
    line = f"fitbench: n={x.size} hopperflow_s={ours:.3f}"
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
    print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
