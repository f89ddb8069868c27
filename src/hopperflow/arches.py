"""Clogging arches: the chain of touching droplets that spans the exit.

A clog is held by an arch: a chain of mutually overlapping droplets running
from a droplet touching the upper funnel wall (or corner) to one touching
the lower.  Of all such chains we take the most downstream: the path that
minimises the summed distance of its droplets behind the exit line, found
by Dijkstra's algorithm on the contact graph with node cost max(-x_i, 0)
plus a small per-droplet cost (so that, among equally downstream chains,
the shortest wins).
"""

from __future__ import annotations

import heapq

import numpy as np
from scipy.spatial import cKDTree

from .hopper import wall_force

NODE_COST = 0.01  # per-droplet cost, in length units: prefers shorter chains


def contacts_and_walls(pos: np.ndarray, rad: np.ndarray, geom: np.ndarray):
    """Overlapping pairs as an (m, 2) array (i < j), and each droplet's wall sides."""
    n = pos.shape[0]
    if n == 0:
        return np.zeros((0, 2), np.int64), np.zeros(0, np.int64)
    cand = cKDTree(pos).query_pairs(2.0 * float(rad.max()), output_type="ndarray")
    if cand.size:
        d = np.hypot(*(pos[cand[:, 0]] - pos[cand[:, 1]]).T)
        cand = cand[d < rad[cand[:, 0]] + rad[cand[:, 1]]]
    sides = np.array([wall_force(pos[i, 0], pos[i, 1], rad[i], geom)[2] for i in range(n)], np.int64)
    return cand.reshape(-1, 2), sides


def find_arch(pos: np.ndarray, rad: np.ndarray, geom: np.ndarray) -> list[int]:
    """Indices of the arch droplets, from the upper side to the lower; [] if none spans."""
    pairs, sides = contacts_and_walls(pos, rad, geom)
    n = pos.shape[0]
    nbrs: list[list[int]] = [[] for _ in range(n)]
    for i, j in pairs:
        nbrs[i].append(int(j))
        nbrs[j].append(int(i))
    cost = np.maximum(-pos[:, 0], 0.0) + NODE_COST
    dist = np.full(n, np.inf)
    prev = np.full(n, -1)
    heap = []
    for i in np.nonzero(sides & 1)[0]:
        dist[i] = cost[i]
        heap.append((cost[i], int(i)))
    heapq.heapify(heap)
    while heap:
        d, i = heapq.heappop(heap)
        if d > dist[i]:
            continue
        if sides[i] & 2:
            path = [i]
            while prev[path[-1]] >= 0:
                path.append(int(prev[path[-1]]))
            return path[::-1]
        for j in nbrs[i]:
            nd = d + cost[j]
            if nd < dist[j]:
                dist[j] = nd
                prev[j] = i
                heapq.heappush(heap, (nd, j))
    return []
