"""The largest stable dt, measured, next to the analytic bound.

"Stable" means bounded *and* accurate: above the limit a droplet on a wall
can settle at a wrong rest position instead of blowing up, so each test
compares with a known answer.

- Lone droplet: a droplet of radius R pushed by g onto the closed exit
  plate relaxes to the rest position where the wall force balances g R^2
  (linear law: h = R (1 - g R^2 / F0); inverse: 1/h = g R^2 / F0 + 1/R).
  dt is stable when, after 40 relaxation times and at least 3000 steps, the droplet is within
  ``tol`` R of it.  The analytic bound is stability_interval / lambda with
  lambda = F0/(b_plate R^3) (linear) or F0/(b_plate R^4) (inverse).
- Jammed packing: a settled packing compacting under g with the exit
  closed, for ``time`` time units; dt is stable when every droplet ends
  within ``tol`` (simulation lengths) of a reference run at dt_ref.

The lone droplet's largest stable dt is found by bisection in log dt (its
stability is monotonic in dt); the packing's by a geometric scan upward
(steps of 5%) that stops at the first failure, so every smaller dt on the
grid passed (a packing can pass again above its first failure by chance).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..engine import Engine, SimulationError
from ..hopper import F0
from ..output import L_SCALE, T_SCALE, cf_dataset, csv_text, scaled
from ..params import load_params
from ..provenance import file_attrs, provenance
from ..stability import STABILITY_INTERVAL, dt_limit

LONE_G = 0.05  # driving of the lone-droplet test
LONE_RELAXATIONS = 40  # relaxation times simulated
BISECTIONS = 14


def _rest_h(R, g, law):
    if law == "linear":
        return R * (1.0 - g * R * R / F0)
    return 1.0 / (g * R * R / F0 + 1.0 / R)


def lone_droplet_ok(R: float, law: str, method: str, dt: float, tol: float = 1e-6) -> bool:
    p = load_params({"hopper": {"exit_blocked": True, "wall_force": law},
                     "driving": {"mode": "fixed", "g": LONE_G},
                     "integrator": {"method": method, "dt": dt, "viscous": "exact", "allow_unstable_dt": True},
                     "droplets": {"n": 1}, "run": {"max_time": 1e9, "sample_dt": 1e6}})
    e = Engine(p, np.array([[-R, 0.0]]), np.array([R]), np.arange(1), np.random.default_rng(0), blocked=True)
    lam = F0 / R**3 if law == "linear" else F0 / R**4
    # at least 3000 steps: near the limit the amplification per step approaches 1
    steps = max(3000, int(math.ceil(LONE_RELAXATIONS / lam / dt)))
    try:
        e.advance(steps)
    except SimulationError:
        return False
    return abs(-e.pos[0, 0] - _rest_h(R, LONE_G, law)) <= tol * R and abs(e.pos[0, 1]) <= tol * R


def largest_stable(ok, lo: float, hi: float) -> float:
    """Bisection in log dt: ok(lo) is True, ok(hi) is False (both checked)."""
    if not ok(lo):
        return math.nan
    while ok(hi):
        lo, hi = hi, hi * 2.0
    for _ in range(BISECTIONS):
        mid = math.sqrt(lo * hi)
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo


def first_failure_scan(ok, lo: float, hi: float, factor: float = 1.05) -> float:
    """Largest grid dt (lo, lo f, lo f^2, ...) below the first that fails."""
    last = math.nan
    dt = lo
    while dt <= hi:
        if not ok(dt):
            return last
        last = dt
        dt *= factor
    return last


def jammed_ok_factory(polydispersity: float, law: str, viscous: str, method: str = "rk4", n: int = 120,
                      time: float = 100.0, g: float = 0.01, dt_ref: float = 0.005, tol: float = 1e-2):
    """ok(dt) for a settled packing compacting under g, against a run at dt_ref."""
    from ..packing import make_packing

    base = {"droplets": {"n": n, "polydispersity": polydispersity},
            "hopper": {"channel_width": 6.0, "wall_force": law, "exit_blocked": True},
            "driving": {"mode": "fixed", "g": g}, "packing": {"max_time": 2000.0},
            "integrator": {"method": method, "viscous": viscous, "allow_unstable_dt": True, "dt": 0.02},
            "run": {"sample_dt": 1e6}}
    pk = make_packing(load_params(base))

    def final(dt):
        p = load_params(base, {"integrator.dt": dt})
        e = Engine(p, pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0), blocked=True)
        e.advance(int(round(time / dt)))
        return e.pos[: e.n].copy()

    ref = final(dt_ref)

    def ok(dt):
        try:
            x = final(dt)
        except SimulationError:
            return False
        return bool(np.isfinite(x).all() and np.hypot(*(x - ref).T).max() <= tol)

    return ok, float(pk["rad"].min())


def run_study(radii=(0.4, 0.5, 0.7, 1.0, 1.3), methods=("rk4", "rk2", "euler"), laws=("linear", "inverse"),
              polydispersities=(0.0, 0.1, 0.2), viscous=("exact", "lagged")) -> xr.Dataset:
    lone = np.full((len(laws), len(methods), len(radii)), np.nan)
    bound = np.full_like(lone, np.nan)
    for a, law in enumerate(laws):
        for b, m in enumerate(methods):
            for c, R in enumerate(radii):
                lim = dt_limit(m, R, law)
                bound[a, b, c] = lim
                lone[a, b, c] = largest_stable(lambda dt: lone_droplet_ok(R, law, m, dt), 0.05 * lim, 4.0 * lim)
    jam = np.full((len(laws), len(viscous), len(polydispersities)), np.nan)
    rmin = np.full_like(jam, np.nan)
    for a, law in enumerate(laws):
        for b, v in enumerate(viscous):
            for c, pd in enumerate(polydispersities):
                ok, r0 = jammed_ok_factory(pd, law, v)
                rmin[a, b, c] = r0
                lim = dt_limit("rk4", r0, law)
                jam[a, b, c] = first_failure_scan(ok, 0.02, 4.0 * lim)

    def dt(long_name):  # the model's time is dimensionless: units "1", the scale in long_name
        return {"units": "1", "long_name": scaled(long_name, T_SCALE)}

    return cf_dataset(xr.Dataset(
        {"lone_dt_max": (("wall_force", "method", "radius"), lone,
                         dt("largest stable and accurate dt, lone droplet on a wall")),
         "lone_dt_bound": (("wall_force", "method", "radius"), bound,
                           dt("analytic bound: stability interval / relaxation rate")),
         "jammed_dt_max": (("wall_force", "viscous", "polydispersity"), jam,
                           dt("largest stable and accurate dt, jammed packing (rk4)")),
         "jammed_smallest_radius": (("wall_force", "viscous", "polydispersity"), rmin,
                                    {"units": "1", "long_name": scaled("smallest droplet of the packing", L_SCALE)})},
        coords={"wall_force": ("wall_force", list(laws), {"long_name": "wall force law"}),
                "method": ("method", list(methods), {"long_name": "integration method"}),
                "radius": ("radius", np.array(radii, float),
                           {"units": "1", "long_name": scaled("radius of the lone droplet", L_SCALE)}),
                "viscous": ("viscous", list(viscous), {"long_name": "viscous scheme"}),
                "polydispersity": ("polydispersity", np.array(polydispersities, float),
                                   {"units": "1", "long_name": "polydispersity of the jammed packing"})},
        attrs={**file_attrs("hopperflow dt stability study"), **provenance(),
               "stability_interval": str(STABILITY_INTERVAL), "lone_g": LONE_G,
               "lone_criterion": f"within 1e-6 R of the rest position after {LONE_RELAXATIONS} relaxation times",
               "jammed_criterion": "every droplet within 1e-2 of a dt = 0.005 run after 100 time units, g = 0.01"},
    ))


def to_table(ds: xr.Dataset) -> str:
    """The study as CSV text: one row per measured limit."""
    rows = []
    for law in ds.wall_force.values:
        for m in ds.method.values:
            for R in ds.radius.values:
                d = ds.sel({"wall_force": law, "method": m, "radius": R})  # dict: "method" is also a sel() keyword
                rows.append(["lone", law, m, "exact", f"{R:g}", "", f"{float(d.lone_dt_max):.5g}",
                             f"{float(d.lone_dt_bound):.5g}"])
        for v in ds.viscous.values:
            for pd in ds.polydispersity.values:
                d = ds.sel(wall_force=law, viscous=v, polydispersity=pd)
                r0 = float(d.jammed_smallest_radius)
                rows.append(["jammed", law, "rk4", v, f"{r0:.4g}", f"{pd:g}", f"{float(d.jammed_dt_max):.5g}",
                             f"{dt_limit('rk4', r0, str(law)):.5g}"])
    return csv_text(["test", "wall_force", "method", "viscous", "smallest_radius", "polydispersity", "dt_max",
                     "dt_bound"], rows)
