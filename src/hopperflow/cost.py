"""Estimate a workflow config's CPU from the benchmark files of finished runs.

A run costs

    cpu = t0 + N e X + N a_k S + b_k J   core-seconds,

t0 the overhead of one job (start-up, loading the packing, writing the run), N its droplets, X the droplets
that passed (each exit replaces a droplet and rebuilds the neighbour list, work in N), S its explicit steps,
J the simulated time it fast-forwarded through, and a_k, b_k the cost per droplet-step and per unit of time
jumped of its engine kind k: the kind of step, the viscous scheme and the fast-forward solver
(preconditioner, list reuse).  The jump term has no N: its cost per unit time came out alike at 150 and 500
droplets (docs/performance.md, "Estimating a config's cost").  t0, e, a_k and b_k are fitted by
non-negative least squares to the measured runs (their benchmark CPU, exits, steps and jumped time), so the
fit carries across sweeps but not to a kind it has never seen: a kind not measured takes the same step's
other viscous scheme times the exact/lagged ratio, else the costliest measured kind, and is named in the
report.

A planned run's X, S and J come from its stop rules and the flow measured in the calibration runs at the
nearest exit width (any size, any kind: the flow is the physics', not the engine's):
- compliance: simulated time T = kappa (exits + transient_exits) / r (at most max_time), kappa the
  measured median of T r / exits; X the exits that fit in T; flowing time F = min(T, X f(r)), f the
  flowing time per exit;
- fixed g: flowing flux q(g), clogs per exit c(g) and flowing fraction phi(g); the run stops at
  E = min(exits, clogs / c) exits, T = min(max_time, E / (q phi)), F = phi T;
- J = T - F (without fast-forward F = T, J = 0); S = F / dt with fixed steps, F times the steps per
  flowing time measured with adaptive steps (same driving, nearest width) with adaptive ones.
f and q are interpolated linearly in log-log between measured points; beyond them f takes the nearest value
(the flowing time per exit levels off at slow rates, where the hopper flows in avalanches) and q a power law
through the two nearest; c, phi and the steps per time linearly in the log of r or g, the nearest value beyond.

A planned run whose parameters equal a measured run's but for the seed (and the checkpoint interval) is
costed at the median measured CPU of those runs instead: more seeds of a finished config are then costed by
their own measurement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import observables as obs
from .params import load_params
from .runfile import bench_cpu, open_run, run_config
from .sweeps import all_points, engine_config

EXACT_OVER_LAGGED = 3.7  # python -m hopperflow.bench, N = 500: 185.7 / 50.8 us (docs/performance.md)

# parameters that leave the expected cost of a run unchanged
SAME_POINT_EXCLUDE = ("run.seed", "run.checkpoint_every_s")


def measured_runs(bench_dir, runs_dir) -> list[dict]:
    """Every finished run with a benchmark file: CPU seconds, parameters, steps, exits, clogs, simulated and
    jumped time."""
    out = []
    for tsv in sorted(Path(bench_dir).rglob("*.tsv")):
        nc = Path(runs_dir) / tsv.relative_to(bench_dir).with_suffix(".nc")
        if not nc.exists():
            continue
        with open_run(nc, lazy=True) as ds:
            clogs, exits = obs.clog_counts(ds)
            out.append({"cpu": bench_cpu(tsv), "p": load_params(run_config(ds)), "steps": int(ds.n_steps),
                        "exits": exits, "clogs": clogs, "time": float(ds.final_time),
                        "jumped": float(ds.attrs.get("fastforward_jumped_time", 0.0))})
    return out


def kind(p) -> tuple:
    """The engine kind whose per-step and per-jump costs a run shares: (step, viscous, preconditioner, list
    reuse)."""
    return (p.integrator.step, p.integrator.viscous, p.fastforward.preconditioner, bool(p.fastforward.reuse_list))


def kind_name(k: tuple) -> str:
    return f"{k[0]} steps, {k[1]}, {k[2]}" + (", list reuse" if k[3] else "")


@dataclass
class CostFit:
    """t0 (core-s per job), e (core-s per droplet-exit), a (kind -> core-s per droplet-step), b (kind -> core-s
    per unit of time jumped), from ``runs`` runs."""
    t0: float
    e: float
    a: dict
    b: dict
    runs: int

    def rates(self, k: tuple, exact_over_lagged: float = EXACT_OVER_LAGGED) -> tuple[float, float, str | None]:
        """(a, b, substitute) for kind ``k``: its own, else the same step's other scheme scaled, else the
        costliest measured kind; substitute names the kind used when it is not ``k``."""
        if k in self.a:
            return self.a[k], self.b[k], None
        for other in self.a:
            if other[0] == k[0] and other[2:] == k[2:] and other[1] != k[1]:
                f = exact_over_lagged if k[1] == "exact" else 1.0 / exact_over_lagged
                return self.a[other] * f, self.b[other], f"{kind_name(other)} x {f:.3g}"
        worst = max(self.a, key=lambda o: self.a[o])
        return self.a[worst], max(self.b.values()), f"{kind_name(worst)} (the costliest measured)"


def fit_costs(runs) -> CostFit:
    """Non-negative least squares of every run's CPU on (1, N X, N S per kind, J per kind)."""
    from scipy.optimize import nnls

    if not runs:
        raise ValueError("no measured runs to fit the cost model to")
    kinds = sorted({kind(r["p"]) for r in runs})
    cols = 2 + 2 * len(kinds)
    x = np.zeros((len(runs), cols))
    for i, r in enumerate(runs):
        j = kinds.index(kind(r["p"]))
        n = r["p"].droplets.n
        x[i, 0] = 1.0
        x[i, 1] = n * r["exits"]
        x[i, 2 + j] = n * r["steps"]
        x[i, 2 + len(kinds) + j] = r["jumped"]
    scale = np.where(x.max(axis=0) > 0, x.max(axis=0), 1.0)  # columns of comparable size for the solver
    coef, _ = nnls(x / scale, np.array([r["cpu"] for r in runs]))
    coef = coef / scale
    return CostFit(float(coef[0]), float(coef[1]), {k: float(coef[2 + j]) for j, k in enumerate(kinds)},
                   {k: float(coef[2 + len(kinds) + j]) for j, k in enumerate(kinds)}, len(runs))


def _curve(points: dict[float, float], x: float, power_law: bool, extend: bool = True) -> float:
    """``points`` (x -> y) at ``x``: linear in log x (and log y with ``power_law``) between them; beyond them a
    power law through the two nearest (``power_law`` and ``extend``) or the nearest value."""
    xs = sorted(points)
    if len(xs) == 1:
        return points[xs[0]]
    lx = np.log(xs)
    ys = np.array([points[v] for v in xs], dtype=float)
    if not power_law:
        return float(np.interp(math.log(x), lx, ys))
    ly = np.log(np.maximum(ys, 1e-300))
    t = math.log(x)
    if not extend or lx[0] < t < lx[-1]:  # np.interp holds the end values beyond the points
        return float(np.exp(np.interp(t, lx, ly)))
    i, j = (0, 1) if t <= lx[0] else (-2, -1)
    slope = (ly[j] - ly[i]) / (lx[j] - lx[i])
    return float(np.exp(ly[i] + slope * (t - lx[i])))


def _median(vals):
    return float(np.median(vals))


def _driver(p) -> float:
    return float(p.driving.rate if p.driving.mode == "compliance" else p.driving.g)


class Flow:
    """The flow measured in the calibration runs, by driving mode and exit width: what a planned run's
    simulated, flowing and jumped time are estimated from."""

    def __init__(self, runs):
        self.by: dict[tuple, dict[float, list]] = {}
        for r in runs:
            if r["time"] > 0 and r["exits"] > 0:
                p = r["p"]
                key = (p.driving.mode, float(p.hopper.exit_width))
                self.by.setdefault(key, {}).setdefault(_driver(p), []).append(r)
        comp = [r for pts in self._mode("compliance") for rs in pts.values() for r in rs]
        self.kappa = _median([r["time"] * r["p"].driving.rate / r["exits"] for r in comp]) if comp else 1.0

    def _mode(self, mode):
        return [pts for (m, _), pts in self.by.items() if m == mode]

    def _nearest(self, mode: str, width: float) -> dict[float, list] | None:
        widths = [w for (m, w) in self.by if m == mode]
        if not widths:
            return None
        return self.by[(mode, min(widths, key=lambda w: abs(w - width)))]

    def times(self, p) -> tuple[float, float, float] | None:
        """(flowing time, jumped time, droplets passed) of planned run ``p``; None where no run with its
        driving was measured."""
        pts = self._nearest(p.driving.mode, float(p.hopper.exit_width))
        if pts is None:
            return None
        run, x = p.run, _driver(p)
        exits = run.exits + run.transient_exits

        def per_point(f):
            return {v: _median([f(r) for r in rs]) for v, rs in pts.items()}

        flowing = {v: f for v, rs in pts.items() if (f := [r for r in rs if r["time"] > r["jumped"]])}
        if not flowing:  # every measured run of this driving jumped its whole time: nothing to scale from
            return None
        if p.driving.mode == "compliance":
            needed = self.kappa * exits / x
            t = min(run.max_time, needed)
            # beyond the measured rates the nearest value: at slow rates the hopper flows in avalanches whose
            # flux the unclogging g sets, not r (flowing time per exit 42 at r = 1e-4 and 47 at 1e-3, w/d 2, 500
            # droplets); at fast ones the run's own time caps the flowing time below
            f = _curve({v: _median([(r["time"] - r["jumped"]) / r["exits"] for r in rs])
                        for v, rs in flowing.items()}, x, power_law=True, extend=False)
            passed = exits * t / needed  # fewer where max_time cuts the run short
            flow = min(t, passed * f)
        else:
            q = _curve({v: _median([r["exits"] / (r["time"] - r["jumped"]) for r in rs])
                        for v, rs in flowing.items()}, x, power_law=True)
            c = _curve(per_point(lambda r: r["clogs"] / r["exits"]), x, power_law=False)
            phi = min(1.0, max(1e-3, _curve(per_point(lambda r: 1.0 - r["jumped"] / r["time"]), x,
                                            power_law=False)))
            stop = min(exits, run.clogs / c) if c > 0 else exits
            t = min(run.max_time, stop / (q * phi))
            flow, passed = phi * t, q * phi * t
        if not p.fastforward.enabled:
            return t, 0.0, passed
        return flow, t - flow, passed

    def steps_per_time(self, p, runs_of_kind) -> float:
        """Explicit steps per unit of flowing time: 1/dt at fixed steps; with adaptive steps the measured
        ratio of adaptive runs with the same driving at the nearest width, else 1/dt."""
        if p.integrator.step == "fixed":
            return 1.0 / p.integrator.dt
        same = [r for r in runs_of_kind if r["p"].driving.mode == p.driving.mode and r["time"] > r["jumped"]]
        if not same:
            return 1.0 / p.integrator.dt
        width = min({float(r["p"].hopper.exit_width) for r in same}, key=lambda w: abs(w - p.hopper.exit_width))
        by: dict[float, list] = {}
        for r in same:
            if float(r["p"].hopper.exit_width) == width:
                by.setdefault(_driver(r["p"]), []).append(r["steps"] / (r["time"] - r["jumped"]))
        return _curve({v: _median(s) for v, s in by.items()}, _driver(p), power_law=False)


def point_key(p) -> str:
    """Identity of a parameter point for costing: its digest without the seed."""
    return p.digest(exclude=SAME_POINT_EXCLUDE)


def measured_cost_by_point(runs) -> dict[str, float]:
    """Median CPU seconds of the measured runs of each parameter point (all seeds together)."""
    by = {}
    for r in runs:
        by.setdefault(point_key(r["p"]), []).append(r["cpu"])
    return {k: _median(v) for k, v in by.items()}


def estimate(cfg: dict, runs: list, exact_over_lagged: float = EXACT_OVER_LAGGED) -> dict:
    """CPU of every simulation of ``cfg`` (each point with its own merged engine, a scene's override included)
    by the model above, calibrated on ``runs`` (measured_runs)."""
    fit = fit_costs(runs)
    flow = Flow(runs)
    by_point = measured_cost_by_point(runs)
    adaptive = [r for r in runs if r["p"].integrator.step == "adaptive"]
    rows, substitutes, unmeasured_driving = {}, {}, set()
    n_measured = 0
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        if point_key(p) in by_point:
            rows[pt.name] = by_point[point_key(p)]
            n_measured += 1
            continue
        a, b, sub = fit.rates(kind(p), exact_over_lagged)
        if sub:
            substitutes[kind_name(kind(p))] = sub
        times = flow.times(p)
        if times is None:  # no run with this driving and flowing time: explicit steps to max_time, an upper bound
            unmeasured_driving.add(p.driving.mode)
            flowing = p.run.max_time if math.isfinite(p.run.max_time) else math.inf
            jumped, passed = 0.0, float(p.run.exits + p.run.transient_exits)
        else:
            flowing, jumped, passed = times
        steps = flowing * flow.steps_per_time(p, [r for r in adaptive if kind(r["p"]) == kind(p)] or adaptive)
        rows[pt.name] = fit.t0 + p.droplets.n * fit.e * passed + p.droplets.n * a * steps + b * jumped
    total = sum(rows.values())
    return {"core_hours": total / 3600.0, "runs": len(rows), "measured_points": n_measured, "fit": fit,
            "substitutes": substitutes, "unmeasured_driving": sorted(unmeasured_driving),
            "largest": sorted(rows.items(), key=lambda r: -r[1])[:5], "by_point": rows}


def job_groups(cfg: dict) -> dict[str, str]:
    """Each simulation point's job group: the first scene (in the workflow's order) that reads it, its fixed-g
    points a group of their own ("gravity, fixed g")."""
    from .sweeps import run_scenes, scene_points

    out: dict[str, str] = {}
    for scene in run_scenes(cfg):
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
