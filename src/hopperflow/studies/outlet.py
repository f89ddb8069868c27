"""The outlet as a modelling choice, measured (docs/model.md, "Geometry").

    python -m hopperflow.studies.outlet drain  [--seeds 3] [--markdown FILE]
    python -m hopperflow.studies.outlet scenes [--seeds 4] [--markdown FILE]

``drain``: the draining discharge of the original code's test (300 droplets,
fixed g = 0.1, w/d = 4, a 10 d channel, inverse walls, no replacement, packed
at the run's own g until every speed is below 0.01 g, as that code does),
with no outlet, a 5 d outlet without walls and a 5 d outlet with walls.
Droplets left are counted by removal, as the original code counts them (it
deletes droplets at the outlet's end): the discharge rate in a window is the
droplets removed in it over the time they took.

``scenes``: the paper scenes' observables with and without the original
code's outlet (5 d, walls), at the default config's engine (150 droplets,
10 d channel, RK4 dt 0.1 lagged, fast-forward), w/d 1.4: <g> at r = 1e-3 and
1e-2 (s = 1e-4) and P_clog at fixed g = 0.005, each over ``--seeds`` runs,
with the difference and its standard error.

Each mode prints a Markdown table (and writes it to ``--markdown``).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from ..analysis import observables as obs
from ..output import run_dataset
from ..packing import make_packing
from ..params import load_params
from ..run import make_run

OUTLETS = {  # name -> hopper keys
    "none": {"outlet_length": 0.0, "outlet_walls": False},
    "outlet 5 d, open": {"outlet_length": 5.0, "outlet_walls": False},
    "outlet 5 d, walls": {"outlet_length": 5.0, "outlet_walls": True},
}
DRAIN_G = 0.1
DRAIN_N = 300
DRAIN_WINDOWS = (300, 250, 200, 150, 100, 50)  # droplets left at the window edges


def drain_params(seed: int, outlet: dict, n: int = DRAIN_N):
    return load_params({
        "droplets": {"n": n},
        "hopper": {"exit_width": 4.0, "channel_width": 10.0, "wall_force": "inverse", **outlet},
        "integrator": {"method": "rk4", "dt": 0.1, "viscous": "lagged"},
        "driving": {"mode": "fixed", "g": DRAIN_G},
        "packing": {"g": DRAIN_G, "v_settle": 0.01 * DRAIN_G, "max_time": 2.0e4},
        "run": {"seed": seed, "replace": False, "exits": math.inf, "transient_exits": 0, "max_time": 2.0e4,
                "sample_dt": 10.0},
    })


def drain(seeds: int) -> tuple[str, dict]:
    rates = {name: [] for name in OUTLETS}
    clogged = {name: 0 for name in OUTLETS}
    for seed in range(1, seeds + 1):
        pk = make_packing(drain_params(seed, OUTLETS["none"]))  # the outlet keys do not change a packing
        for name, outlet in OUTLETS.items():
            run = make_run(drain_params(seed, outlet), pk)
            run.execute()
            clogged[name] += run.stop_reason == "clogged"
            rates[name].append(obs.discharge_rates(run_dataset(run), DRAIN_N, DRAIN_WINDOWS))
    head = " | ".join(f"{a} to {b} left" for a, b in zip(DRAIN_WINDOWS, DRAIN_WINDOWS[1:]))
    lines = [f"| outlet | {head} | clogged runs |", "|---" * (len(DRAIN_WINDOWS) + 1) + "|"]
    base = np.array(rates["none"])
    for name, r in rates.items():
        r = np.array(r)
        cells = []
        for k in range(r.shape[1]):
            m, se = _mean_se(r[:, k])
            ratio = np.nanmean(r[:, k] / base[:, k])
            cells.append(f"{m:.4g} ± {se:.2g} ({ratio:.2f}×)")
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {clogged[name]} of {seeds} |")
    return "\n".join(lines), {k: np.array(v) for k, v in rates.items()}


def _mean_se(x) -> tuple[float, float]:
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return math.nan, math.nan
    return float(x.mean()), float(x.std(ddof=1) / math.sqrt(x.size)) if x.size > 1 else math.nan


SCENE_ENGINE = {
    "droplets": {"n": 150}, "hopper": {"exit_width": 1.4, "channel_width": 10.0},
    "integrator": {"method": "rk4", "dt": 0.1, "viscous": "lagged"}, "fastforward": {"enabled": True},
    "clog": {"quiet_time": 100.0, "v_max": 1.0e-5}, "packing": {"max_time": 1.0e4},
    "run": {"sample_dt": 10.0, "transient_window": 30, "transient_tol": 0.25},
}
SCENE_POINTS = {  # observable -> driving and stop rules (the default config's)
    "<g>, r = 1e-3": ({"mode": "compliance", "rate": 1e-3, "stiffness": 1e-4},
                      {"exits": 150, "transient_exits": 50, "max_time": 1e6}),
    "<g>, r = 1e-2": ({"mode": "compliance", "rate": 1e-2, "stiffness": 1e-4},
                      {"exits": 150, "transient_exits": 50, "max_time": 1e6}),
    "P_clog, g = 0.005": ({"mode": "fixed", "g": 0.005},
                          {"exits": 300, "transient_exits": 20, "clogs": 25, "max_time": 5e4}),
}


def _observable(run) -> float:
    """P_clog (fixed g) or <g> (compliance) of one finished run, read as the figures read it."""
    ds = run_dataset(run)
    return obs.p_clog_run(ds) if run.fixed else obs.g_stats(ds)["mean"]


def scenes(seeds: int, on_row=None) -> str:
    """The table; ``on_row(table so far)`` after each observable (a long study keeps its partial results)."""
    lines = ["| observable | no outlet | outlet 5 d, walls | difference | difference / SE | CPU s |",
             "|---|---|---|---|---|---|"]
    for label, (driving, stops) in SCENE_POINTS.items():
        vals = {"none": [], "outlet 5 d, walls": []}
        t0 = time.process_time()
        for seed in range(1, seeds + 1):
            base = {**SCENE_ENGINE, "driving": driving, "run": {**SCENE_ENGINE["run"], **stops, "seed": seed}}
            pk = make_packing(load_params(base))
            for name in vals:
                cfg = {**base, "hopper": {**base["hopper"], **OUTLETS[name]}}
                run = make_run(load_params(cfg), pk)
                run.execute()
                vals[name].append(_observable(run))
        a, b = (np.array(v) for v in vals.values())
        (ma, sa), (mb, sb) = _mean_se(a), _mean_se(b)
        d, sd = _mean_se(b - a)  # paired by seed: same packing
        z = f"{d / sd:+.2f}" if sd > 0 else "—"  # no spread at all (no clog in any run: P_clog 0 on both sides)
        lines.append(f"| {label} | {ma:.4g} ± {sa:.2g} | {mb:.4g} ± {sb:.2g} | {d:+.3g} ± {sd:.2g} | "
                     f"{z} | {time.process_time() - t0:.0f} |")
        if on_row:
            on_row("\n".join(lines))
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.studies.outlet", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=("drain", "scenes"))
    ap.add_argument("--seeds", type=int, default=None, help="runs per variant (drain 3, scenes 4)")
    ap.add_argument("--markdown", help="also write the table to this file")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    if args.mode == "drain":
        seeds = args.seeds or 3
        table, _ = drain(seeds)
        what = (f"Draining discharge rate (droplets per time unit; mean ± SE over {seeds} seeds, and the ratio "
                f"to no outlet, seed by seed), {DRAIN_N} droplets, g = {DRAIN_G}, w/d 4, inverse walls, counted "
                "by removal as the original code counts them. The first window also holds the time the first "
                "droplets take to cross the outlet (removed at x = 5 d instead of once wholly past x = 0): "
                "its ratio is mostly that delay, not a slower discharge; the later windows are rates")
    else:
        seeds = args.seeds or 4
        what = (f"Paper-scene observables without and with the original code's outlet (mean ± SE over {seeds} "
                "seeds, paired by packing), 150 droplets, w/d 1.4, s = 1e-4")

        def partial(t):
            if args.markdown:
                Path(args.markdown).write_text(f"{what} (partial: the study is still running).\n\n{t}\n")

        table = scenes(seeds, partial)
    cmd = "python -m hopperflow.studies.outlet " + " ".join(argv if argv is not None else sys.argv[1:])
    text = f"{what}.\n\n{table}\n\n`{cmd}`: {time.perf_counter() - t0:.0f} s wall.\n"
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
