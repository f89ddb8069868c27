"""Estimate a configuration's cost from measured benchmark files.

Model: a run costs c x N x steps core-seconds, with c (core-seconds per
droplet-step) measured from finished runs (Snakemake ``benchmark:`` files
and the runs' own step counts) and the step count of a planned run
estimated from its stop rules:
- compliance: (exits + transient_exits) / r / dt  (outflow at the imposed rate);
- fixed g: max_time / dt  (an upper bound: clogs or exits may stop it sooner).
Measured c comes from runs with one viscous scheme; ``viscous_factor``
rescales it for the other (the benchmark's exact/lagged ratio).  Runs that
took implicit (fast-forward) steps are left out of c, and planned runs with
fast-forward are costed at fixed step: an upper bound.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import xarray as xr
import yaml

from .params import load_params
from .sweeps import all_points, engine_config


def measured_cost_per_droplet_step(bench_dir, runs_dir) -> tuple[float, int, str]:
    """Median core-seconds per droplet-step over finished runs, the count, and the scheme used."""
    vals, schemes = [], set()
    for tsv in Path(bench_dir).rglob("*.tsv"):
        rel = tsv.relative_to(bench_dir).with_suffix(".nc")
        nc = Path(runs_dir) / rel
        if not nc.exists():
            continue
        with open(tsv) as f:
            row = next(csv.DictReader(f, delimiter="\t"))
        cpu = float(row.get("cpu_time") or 0.0) or float(row["s"])
        with xr.open_dataset(nc, engine="netcdf4") as ds:
            p = load_params(yaml.safe_load(ds.attrs["config"]))
            steps = int(ds.n_steps)
            jumped = float(ds.attrs.get("fastforward_jumped_time", 0.0))
        # short runs are dominated by start-up; fast-forwarded ones spent CPU on implicit steps,
        # which n_steps (explicit steps) does not count
        if steps > 1000 and jumped == 0.0:
            vals.append(cpu / (steps * p.droplets.n))
            schemes.add(p.integrator.viscous)
    if not vals:
        raise ValueError(f"no finished runs with benchmark files under {bench_dir} and {runs_dir}")
    vals.sort()
    return vals[len(vals) // 2], len(vals), ",".join(sorted(schemes))


def planned_steps(p) -> float:
    run, dt = p.run, p.integrator.dt
    if p.driving.mode == "compliance":
        return (run.exits + run.transient_exits) / p.driving.rate / dt
    return run.max_time / dt if math.isfinite(run.max_time) else math.inf


def estimate(cfg: dict, c: float, viscous_factor: float = 1.0) -> dict:
    total = 0.0
    rows = []
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        s = c * viscous_factor * p.droplets.n * planned_steps(p)
        rows.append((pt.name, s))
        total += s
    return {"core_hours": total / 3600.0, "runs": len(rows), "largest": sorted(rows, key=lambda r: -r[1])[:5]}
