"""Benchmark the CPU time per exit against the flux: fixed or fast-forward, fixed or adaptive steps.

    python -m hopperflow.bench_exits [--n 150] [--exits 40] [--rates 1e-2 1e-4] [--g 0.002]
                                     [--ff off on] [--steps fixed] [--error-tol 1e-3]
                                     [--solver jacobi ilu_reuse] [--seeds 1] [--repeats 3]

The compliance scene of the speed/accuracy study (w/d 1.4, s = 1e-4, RK4
with dt = 0.1, viscous lagged) at each rate, and the fixed-g scene at each
``--g``, all from one settled packing: a compliance run starts at g = 0 and
goes to ``--exits`` exits (the ramp from g = 0 included, since
fast-forward must cover it too); a fixed-g run goes to ``--exits`` exits,
its clogs cleared by the clog rule as in the study.  Each runs once per
combination of ``--ff`` (fast-forward off or on) and ``--steps`` (fixed
dt = 0.1, or adaptive with ``--error-tol``) and, with fast-forward, of
``--solver`` (the implicit steps' linear solver: ``jacobi``, today's block
Jacobi with a list built for each try, or ``ilu_reuse``, the incomplete
factorization with the list kept while it holds).  Runs without fast-forward at
rates below 1e-3 stop at ``--max-time`` instead (their cost per exit is flat
in time, so a part measures it).  Each run is repeated ``--repeats`` times
(same seed: the same run, so only the timing varies) and the median of the
process's CPU time kept.  With ``--seeds k`` each setting runs seeds 1..k
(replacement droplets drawn differently: k trajectories from the packing)
and its cost is their CPU over all their exits; one trajectory's cost per
exit is a single sample, and two settings that change only the rounding
follow different trajectories.  Prints CPU seconds per exit, the ratios
between rates and between step modes, all measured side by side in this
process; the final line is ``bench_exits: <scene>:<ff|fixed>[:adaptive][:ilu_reuse]=<s per exit> ...``.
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

# the implicit steps' linear solver: fastforward.preconditioner and fastforward.reuse_list
SOLVERS = {"jacobi": {"preconditioner": "jacobi", "reuse_list": False},
           "ilu_reuse": {"preconditioner": "ilu", "reuse_list": True}}


def scene(n: int, rate: float | None, exits: int, ff: bool, max_time: float, g: float | None = None,
          step: str = "fixed", error_tol: float | None = None, solver: str = "jacobi", seed: int = 1):
    """The benchmark's parameters: compliance at ``rate``, or fixed ``g``."""
    drive = ({"mode": "fixed", "g": g} if g is not None else {"mode": "compliance", "rate": rate, "stiffness": 1e-4})
    integ = {"method": "rk4", "dt": 0.1, "viscous": "lagged", "step": step}
    if step == "adaptive" and error_tol is not None:
        integ["error_tol"] = error_tol
    return load_params({
        "droplets": {"n": n}, "hopper": {"exit_width": 1.4, "channel_width": 10.0 if n <= 200 else 20.0},
        "integrator": integ, "driving": drive,
        "run": {"exits": exits, "transient_exits": 0, "max_time": max_time, "seed": seed},
        "fastforward": {"enabled": ff, **SOLVERS[solver]},
    })


def cpu_per_exit(p, pk) -> tuple[float, int, float]:
    """(CPU seconds per exit, exits, simulated time) of one run from the packing (its seed: ``run.seed``)."""
    run = Run(p, Engine(p, pk["pos"], pk["rad"], pk["ids"], np.random.default_rng([p.run.seed, 1])))
    t0 = time.process_time()
    run.execute()
    cpu = time.process_time() - t0
    k = len(run.rec.exit_time)
    return cpu / max(k, 1), k, run.e.time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.bench_exits", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=150)
    ap.add_argument("--exits", type=int, default=40)
    ap.add_argument("--rates", type=float, nargs="*", default=[1e-2, 1e-4])
    ap.add_argument("--g", type=float, nargs="*", default=[], help="fixed-g scenes")
    ap.add_argument("--ff", choices=("off", "on"), nargs="+", default=["off", "on"])
    ap.add_argument("--steps", choices=("fixed", "adaptive"), nargs="+", default=["fixed"])
    ap.add_argument("--error-tol", type=float, default=None, help="adaptive steps' integrator.error_tol")
    ap.add_argument("--solver", choices=tuple(SOLVERS), nargs="+", default=["jacobi"],
                    help="the implicit steps' linear solver (fast-forward runs only)")
    ap.add_argument("--max-time", type=float, default=2e5, help="cap of runs without fast-forward below r = 1e-3")
    ap.add_argument("--seeds", type=int, default=1, help="seeds 1..k per setting, their CPU over their exits")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    scenes = [(f"{r:g}", r, None) for r in args.rates] + [(f"g{g:g}", None, g) for g in args.g]
    if not scenes:
        ap.error("give at least one of --rates and --g")
    pk = make_packing(scene(args.n, 1e-2, args.exits, False, np.inf))
    # compile everything once, outside the timings
    for step in args.steps:
        for solver in args.solver:
            cpu_per_exit(scene(args.n, 1e-2, 2, True, 2e3, step=step, solver=solver), pk)
    res = {}
    print(f"{'scene':>8} {'ff':>6} {'steps':>9} {'solver':>10} {'exits':>6} {'sim time':>10} {'cpu s/exit':>11}")
    for label, r, g in scenes:
        for ff in (m == "on" for m in args.ff):
            for step in args.steps:
                for solver in (args.solver if ff else ["jacobi"]):
                    cap = args.max_time if (r is not None and r < 1e-3 and not ff) else np.inf
                    cpu, k, t = 0.0, 0, 0.0
                    for seed in range(1, args.seeds + 1):
                        p = scene(args.n, r, args.exits, ff, cap, g=g, step=step, error_tol=args.error_tol,
                                  solver=solver, seed=seed)
                        timed = [cpu_per_exit(p, pk) for _ in range(args.repeats)]
                        _, ki, ti = timed[0]
                        cpu += statistics.median(x[0] for x in timed) * max(ki, 1)
                        k += ki
                        t += ti
                    s = cpu / max(k, 1)
                    key = (f"{label}:{'ff' if ff else 'fixed'}" + (":adaptive" if step == "adaptive" else "")
                           + (f":{solver}" if solver != "jacobi" else ""))
                    res[key] = s
                    print(f"{label:>8} {'on' if ff else 'off':>6} {step:>9} {solver:>10} {k:>6d} {t:>10.4g} "
                          f"{s:>11.4f}", flush=True)
    rates = sorted(args.rates)
    if len(rates) > 1:
        lo, hi = f"{rates[0]:g}", f"{rates[-1]:g}"
        for key in [k for k in res if k.startswith(hi + ":")]:
            tail = key[len(hi):]
            print(f"{tail[1:]}: s/exit at r = {lo} is {res[lo + tail] / res[key]:.1f} x that at r = {hi}")
    # each setting against today's (fixed steps, block Jacobi) in the same scene and fast-forward mode
    for key in res:
        base = key.split(":adaptive")[0].split(":ilu_reuse")[0]
        if key != base and base in res:
            print(f"{base}: today's / {key[len(base) + 1:]} = {res[base] / res[key]:.2f}")
    print("bench_exits: " + " ".join(f"{k}={s:.4f}" for k, s in res.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
