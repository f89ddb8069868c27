"""Forces on each droplet: contact, walls and driving (MODEL.md).

On droplet i, for every overlapping j (|r_i - r_j| < R_i + R_j):
    F_contact = F0 (1 - |r_i - r_j| / (R_i + R_j)) (r_i - r_j)/|r_i - r_j|,
repulsive and bounded by F0 (the paper's Eq. 2 with its sign slip fixed);
the wall forces of ``hopper.wall_force``; and the driving g R_i^2 along +x.
The viscous forces are not here: they set the velocities (viscous.py).

The kernel also returns the contact list (the overlapping pairs, in a
deterministic order) and each droplet's number of contacts n_i: together they
are the whole viscous matrix.
"""

from __future__ import annotations

import math

from numba import njit

from .hopper import F0, wall_force


@njit(cache=True)
def contact_and_driving_forces(pos, rad, n, g, start, idx, wall_cand, n_wall, geom, F, nc, ci, cj):
    """Fill F (n, 2), nc (n) and the contact pairs ci/cj; return the number of contacts."""
    for i in range(n):
        F[i, 0] = g * rad[i] * rad[i]
        F[i, 1] = 0.0
        nc[i] = 0
    m = 0
    for i in range(n):
        xi = pos[i, 0]
        yi = pos[i, 1]
        ri = rad[i]
        fxi = 0.0
        fyi = 0.0
        for q in range(start[i], start[i + 1]):
            j = idx[q]
            dx = xi - pos[j, 0]
            dy = yi - pos[j, 1]
            s = ri + rad[j]
            d2 = dx * dx + dy * dy
            if d2 < s * s:
                d = math.sqrt(d2)
                if d > 0.0:
                    f = F0 * (1.0 - d / s) / d
                    fx = f * dx
                    fy = f * dy
                else:  # coincident centres: any direction will do, pick +x for i
                    fx = F0
                    fy = 0.0
                fxi += fx
                fyi += fy
                F[j, 0] -= fx
                F[j, 1] -= fy
                nc[i] += 1
                nc[j] += 1
                ci[m] = i
                cj[m] = j
                m += 1
        F[i, 0] += fxi
        F[i, 1] += fyi
    for q in range(n_wall):
        i = wall_cand[q]
        fx, fy, side = wall_force(pos[i, 0], pos[i, 1], rad[i], geom)
        F[i, 0] += fx
        F[i, 1] += fy
    return m
