"""Benchmark the wall time per exit against the flux, with and without fast-forward.

    python -m hopperflow.bench_exits [--n 150] [--exits 40] [--rates 1e-2 1e-4] [--repeats 3]

The compliance scene of the speed/accuracy study (w/d 1.4, s = 1e-4, RK4
dt = 0.1, viscous lagged) at each rate, from one settled packing: every run
starts at g = 0 and goes to ``--exits`` exits (the ramp from g = 0 included,
since fast-forward must cover it too), once with fixed steps and once with
fast-forward (``fastforward.enabled``, defaults otherwise).  Fixed-step runs
at rates below 1e-3 stop at ``--max-time`` instead (their cost per exit is
flat in time, so a part measures it).  Each run is repeated ``--repeats``
times (same seed: the same run, so only the timing varies) and the median
kept.  Prints wall seconds per exit and the ratios between rates, all
measured side by side in this process; the final line is
``bench_exits: <rate>:<ff|fixed>=<s per exit> ...``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from .engine import Engine
from .packing import make_packing
from .params import load_params
from .run import Run


def scene(n: int, rate: float, exits: int, ff: bool, max_time: float):
    return load_params({
        "droplets": {"n": n}, "hopper": {"exit_width": 1.4, "channel_width": 10.0 if n <= 200 else 20.0},
        "integrator": {"method": "rk4", "dt": 0.1, "viscous": "lagged"},
        "driving": {"mode": "compliance", "rate": rate, "stiffness": 1e-4},
        "run": {"exits": exits, "transient_exits": 0, "max_time": max_time, "seed": 1},
        "fastforward": {"enabled": ff},
    })


def wall_per_exit(p, pk) -> tuple[float, int, float]:
    run = Run(p, Engine(p, pk["pos"], pk["rad"], pk["ids"], np.random.default_rng([1, 1])))
    t0 = time.perf_counter()
    run.execute()
    wall = time.perf_counter() - t0
    k = len(run.rec.exit_time)
    return wall / max(k, 1), k, run.e.time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.bench_exits", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=150)
    ap.add_argument("--exits", type=int, default=40)
    ap.add_argument("--rates", type=float, nargs="+", default=[1e-2, 1e-4])
    ap.add_argument("--max-time", type=float, default=2e5, help="cap of fixed-step runs below r = 1e-3")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    pk = make_packing(scene(args.n, args.rates[0], args.exits, False, np.inf))
    # compile everything once, outside the timings
    wall_per_exit(scene(args.n, 1e-2, 2, True, 2e3), pk)
    res = {}
    print(f"{'rate':>8} {'mode':>6} {'exits':>6} {'sim time':>10} {'s/exit':>9}")
    for r in args.rates:
        for ff in (False, True):
            cap = args.max_time if (r < 1e-3 and not ff) else np.inf
            p = scene(args.n, r, args.exits, ff, cap)
            timed = [wall_per_exit(p, pk) for _ in range(args.repeats)]
            s = statistics.median(x[0] for x in timed)
            _, k, t = timed[0]
            res[(r, ff)] = s
            print(f"{r:>8g} {'ff' if ff else 'fixed':>6} {k:>6d} {t:>10.4g} {s:>9.4f}")
    hi, lo = max(args.rates), min(args.rates)
    for ff in (False, True):
        print(f"{'ff' if ff else 'fixed'}: s/exit at r = {lo:g} is {res[(lo, ff)] / res[(hi, ff)]:.1f} x that at "
              f"r = {hi:g}")
    print("bench_exits: " + " ".join(f"{r:g}:{'ff' if ff else 'fixed'}={s:.4f}" for (r, ff), s in res.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
