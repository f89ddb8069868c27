"""Benchmark one RK4 step for N = 500 droplets in steady flow.

    python -m hopperflow.bench [--repeats 7] [--steps 1000]

For g = 0.01 and g = 0.001 (fixed g, default hopper): settle a packing, let
it flow, then time RK4 steps from the same flowing state with the numba
kernels (viscous ``lagged`` and ``exact``) and with the plain numpy/scipy
reference (reference.py: dense distance arrays, sparse direct solve), all in
this process.  Prints a table of medians and one final line
``bench: lagged_us=<x> exact_us=<y> numpy_us=<z>`` (medians over both g).
Timings are wall-clock on whatever else the machine is doing: compare ratios
from one run, not numbers across machines.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import numpy as np

from . import reference
from .engine import Engine
from .packing import make_packing
from .params import load_params

FLOW_TIME = 1000.0  # time units of flow before timing, from the settled start


def flowing_state(g: float, seed: int = 1):
    p = load_params({"driving": {"mode": "fixed", "g": g}, "run": {"seed": seed}, "integrator": {"viscous": "lagged"}})
    pk = make_packing(p)
    e = Engine(p, pk["pos"], pk["rad"], pk["ids"], np.random.default_rng([seed, 1]))
    e.advance(int(FLOW_TIME / p.integrator.dt))
    return p, e.state()


def time_kernel(p, state, viscous: str, steps: int, repeats: int) -> list[float]:
    q = p.replace({"integrator.viscous": viscous})
    out = []
    for _ in range(repeats + 1):  # the first repeat warms caches and the solver guesses
        st = copy.deepcopy(state)
        e = Engine(q, st["pos"], st["rad"], st["ids"], np.random.default_rng(0))
        e.restore(st)
        e.advance(10)
        t0 = time.perf_counter()
        e.advance(steps)
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return out[1:]


def time_numpy(p, state, steps: int, repeats: int) -> list[float]:
    from .hopper import Hopper

    hop = Hopper.from_params(p)
    out = []
    for _ in range(repeats):
        pos = state["pos"].copy()
        t0 = time.perf_counter()
        for k in range(steps):
            pos = reference.rk4_step(pos, state["rad"], 0.0, p.integrator.dt, p, hop)
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--steps", type=int, default=1000, help="kernel steps per repeat")
    ap.add_argument("--numpy-steps", type=int, default=5, help="reference steps per repeat")
    args = ap.parse_args(argv)
    rows = []
    allv = {"lagged": [], "exact": [], "numpy": []}
    for g in (0.01, 0.001):
        p, st = flowing_state(g)
        res = {
            "lagged": time_kernel(p, st, "lagged", args.steps, args.repeats),
            "exact": time_kernel(p, st, "exact", args.steps, args.repeats),
            "numpy": time_numpy(p, st, args.numpy_steps, max(3, args.repeats // 2)),
        }
        for k, v in res.items():
            allv[k] += v
        rows.append((g, {k: statistics.median(v) for k, v in res.items()}))
    print(f"{'g':>7} {'lagged_us':>10} {'exact_us':>10} {'numpy_us':>10} {'exact/lagged':>13} "
          f"{'numpy/lagged':>13} {'numpy/exact':>12}")
    for g, m in rows:
        print(f"{g:>7g} {m['lagged']:>10.1f} {m['exact']:>10.1f} {m['numpy']:>10.0f} "
              f"{m['exact'] / m['lagged']:>13.2f} {m['numpy'] / m['lagged']:>13.0f} {m['numpy'] / m['exact']:>12.0f}")
    med = {k: statistics.median(v) for k, v in allv.items()}
    print(f"bench: lagged_us={med['lagged']:.1f} exact_us={med['exact']:.1f} numpy_us={med['numpy']:.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
