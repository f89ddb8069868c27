"""A plain numpy/scipy implementation of one bubble-model step, for checking.

Written independently of the numba kernels and as directly as possible:
dense N x N distance arrays, a scipy sparse matrix for the viscous system
and a direct sparse solve.  Tests compare the kernels against it; the
benchmark (bench.py) times it side by side with them.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .driving import cap_area
from .hopper import F0, H_FLOOR, Hopper
from .viscous import B_DROPLET, B_PLATE


def _push(h, R, law):
    if law == "linear":
        return F0 * (1.0 - h / R)
    return F0 * (1.0 / np.maximum(h, H_FLOOR) - 1.0 / R)


def wall_forces(pos, rad, hop: Hopper):
    """Wall forces for all droplets at once (same laws as hopper.wall_force)."""
    x, y = pos[:, 0], pos[:, 1]
    c, s = np.cos(hop.theta), np.sin(hop.theta)
    hw, hch, L, xm = hop.half_exit, hop.half_channel, hop.funnel_length, hop.x_meet
    F = np.zeros_like(pos)
    for sgn in (1.0, -1.0):
        ys = sgn * y
        t = -x * c + (ys - hw) * s
        h = -x * s - (ys - hw) * c
        funnel = (x < 0) & (t >= 0) & (t <= L) & (h < rad)
        f = np.where(funnel, _push(h, rad, hop.wall_law), 0.0)
        F[:, 0] += -s * f
        F[:, 1] += -c * f * sgn
        ch = hch - ys
        chan = (x <= xm) & (ch < rad)
        F[:, 1] += np.where(chan, -_push(ch, rad, hop.wall_law) * sgn, 0.0)
        dx, dy = x, ys - hw
        dist = np.hypot(dx, dy)
        corner = ~funnel & (dist < rad)
        fc = np.where(corner, _push(dist, rad, hop.wall_law), 0.0)
        safe = np.where(dist > 0, dist, 1.0)
        F[:, 0] += np.where(corner & (dist > 0), fc * dx / safe, np.where(corner, -fc, 0.0))
        F[:, 1] += np.where(corner & (dist > 0), fc * dy / safe * sgn, 0.0)
    if hop.blocked:
        F[:, 0] -= np.where(x > -rad, _push(-x, rad, hop.wall_law), 0.0)  # the gate: the line x = 0
    return F


def velocities(pos, rad, g, hop: Hopper):
    """Exact velocities: dense contact detection, sparse direct solve."""
    n = pos.shape[0]
    dx = pos[:, None, 0] - pos[None, :, 0]
    dy = pos[:, None, 1] - pos[None, :, 1]
    d = np.hypot(dx, dy)
    s = rad[:, None] + rad[None, :]
    contact = (d < s) & ~np.eye(n, dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(contact, F0 * (1.0 - d / s) / d, 0.0)
    F = np.stack([(f * dx).sum(1), (f * dy).sum(1)], 1)
    F[:, 0] += g * rad**2
    F += wall_forces(pos, rad, hop)
    nc = contact.sum(1)
    A = sp.diags(B_PLATE * rad**2 + B_DROPLET * nc) - B_DROPLET * sp.csr_matrix(contact.astype(float))
    A = sp.csc_matrix(A)
    return spla.splu(A).solve(F)


def g_of(pos, rad, t, p, a_removed=0.0):
    if p.driving.mode == "fixed":
        return p.driving.g
    a_out = a_removed + sum(cap_area(x, R) for x, R in zip(pos[:, 0], rad))
    return np.log1p(p.driving.stiffness * (p.driving.rate * p.a0 * t - a_out))


def rk4_step(pos, rad, t, dt, p, hop: Hopper, a_removed=0.0):
    """One classic RK4 step with exact velocities and g at every stage."""
    def v(x, tt):
        return velocities(x, rad, g_of(x, rad, tt, p, a_removed), hop)

    k1 = v(pos, t)
    k2 = v(pos + 0.5 * dt * k1, t + 0.5 * dt)
    k3 = v(pos + 0.5 * dt * k2, t + 0.5 * dt)
    k4 = v(pos + dt * k3, t + dt)
    return pos + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
