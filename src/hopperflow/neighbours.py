"""Verlet neighbour lists built on a cell grid, rebuilt by a skin criterion.

A pair (i, j) is listed when |r_i - r_j| < R_i + R_j + skin.  As long as no
droplet has moved more than skin/2 since the build, every overlapping pair is
listed, so no overlap can be missed.  The integrator checks this criterion at
every Runge-Kutta stage (not only at step ends) and rebuilds and redoes the
step if it fails.

The list is a half list in CSR form (``start``, ``idx``) with j > i, sorted by
i then j.  Force sums over it therefore run in an order set by the contact
set alone, not by when the list was last rebuilt: results are bit-identical
whatever the rebuild history (which makes checkpoint and resume exact).

Droplets within R + skin of a wall at build time are the wall candidates:
only they get wall forces until the next rebuild.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .hopper import wall_distance

MAX_CELLS_PER_DROPLET = 4  # cap on the grid size for scattered droplets


@njit(cache=True)
def build_neighbours(pos, rad, n, skin, geom, start, idx, inv_s, ref_pos, wall_cand):
    """Fill the list; return (number of pairs, number of wall candidates).

    ``inv_s[q]`` is set to 1/(R_i + R_j) for listed pair q (the contact law's
    constant, so the force kernel saves a division per contact).

    If ``idx`` is too small the list is not usable and the number of pairs
    needed is returned negated.
    """
    if n == 0:
        start[0] = 0
        return 0, 0
    rmax = 0.0
    xmin = ymin = 1e300
    xmax = ymax = -1e300
    for i in range(n):
        if rad[i] > rmax:
            rmax = rad[i]
        x = pos[i, 0]
        y = pos[i, 1]
        xmin = min(xmin, x)
        xmax = max(xmax, x)
        ymin = min(ymin, y)
        ymax = max(ymax, y)
    cs = 2.0 * rmax + skin
    # keep the grid small even if a few droplets are far apart
    while ((xmax - xmin) / cs + 1.0) * ((ymax - ymin) / cs + 1.0) > MAX_CELLS_PER_DROPLET * n + 16:
        cs *= 2.0
    ncx = int((xmax - xmin) / cs) + 1
    ncy = int((ymax - ymin) / cs) + 1
    ncell = ncx * ncy
    cell = np.empty(n, np.int64)
    count = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        cx = int((pos[i, 0] - xmin) / cs)
        cy = int((pos[i, 1] - ymin) / cs)
        c = cx * ncy + cy
        cell[i] = c
        count[c + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    order = np.empty(n, np.int64)
    fill = count[:-1].copy()
    for i in range(n):  # ascending i inside each cell
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1

    tmp = np.empty(n, np.int64)
    m = 0
    cap = idx.shape[0]
    for i in range(n):
        start[i] = m
        xi = pos[i, 0]
        yi = pos[i, 1]
        ri = rad[i]
        ci = cell[i]
        cx = ci // ncy
        cy = ci - cx * ncy
        nt = 0
        for ax in range(max(cx - 1, 0), min(cx + 2, ncx)):
            for ay in range(max(cy - 1, 0), min(cy + 2, ncy)):
                c = ax * ncy + ay
                for q in range(count[c], count[c + 1]):
                    j = order[q]
                    if j <= i:
                        continue
                    dx = xi - pos[j, 0]
                    dy = yi - pos[j, 1]
                    cut = ri + rad[j] + skin
                    if dx * dx + dy * dy < cut * cut:
                        tmp[nt] = j
                        nt += 1
        # insertion sort: the lists are short
        for a in range(1, nt):
            v = tmp[a]
            b = a - 1
            while b >= 0 and tmp[b] > v:
                tmp[b + 1] = tmp[b]
                b -= 1
            tmp[b + 1] = v
        for a in range(nt):
            if m < cap:
                j = tmp[a]
                idx[m] = j
                inv_s[m] = 1.0 / (ri + rad[j])
            m += 1
    start[n] = m
    nw = 0
    for i in range(n):
        ref_pos[i, 0] = pos[i, 0]
        ref_pos[i, 1] = pos[i, 1]
        if wall_distance(pos[i, 0], pos[i, 1], geom) < rad[i] + skin:
            wall_cand[nw] = i
            nw += 1
    if m > cap:
        return -m, nw
    return m, nw


@njit(cache=True)
def max_displacement2(pos, ref_pos, n):
    """Largest squared displacement since the last build."""
    best = 0.0
    for i in range(n):
        dx = pos[i, 0] - ref_pos[i, 0]
        dy = pos[i, 1] - ref_pos[i, 1]
        d2 = dx * dx + dy * dy
        if d2 > best:
            best = d2
    return best


def all_pairs_overlaps(pos: np.ndarray, rad: np.ndarray) -> set[tuple[int, int]]:
    """Brute-force reference: every overlapping pair (i < j)."""
    d = np.hypot(pos[:, None, 0] - pos[None, :, 0], pos[:, None, 1] - pos[None, :, 1])
    s = rad[:, None] + rad[None, :]
    i, j = np.nonzero(np.triu(d < s, k=1))
    return set(zip(i.tolist(), j.tolist()))


def listed_pairs(start: np.ndarray, idx: np.ndarray, n: int) -> set[tuple[int, int]]:
    return {(i, int(j)) for i in range(n) for j in idx[start[i] : start[i + 1]]}

