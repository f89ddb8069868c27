"""The hopper: funnel walls, exit-corner obstacles, a straight channel.

Geometry (docs/model.md, "Geometry").  The exit is the segment x = 0, |y| <= w/2.  Two funnel
walls rise from the exit corners (0, +-w/2) into x < 0 at angle theta to the
flow axis (+x) until they meet the channel walls |y| = W/2 at x = x_meet; the
channel is open at the back (x -> -inf).  Beyond the exit lies the outlet
(``hopper.outlet_length`` L, in d; docs/model.md, "Geometry"): a droplet is
removed once it is wholly past the exit line and its centre is past x = L d,
so with L = 0 (the default) it leaves as soon as it is wholly out.  With
``hopper.outlet_walls`` the walls |y| = w/2 continue from the exit corners to
x = L d (same wall law); their far ends are point obstacles.  Without them
there are no walls beyond the exit.
The exit corners are point obstacles for droplets not already touching the
funnel wall on their side (with outlet walls, for droplets behind the exit
line only: past it the outlet wall itself takes over, continuously).  With ``exit_blocked`` a gate closes the exit: the
whole line x = 0 pushes back every droplet reaching past it.  (Beyond the
corners that line lies inside the walls, so only the exit is closed; a gate
cut at |y| = w/2 would switch its force on and off under a droplet wedged
in a corner pocket, which then chatters there at ~g for ever and a
packing never settles.)

Walls push a droplet of radius R whose centre is at distance h < R, along the
wall's inward normal, with magnitude
    linear:  F0 (1 - h/R)           (the paper's R_wall = 0 reading)
    inverse: F0 (1/h - 1/R), h >= H_FLOOR
h is signed (negative once a centre is past a wall), so a droplet pushed
through a wall is pushed back harder, never pulled further out.

The geometry is packed into a small float array ``geom`` for the numba
kernels; ``Hopper`` is its readable twin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

F0 = 1.0  # contact force scale (fixes the force unit)
H_FLOOR = 0.01  # inverse wall law: distance floor keeping the force finite

# indices into the geom array (G_SIZE entries)
G_HW, G_HCH, G_COS, G_SIN, G_LEN, G_XMEET, G_LAW, G_BLOCKED, G_XOUT, G_OUTWALLS, G_SIZE = range(11)
LAW_LINEAR, LAW_INVERSE = 0, 1


@dataclass(frozen=True)
class Hopper:
    """Hopper geometry in simulation length units."""

    half_exit: float  # w/2
    half_channel: float  # W/2
    theta: float  # funnel wall angle to the flow axis, radians
    wall_law: str  # "linear" or "inverse"
    blocked: bool = False
    outlet_end: float = 0.0  # x = L d where droplets past the exit line are removed
    outlet_walls: bool = False  # walls |y| = w/2 from the exit corners to outlet_end

    @classmethod
    def from_params(cls, p, blocked: bool | None = None) -> Hopper:
        d = p.diameter
        return cls(
            half_exit=0.5 * p.hopper.exit_width * d,
            half_channel=0.5 * p.hopper.channel_width * d,
            theta=math.radians(p.hopper.angle_deg),
            wall_law=p.hopper.wall_force,
            blocked=p.hopper.exit_blocked if blocked is None else blocked,
            outlet_end=p.hopper.outlet_length * d,
            outlet_walls=p.hopper.outlet_walls,
        )

    @property
    def funnel_length(self) -> float:
        return (self.half_channel - self.half_exit) / math.sin(self.theta)

    @property
    def x_meet(self) -> float:
        """x where the funnel walls meet the channel walls (< 0)."""
        return -self.funnel_length * math.cos(self.theta)

    def as_array(self) -> np.ndarray:
        g = np.zeros(G_SIZE)
        g[G_HW] = self.half_exit
        g[G_HCH] = self.half_channel
        g[G_COS] = math.cos(self.theta)
        g[G_SIN] = math.sin(self.theta)
        g[G_LEN] = self.funnel_length
        g[G_XMEET] = self.x_meet
        g[G_LAW] = LAW_LINEAR if self.wall_law == "linear" else LAW_INVERSE
        g[G_BLOCKED] = 1.0 if self.blocked else 0.0
        g[G_XOUT] = self.outlet_end
        g[G_OUTWALLS] = 1.0 if self.outlet_walls else 0.0
        return g

    def region_area(self, depth: float) -> float:
        """Area of the hopper between the exit line and x = -depth."""
        t = math.tan(self.theta)
        u_meet = min(depth, -self.x_meet)
        funnel = 2.0 * (self.half_exit * u_meet + 0.5 * t * u_meet * u_meet)
        return funnel + 2.0 * self.half_channel * max(depth - u_meet, 0.0)


@njit(cache=True, inline="always")
def _push(h, R, law):
    """Magnitude of a wall's push on a droplet of radius R at signed distance h < R."""
    if law == LAW_LINEAR:
        return F0 * (1.0 - h / R)
    hh = h if h > H_FLOOR else H_FLOOR
    return F0 * (1.0 / hh - 1.0 / R)


@njit(cache=True, inline="always")
def _point_push(dx, dy, R, law, along_x):
    """Push of a point obstacle (an exit corner, an outlet wall's end) at offset -(dx, dy) from a droplet
    of radius R: (fx, fy, whether it touches).  A droplet centred on the point is pushed along x by
    ``along_x`` (-1: back into the hopper, +1: on out of the outlet)."""
    dist = math.sqrt(dx * dx + dy * dy)
    if not dist < R:
        return 0.0, 0.0, False
    f = _push(dist, R, law)
    if dist > 0.0:
        return f * dx / dist, f * dy / dist, True
    return along_x * f, 0.0, True


# Explicit fast-math flags, those of forces.contact_and_driving_forces (its caller in every step): numba
# lets a callee inherit its caller's fastmath unless the callee sets it, and keeps the first compilation,
# so without them the rounding of the wall force (1e-16, which a chaotic run grows) depended on which
# kernel happened to compile first, in this process or in the on-disk cache.
WALL_FASTMATH = {"contract", "arcp"}


@njit(cache=True, fastmath=WALL_FASTMATH)
def _outlet_wall_force(x, y, R, geom):
    """wall_force for a droplet past the exit line (x >= 0) between outlet walls.

    The walls y = +-hw for 0 <= x <= xo (inward normals -+y), then their end
    points; the gate too if the exit is blocked.
    """
    hw = geom[G_HW]
    xo = geom[G_XOUT]
    law = int(geom[G_LAW])
    fx = 0.0
    fy = 0.0
    side = 0
    for sgn in (1.0, -1.0):
        ys = sgn * y
        if x <= xo:
            h = hw - ys
            if h < R:
                fy += -_push(h, R, law) * sgn
                side |= 1 if sgn > 0 else 2
            continue
        px, py, touch = _point_push(x - xo, ys - hw, R, law, 1.0)
        if touch:
            fx += px
            fy += py * sgn
            side |= 1 if sgn > 0 else 2
    if geom[G_BLOCKED] != 0.0:
        fx -= _push(-x, R, law)
    return fx, fy, side


@njit(cache=True, fastmath=WALL_FASTMATH)
def wall_force(x, y, R, geom):
    """Total wall force on a droplet, and whether it touches the upper/lower side.

    Returns (fx, fy, side) with side bit 1 = touches an upper wall or corner,
    bit 2 = touches a lower one (used to find arches).
    """
    if geom[G_OUTWALLS] != 0.0 and x >= 0.0:
        # past the exit line only the outlet walls (and the gate) can touch
        return _outlet_wall_force(x, y, R, geom)
    hw = geom[G_HW]
    hch = geom[G_HCH]
    c = geom[G_COS]
    s = geom[G_SIN]
    L = geom[G_LEN]
    xm = geom[G_XMEET]
    law = int(geom[G_LAW])
    fx = 0.0
    fy = 0.0
    side = 0
    for sgn in (1.0, -1.0):
        ys = sgn * y  # mirror the lower half onto the upper one
        touching_funnel = False
        if x < 0.0:
            # upper funnel wall: corner (0, hw), direction (-c, s), inward normal (-s, -c)
            t = -x * c + (ys - hw) * s
            if t >= 0.0 and t <= L:
                h = -x * s - (ys - hw) * c
                if h < R:
                    f = _push(h, R, law)
                    fx += -s * f
                    fy += -c * f * sgn
                    touching_funnel = True
                    side |= 1 if sgn > 0 else 2
        if x <= xm:
            h = hch - ys
            if h < R:
                f = _push(h, R, law)
                fy += -f * sgn
                side |= 1 if sgn > 0 else 2
        if not touching_funnel:
            px, py, touch = _point_push(x, ys - hw, R, law, -1.0)
            if touch:
                fx += px
                fy += py * sgn
                side |= 1 if sgn > 0 else 2
    if geom[G_BLOCKED] != 0.0 and x > -R:
        fx -= _push(-x, R, law)
    return fx, fy, side


@njit(cache=True)
def _seg_dist(px, py, ax, ay, bx, by):
    ux = bx - ax
    uy = by - ay
    l2 = ux * ux + uy * uy
    t = ((px - ax) * ux + (py - ay) * uy) / l2
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    dx = px - ax - t * ux
    dy = py - ay - t * uy
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def wall_distance(x, y, geom):
    """Unsigned distance from a point to the nearest wall point (1-Lipschitz).

    Used to pick the droplets that need wall forces between neighbour-list
    rebuilds: a droplet farther than R + skin from every wall cannot touch one
    before it has moved skin/2.
    """
    hw = geom[G_HW]
    hch = geom[G_HCH]
    xm = geom[G_XMEET]
    best = 1e300
    for sgn in (1.0, -1.0):
        ys = sgn * y
        d = _seg_dist(x, ys, 0.0, hw, xm, hch)
        if d < best:
            best = d
        # channel wall: half-line x <= xm at y = hch
        if x <= xm:
            d = abs(hch - ys)
        else:
            d = math.sqrt((x - xm) ** 2 + (ys - hch) ** 2)
        if d < best:
            best = d
        if geom[G_OUTWALLS] != 0.0:
            d = _seg_dist(x, ys, 0.0, hw, geom[G_XOUT], hw)
            if d < best:
                best = d
    if geom[G_BLOCKED] != 0.0:
        best = min(best, abs(x))  # the gate: the whole line x = 0
    return best


@njit(cache=True, inline="always")
def removable(x, R, geom):
    """Whether a droplet at x leaves the simulation: wholly past the exit line and past the outlet's end.

    Written with ``&`` so that its Python twin ``removable.py_func`` takes arrays too: the engine's
    Python side uses that (a compiled call per droplet from Python costs more than the test).
    """
    return (x - R > 0.0) & (x > geom[G_XOUT])
