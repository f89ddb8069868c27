"""Explicit-step stability of the overdamped dynamics (MODEL.md, Integration).

A lone droplet of radius R pressed on a wall relaxes at rate
    linear wall law:  lambda = F0 / (b_plate R^3)
    inverse wall law: lambda ~ F0 / (b_plate R^4)   (dF/dh = F0/h^2 at h ~ R)
An explicit method is stable for lambda dt inside its stability interval on
the negative real axis: 2 for Euler and for the midpoint RK2, about 2.785 for
classic RK4.  Above the limit a droplet settles at a wrong rest position or
oscillates; it need not blow up.
"""

from __future__ import annotations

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
