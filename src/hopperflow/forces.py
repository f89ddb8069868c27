"""Forces on each droplet: contact, walls and driving (docs/model.md, "Forces and velocities").

On droplet i, for every overlapping j (|r_i - r_j| < R_i + R_j):
    F_contact = F0 (1 - |r_i - r_j| / (R_i + R_j)) (r_i - r_j)/|r_i - r_j|
              = F0 (1/|r_i - r_j| - 1/(R_i + R_j)) (r_i - r_j),
repulsive and bounded by F0 (the paper's Eq. 2 with its sign slip fixed);
the wall forces of ``hopper.wall_force``; and the driving g R_i^2 along +x.
The viscous forces are not here: they set the velocities (viscous.py).

While it finds the contacts the kernel also records what the viscous step
needs, so that no second pass over the pairs is made:
- each droplet's number of contacts n_i;
- for the exact solve, its contacts as row i of ``ell`` (in increasing j:
  row i collects the j < i while earlier rows are processed, then its own
  j > i), padded with the dummy index n up to the largest n_i;
- for the lagged scheme instead, S_i = sum over contacts of v_prev_j.
"""

from __future__ import annotations

import math

from numba import njit

from .hopper import F0, wall_force


# contract (fused multiply-add) and arcp (reciprocal instead of division) cut
# about 8% of a lagged step; results stay deterministic for a given build.
@njit(cache=True, fastmath={"contract", "arcp"})
def contact_and_driving_forces(pos, rad, n, g, start, idx, inv_s, wall_cand, n_wall, geom,
                               F, nc, ell, lag, v_prev, S):
    """Fill F (n, 2), nc (n) and ``ell``; S too if ``lag``.

    ``inv_s`` holds 1/(R_i + R_j) for every listed pair.  Returns
    (number of contacts, row width); the width is -1 if some droplet has
    more contacts than ``ell`` has columns.
    """
    width = ell.shape[1]
    for i in range(n):
        F[i, 0] = g * rad[i] * rad[i]
        F[i, 1] = 0.0
        nc[i] = 0
        if lag:
            S[i, 0] = 0.0
            S[i, 1] = 0.0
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
                if d2 > 0.0:
                    f = F0 * (1.0 / math.sqrt(d2) - inv_s[q])
                    fx = f * dx
                    fy = f * dy
                else:  # coincident centres: any direction will do, pick +x for i
                    fx = F0
                    fy = 0.0
                fxi += fx
                fyi += fy
                F[j, 0] -= fx
                F[j, 1] -= fy
                if lag:  # the lagged sweep needs only the sums, not the rows
                    nc[i] += 1
                    nc[j] += 1
                    S[i, 0] += v_prev[j, 0]
                    S[i, 1] += v_prev[j, 1]
                    S[j, 0] += v_prev[i, 0]
                    S[j, 1] += v_prev[i, 1]
                else:
                    a = nc[i]
                    c = nc[j]
                    if a >= width or c >= width:
                        return m, -1
                    ell[i, a] = j
                    ell[j, c] = i
                    nc[i] = a + 1
                    nc[j] = c + 1
                m += 1
        F[i, 0] += fxi
        F[i, 1] += fyi
    for q in range(n_wall):
        i = wall_cand[q]
        fx, fy, side = wall_force(pos[i, 0], pos[i, 1], rad[i], geom)
        F[i, 0] += fx
        F[i, 1] += fy
    w = 0
    for i in range(n):
        if nc[i] > w:
            w = nc[i]
    if not lag:
        for i in range(n):
            for c in range(nc[i], w):
                ell[i, c] = n
    return m, w


@njit(cache=True)
def contact_pairs(n, nc, ell):
    """The contacts as (i, j) pairs with i < j, from the rows (for tests and arches)."""
    out = []
    for i in range(n):
        for c in range(nc[i]):
            j = ell[i, c]
            if j > i:
                out.append((i, j))
    return out
