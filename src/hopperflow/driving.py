"""The driving force g(t): the compliant chamber, or a fixed g.

Compliance (the paper's Eqs. excess and gravity):
    A_excess(t) = r a0 t - A_out(t),     g(t) = ln(1 + s A_excess(t)),
with a0 = pi <R^2>.  A_out(t) is the area of every removed droplet plus, for
droplets straddling the exit line x = 0, the circular segment beyond it, so
A_out and g are continuous in time.  While the exit is blocked nothing has
left: A_out is the removed area only.

A warm start (``driving.g_start`` > 0) begins the chamber already inflated:
A_excess(0) = (e^g_start - 1)/s, so g(0) = g_start and the ramp from g = 0
is skipped; the transient rule still discards everything before the
outflow settles at r.

Fixed g (the paper's no-compliance runs, s -> infinity): g is a constant.

``drive`` is the small float array the kernels read, laid out by the D_*
constants (``D_SIZE`` entries): [mode, r, s, a0, g_fixed, A_removed,
blocked, A_excess(0)].

The law g = ln(1 + s A_excess), its inverse and its time derivative are
written here only (``chamber_g``, ``excess_for_g``, ``chamber_g_rate``);
the kernel's ``driving_state`` evaluates the same law inside numba.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MODE_COMPLIANCE, MODE_FIXED = 0, 1
D_MODE, D_RATE, D_STIFF, D_A0, D_GFIX, D_AREMOVED, D_BLOCKED, D_AEX0, D_SIZE = range(9)


def drive_array(p, a_removed: float = 0.0, blocked: bool | None = None) -> np.ndarray:
    """The kernels' driving array for parameters ``p`` (exit blocked as the hopper says, unless given)."""
    d = np.zeros(D_SIZE)
    d[D_MODE] = MODE_COMPLIANCE if p.driving.mode == "compliance" else MODE_FIXED
    d[D_RATE] = p.driving.rate
    d[D_STIFF] = p.driving.stiffness
    d[D_A0] = p.a0
    d[D_GFIX] = p.driving.g
    d[D_AREMOVED] = a_removed
    d[D_BLOCKED] = 1.0 if (p.hopper.exit_blocked if blocked is None else blocked) else 0.0
    d[D_AEX0] = excess_for_g(p.driving.g_start, p.driving.stiffness)
    return d


def chamber_g(a_excess, stiffness: float):
    """g = ln(1 + s A_excess), for a float (math) or an array (numpy); NaN where 1 + s A_excess <= 0."""
    if np.ndim(a_excess):
        return np.log1p(stiffness * np.asarray(a_excess, float))
    return math.log1p(stiffness * a_excess) if stiffness * a_excess > -1.0 else math.nan


def excess_for_g(g: float, stiffness: float) -> float:
    """The inverse law: the A_excess at which g = ln(1 + s A_excess) equals ``g`` (a warm start's A_excess(0))."""
    return math.expm1(g) / stiffness


def chamber_g_rate(rate: float, stiffness: float, a0: float, a_excess: float) -> float:
    """dg/dt = s r a0 / (1 + s A_excess) while nothing leaves (the pump alone raises A_excess)."""
    return stiffness * rate * a0 / (1.0 + stiffness * a_excess)


def log_argument(a_excess: float, stiffness: float) -> float:
    """1 + s A_excess, the argument of the law's logarithm (error messages when it is <= 0)."""
    return 1.0 + stiffness * a_excess


@njit(cache=True)
def cap_area(x, R):
    """Area of the part of a disk (centre x, radius R) beyond the line X = 0.

    With h = -x the distance from the centre to the line (positive while the
    centre is behind it), the circular segment has area
    R^2 acos(h/R) - h sqrt(R^2 - h^2).
    """
    if x <= -R:
        return 0.0
    if x >= R:
        return math.pi * R * R
    h = -x
    return R * R * math.acos(h / R) - h * math.sqrt(R * R - h * h)


@njit(cache=True)
def straddling_area(pos, rad, n):
    """Sum of the circular segments beyond x = 0 of all droplets present."""
    a = 0.0
    for i in range(n):
        x = pos[i, 0]
        if x > -rad[i]:
            a += cap_area(x, rad[i])
    return a


@njit(cache=True)
def slab_area(pos, rad, n, depth):
    """Summed area of the disks' parts between x = -depth and x = 0 (overlaps count twice)."""
    a = 0.0
    for i in range(n):
        x = pos[i, 0]
        R = rad[i]
        if -depth - R < x < R:
            a += cap_area(x + depth, R) - cap_area(x, R)
    return a


@njit(cache=True)
def outflow_area(pos, rad, n, drive):
    """A_out: removed area plus straddling segments (removed area only if blocked)."""
    if drive[D_BLOCKED] != 0.0:
        return drive[D_AREMOVED]
    return drive[D_AREMOVED] + straddling_area(pos, rad, n)


@njit(cache=True)
def driving_g(pos, rad, n, t, drive):
    """g alone at time t (with A_excess, for the error message when g is NaN).

    The stage velocities need only g: at fixed g this skips the pass over
    the droplets that A_out takes.
    """
    if drive[D_MODE] == MODE_FIXED:
        return drive[D_GFIX], 0.0
    g, a_exc, _ = driving_state(pos, rad, n, t, drive)
    return g, a_exc


@njit(cache=True)
def driving_state(pos, rad, n, t, drive):
    """(g, A_excess, A_out) at time t for these positions.

    For compliance, 1 + s A_excess <= 0 has no logarithm: g is returned as
    NaN and the caller reports it.
    """
    a_out = outflow_area(pos, rad, n, drive)
    if drive[D_MODE] == MODE_FIXED:
        return drive[D_GFIX], 0.0, a_out
    a_exc = drive[D_RATE] * drive[D_A0] * t + drive[D_AEX0] - a_out
    arg = drive[D_STIFF] * a_exc
    if arg <= -1.0:
        return math.nan, a_exc, a_out
    return math.log1p(arg), a_exc, a_out
