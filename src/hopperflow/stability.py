"""Explicit-step stability of the overdamped dynamics (docs/model.md, "Time stepping").

A lone droplet of radius R pressed on a wall relaxes at rate
    linear wall law:  lambda = F0 / (b_plate R^3)
    inverse wall law: lambda ~ F0 / (b_plate R^4)   (dF/dh = F0/h^2 at h ~ R)
An explicit method is stable for lambda dt inside its stability interval on
the negative real axis: 2 for Euler and for the midpoint RK2, about 2.785 for
classic RK4.  Above the limit a droplet settles at a wrong rest position or
oscillates; it need not blow up.
"""

from __future__ import annotations

import math

from .hopper import F0
from .viscous import B_PLATE

STABILITY_INTERVAL = {"euler": 2.0, "rk2": 2.0, "rk4": 2.785293563405282}


def wall_relaxation_rate(radius: float, wall_law: str) -> float:
    if wall_law == "linear":
        return F0 / (B_PLATE * radius**3)
    return F0 / (B_PLATE * radius**4)


def dt_limit(method: str, smallest_radius: float, wall_law: str) -> float:
    """Largest stable dt for a lone droplet of the smallest radius on a wall."""
    return STABILITY_INTERVAL[method] / wall_relaxation_rate(smallest_radius, wall_law)


def check_dt(p, radii) -> None:
    """Refuse a dt above the stability limit for this run's smallest droplet and wall law.

    The smallest droplet is the smaller of the given radii and the smallest
    replacement the radius distribution can draw.  Above the limit a droplet
    on a wall settles at a wrong rest position (or oscillates), so the run
    would be wrong without failing; ``integrator.allow_unstable_dt: true``
    lets a stability study run there anyway.
    """
    from .params import ConfigError
    from .radii import smallest_radius

    if p.integrator.allow_unstable_dt:
        return
    rmin = smallest_radius(p.droplets.radius_mean, p.droplets.polydispersity)
    if len(radii):
        rmin = min(rmin, float(min(radii)))
    limit = dt_limit(p.integrator.method, rmin, p.hopper.wall_force)
    if p.integrator.dt > limit:
        raise ConfigError(
            f"integrator.dt = {p.integrator.dt:g} is above the {p.integrator.method} stability limit "
            f"{limit:.4g} for the smallest droplet (R = {rmin:.3g}, {p.hopper.wall_force} walls: relaxation "
            f"rate {wall_relaxation_rate(rmin, p.hopper.wall_force):.3g}); use dt <= {limit:.4g} "
            f"(or integrator.allow_unstable_dt: true to run anyway)")


STABLE_FRACTION = 0.9  # of the stability limit: the longest accepted adaptive step (it still damps the stiffest mode)


def step_cap(p, radii) -> float:
    """Adaptive steps: the longest accepted step for this run.

    STABLE_FRACTION of the stability limit of the smallest droplet (as
    ``check_dt``), or integrator.dt_max if smaller.  With
    integrator.allow_unstable_dt a finite dt_max alone caps it.  A pair's
    long step, only an error estimate, is twice as long and may exceed the
    limit (integrate.control_array).
    """
    from .radii import smallest_radius

    ig = p.integrator
    rmin = smallest_radius(p.droplets.radius_mean, p.droplets.polydispersity)
    if len(radii):
        rmin = min(rmin, float(min(radii)))
    limit = dt_limit(ig.method, rmin, p.hopper.wall_force)
    if ig.allow_unstable_dt and math.isfinite(ig.dt_max):
        return ig.dt_max
    return min(STABLE_FRACTION * limit, ig.dt_max)
