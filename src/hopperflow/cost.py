"""Estimate a configuration's cost from measured benchmark files.

Model: a run costs c x N x steps core-seconds, with c (core-seconds per
droplet-step) measured from finished runs (Snakemake ``benchmark:`` files
and the runs' own step counts) and the step count of a planned run
estimated from its stop rules:
- compliance: (exits + transient_exits) / r / dt  (outflow at the imposed rate);
- fixed g: max_time / dt  (an upper bound: clogs or exits may stop it sooner).
Measured c comes from runs with one viscous scheme; ``viscous_factor``
rescales it for the other (the benchmark's exact/lagged ratio).  Runs that
took implicit (fast-forward) steps are left out of c.

With fast-forward a compliance run's cost follows its exits, not its
simulated time, so a planned one is costed per exit instead: e(r) x N x
(exits + transient_exits), e(r) the median core-seconds per droplet-exit of
the measured fast-forward compliance runs at rate r with the config's kind
of steps (integrator.step: fixed or adaptive; linear in log r between
measured rates, the nearest one beyond them), never more than its
fixed-step cost.  Adaptive steps have no step count to plan, so c comes
from fixed-step runs only, and an adaptive run without a per-exit or
per-point measurement is costed at fixed step, an upper bound.  Fixed-g runs stay at fixed step up to max_time, an upper
bound: their flowing stretches get no fast-forward.

A planned run whose parameters equal a measured run's but for the seed (and
the checkpoint interval) is costed at the median measured CPU of those runs
instead: the estimate for more seeds of a finished config is then its own
measurement, which no per-step or per-exit model matches (fixed-g runs stop
at their clog or exit counts long before max_time; flux at fixed g depends
on the column above the exit, so it does not carry over between
geometries).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

from .analysis import observables as obs
from .params import fixed_steps, load_params
from .runfile import bench_cpu, open_run, run_config
from .sweeps import all_points, engine_config


def measured_runs(bench_dir, runs_dir) -> list[dict]:
    """Every finished run with a benchmark file: CPU seconds, parameters, steps, exits, jumped time."""
    out = []
    for tsv in sorted(Path(bench_dir).rglob("*.tsv")):
        nc = Path(runs_dir) / tsv.relative_to(bench_dir).with_suffix(".nc")
        if not nc.exists():
            continue
        with open_run(nc, lazy=True) as ds:
            out.append({"cpu": bench_cpu(tsv),
                        "p": load_params(run_config(ds)), "steps": int(ds.n_steps),
                        "exits": obs.clog_counts(ds)[1], "time": float(ds.final_time),
                        "clogs": obs.clog_counts(ds)[0],
                        "jumped": float(ds.attrs.get("fastforward_jumped_time", 0.0))})
    return out


EXACT_OVER_LAGGED = 3.7  # python -m hopperflow.bench, N = 500: 185.7 / 50.8 us (docs/performance.md)

# parameters that leave the expected cost of a run unchanged
SAME_POINT_EXCLUDE = ("run.seed", "run.checkpoint_every_s")


def point_key(p) -> str:
    """Identity of a parameter point for costing: its digest without the seed."""
    return p.digest(exclude=SAME_POINT_EXCLUDE)


def measured_cost_by_point(runs) -> dict[str, float]:
    """Median CPU seconds of the measured runs of each parameter point (all seeds together)."""
    by = {}
    for r in runs:
        by.setdefault(point_key(r["p"]), []).append(r["cpu"])
    return {k: _median(v) for k, v in by.items()}


def _median(vals):
    vals = sorted(vals)
    return vals[len(vals) // 2]


# ...and the stop rules too: a fixed-g run's cost per simulated time, flux and clog rate do not depend on them
STOPS_EXCLUDE = SAME_POINT_EXCLUDE + ("run.exits", "run.transient_exits", "run.clogs", "run.max_time")


def point_rates(runs) -> dict[str, dict]:
    """Fixed-g runs by point (stop rules and seed aside): median CPU per simulated time, flux and clog rate."""
    by: dict[str, list] = {}
    for r in runs:
        if r["p"].driving.mode == "fixed" and r["time"] > 0:
            by.setdefault(r["p"].digest(exclude=STOPS_EXCLUDE), []).append(r)
    return {k: {"cpu_per_time": _median([r["cpu"] / r["time"] for r in v]),
                "flux": _median([r["exits"] / r["time"] for r in v]),
                "clog_rate": _median([r["clogs"] / r["time"] for r in v])} for k, v in by.items()}


def planned_time(p, rates: dict) -> float:
    """A fixed-g run's expected length: the first of max_time, its exits at the measured flux and its clogs at
    the measured clog rate."""
    run = p.run
    t = [run.max_time]
    if rates["flux"] > 0:
        t.append((run.exits + run.transient_exits) / rates["flux"])
    if rates["clog_rate"] > 0:
        t.append(run.clogs / rates["clog_rate"])
    return min(t)


def step_mode_factor(runs) -> float | None:
    """Median ratio of adaptive to fixed-step CPU per simulated time over the fixed-g points measured both ways."""
    fixed, adaptive = {}, {}
    for r in runs:
        p = r["p"]
        if p.driving.mode != "fixed" or r["time"] <= 0:
            continue
        key = fixed_steps(p).digest(exclude=STOPS_EXCLUDE)
        (adaptive if p.integrator.step == "adaptive" else fixed).setdefault(key, []).append(r["cpu"] / r["time"])
    ratios = [_median(adaptive[k]) / _median(fixed[k]) for k in adaptive if k in fixed]
    return _median(ratios) if ratios else None


def measured_cost_per_droplet_step(bench_dir, runs_dir, runs=None) -> tuple[float, int, str]:
    """Median core-seconds per droplet-step over finished runs, the count, and the scheme used."""
    vals, schemes = [], set()
    for r in measured_runs(bench_dir, runs_dir) if runs is None else runs:
        # short runs are dominated by start-up; fast-forwarded ones spent CPU on implicit steps,
        # which n_steps (explicit steps) does not count; adaptive ones on their error estimates
        if r["steps"] > 1000 and r["jumped"] == 0.0 and r["p"].integrator.step == "fixed":
            vals.append(r["cpu"] / (r["steps"] * r["p"].droplets.n))
            schemes.add(r["p"].integrator.viscous)
    if not vals:
        raise ValueError(f"no finished runs with benchmark files under {bench_dir} and {runs_dir}")
    return _median(vals), len(vals), ",".join(sorted(schemes))


def measured_cost_per_droplet_exit(runs, step: str = "fixed", viscous: str | None = None) -> dict[float, float]:
    """Fast-forward compliance runs with ``step`` steps (integrator.step), and the ``viscous`` scheme if given:
    median core-seconds per droplet-exit, by rate."""
    by = {}
    for r in runs:
        p = r["p"]
        if (p.driving.mode == "compliance" and p.fastforward.enabled and r["exits"] > 0
                and p.integrator.step == step and viscous in (None, p.integrator.viscous)):
            by.setdefault(float(p.driving.rate), []).append(r["cpu"] / (r["exits"] * p.droplets.n))
    return {rate: _median(v) for rate, v in sorted(by.items())}


def per_exit_at(per_exit: dict[float, float], rate: float) -> float:
    """e(r): linear in log r between the measured rates, the nearest measured value beyond them."""
    rates = sorted(per_exit)
    if rate <= rates[0]:
        return per_exit[rates[0]]
    if rate >= rates[-1]:
        return per_exit[rates[-1]]
    for lo, hi in itertools.pairwise(rates):
        if lo <= rate <= hi:
            w = (math.log(rate) - math.log(lo)) / (math.log(hi) - math.log(lo))
            return (1 - w) * per_exit[lo] + w * per_exit[hi]
    raise AssertionError("unreachable")


def planned_steps(p) -> float:
    run, dt = p.run, p.integrator.dt
    if p.driving.mode == "compliance":
        return (run.exits + run.transient_exits) / p.driving.rate / dt
    return run.max_time / dt if math.isfinite(run.max_time) else math.inf


def _other(scheme: str) -> str:
    return "lagged" if scheme == "exact" else "exact"


def _scaled(table: dict, key, viscous: str, exact_over_lagged: float):
    """``table[key + (viscous,)]``, else the other scheme's entry scaled by the exact/lagged ratio; None if
    neither was measured."""
    if key + (viscous,) in table:
        return table[key + (viscous,)], 1.0
    if key + (_other(viscous),) in table:
        return table[key + (_other(viscous),)], exact_over_lagged if viscous == "exact" else 1.0 / exact_over_lagged
    return None, 1.0


def estimate(cfg: dict, c, viscous_factor: float = EXACT_OVER_LAGGED, per_exit: dict | None = None,
             by_point: dict | None = None, runs: list | None = None, scheme: str | None = None) -> dict:
    """Core-hours of every simulation of ``cfg``, each point with its own merged engine (a scene's override
    included). ``c`` is the cost per droplet-step by viscous scheme ({"lagged": c}), or one number measured
    with ``scheme`` (None: taken for every point's own); a point whose scheme was not measured takes the other
    one's times ``viscous_factor``, the exact/lagged cost ratio (or its inverse). ``per_exit``
    ((integrator.step, viscous) -> rate -> core-s per droplet-exit) costs the fast-forward compliance runs by
    their exits, each with the measurements of its own kind of step, its scheme's or the other's scaled
    likewise; ``by_point`` (point_key -> CPU s, from
    measured_cost_by_point) costs the points already measured with another seed; ``runs``
    (measured_runs) costs fixed-g runs measured at the same point with other stop rules by their
    expected length (planned_time), and with fixed steps only, for a config with adaptive steps,
    times the adaptive/fixed factor measured where both were (step_mode_factor)."""
    total = 0.0
    rows = []
    n_measured = n_timed = 0
    rates = point_rates(runs) if runs else {}
    factor = step_mode_factor(runs) if runs else None
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        measured = by_point.get(point_key(p)) if by_point else None
        timed = None
        if measured is None and p.driving.mode == "fixed" and rates:
            own = rates.get(p.digest(exclude=STOPS_EXCLUDE))
            if own is not None:
                timed = own["cpu_per_time"] * planned_time(p, own)
            elif p.integrator.step == "adaptive" and factor is not None:
                base = rates.get(fixed_steps(p).digest(exclude=STOPS_EXCLUDE))
                if base is not None:
                    timed = factor * base["cpu_per_time"] * planned_time(p, base)
        if measured is not None:
            s = measured
            n_measured += 1
        elif timed is not None:
            s = timed
            n_timed += 1
        else:
            v = p.integrator.viscous
            cs = c if isinstance(c, dict) else {scheme or v: c}
            c_p, f = _scaled({(k,): x for k, x in cs.items()}, (), v, viscous_factor)
            s = c_p * f * p.droplets.n * planned_steps(p)
            own, f = _scaled(per_exit or {}, (p.integrator.step,), v, viscous_factor)
            if own and p.driving.mode == "compliance" and p.fastforward.enabled:
                exits = p.run.exits + p.run.transient_exits
                s = min(s, per_exit_at(own, p.driving.rate) * f * p.droplets.n * exits)
        rows.append((pt.name, s))
        total += s
    return {"core_hours": total / 3600.0, "runs": len(rows), "measured_points": n_measured,
            "timed_points": n_timed, "step_mode_factor": factor, "largest": sorted(rows, key=lambda r: -r[1])[:5],
            "by_point": dict(rows)}


def job_groups(cfg: dict) -> dict[str, str]:
    """Each simulation point's job group: the first scene (in the workflow's order) that reads it, its fixed-g
    points a group of their own ("gravity, fixed g")."""
    from .sweeps import RUN_SCENES, scene_points

    out: dict[str, str] = {}
    for scene in RUN_SCENES:
        for pt in scene_points(cfg, scene):
            out.setdefault(pt.name, scene + (", fixed g" if pt.kind == "fixed" else ""))
    return out


def by_group(cfg: dict, cpu_by_point: dict[str, float]) -> dict[str, tuple[int, float]]:
    """(runs, CPU seconds) per job group of ``cfg`` from CPU seconds by point name; points not of ``cfg``
    are left out."""
    groups = job_groups(cfg)
    out: dict[str, tuple[int, float]] = {}
    for name, cpu in cpu_by_point.items():
        if name in groups:
            n, total = out.get(groups[name], (0, 0.0))
            out[groups[name]] = (n + 1, total + cpu)
    return dict(sorted(out.items()))


def measured_cpu_by_point(bench_dir) -> dict[str, float]:
    """CPU seconds of every simulation benchmark file under ``bench_dir`` (a results folder's
    benchmarks/simulate), by point name."""
    return {str(tsv.relative_to(bench_dir).with_suffix("")): bench_cpu(tsv)
            for tsv in sorted(Path(bench_dir).rglob("*.tsv"))}
