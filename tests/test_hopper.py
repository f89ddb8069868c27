"""Hopper geometry (hopper.py): the wall laws, the closed exit's gate, the exit region's area."""

import math

import numpy as np
import pytest

from hopperflow.hopper import Hopper, wall_distance, wall_force


def test_wall_laws_push_inward_and_vanish_at_contact():
    hop = Hopper(half_exit=1.4, half_channel=20.0, theta=math.radians(56), wall_law="linear")
    g = hop.as_array()
    # a droplet near the upper channel wall, far back
    fx, fy, side = wall_force(-200.0, 19.5, 1.0, g)
    assert fx == 0.0 and fy == pytest.approx(-(1 - 0.5), rel=1e-14) and side == 1
    fx, fy, side = wall_force(-200.0, -19.0, 1.0, g)
    assert (fx, fy, side) == (0.0, 0.0, 0)  # exactly touching: no force
    # on the upper funnel wall: the push is along the inward normal (-sin, -cos)
    t, h = 3.0, 0.4
    s, c = math.sin(hop.theta), math.cos(hop.theta)
    x, y = -t * c - h * s, 1.4 + t * s - h * c
    fx, fy, side = wall_force(x, y, 1.0, g)
    assert (fx, fy) == pytest.approx((-s * 0.6, -c * 0.6), rel=1e-12) and side == 1
    # inverse law: F0 (1/h - 1/R)
    gi = Hopper(1.4, 20.0, math.radians(56), "inverse").as_array()
    fx, fy, _ = wall_force(-200.0, 19.5, 1.0, gi)
    assert fy == pytest.approx(-(1 / 0.5 - 1), rel=1e-14)
    # corner obstacle for a droplet past the exit line, away from the funnel wall
    fx, fy, side = wall_force(0.3, 1.4 + 0.4, 1.0, g)
    dist = math.hypot(0.3, 0.4)
    assert (fx, fy) == pytest.approx((0.3 / dist * (1 - dist), 0.4 / dist * (1 - dist)), rel=1e-12) and side == 1
    # nothing beyond the exit away from the corners
    assert wall_force(2.0, 0.0, 1.0, g) == (0.0, 0.0, 0)


def test_gate_force_is_continuous_across_the_exit_corners():
    """The closed exit's gate is the whole line x = 0.  Cut at |y| = w/2, its push (here
    F0 (1 - 0.82/0.975) = 0.16) switched on and off under a droplet wedged in a corner
    pocket: at 500 droplets such a droplet chattered at ~g for 2e5 time units and the
    packing never settled."""
    hop = Hopper(half_exit=1.4, half_channel=20.0, theta=math.radians(56), wall_law="linear", blocked=True)
    g = hop.as_array()
    x, R = -0.82, 0.975
    ys = np.linspace(1.4 - 0.05, 1.4 + 0.05, 201)
    fx = np.array([wall_force(x, y, R, g)[0] for y in ys])
    fy = np.array([wall_force(x, y, R, g)[1] for y in ys])
    # Lipschitz: the linear law's forces change by at most |dy|/R per unit force direction
    step = ys[1] - ys[0]
    assert np.abs(np.diff(fx)).max() < 2 * step / R and np.abs(np.diff(fy)).max() < 2 * step / R
    # the gate's own share is F0 (1 - h/R) wherever the droplet is, at the exit or in a pocket
    open_g = Hopper(1.4, 20.0, math.radians(56), "linear").as_array()
    for y in (0.0, 1.4 + 0.03):
        gate = wall_force(x, y, R, g)[0] - wall_force(x, y, R, open_g)[0]
        assert gate == pytest.approx(-(1 - 0.82 / R), rel=1e-12)
    # and the distance used to pick wall candidates never exceeds the gate's
    assert wall_distance(x, 1.4 + 0.03, g) <= 0.82 + 1e-15


def test_exit_region_area_matches_a_polygon():
    hop = Hopper(half_exit=1.4, half_channel=10.0, theta=math.radians(56), wall_law="linear")
    for depth in (1.0, 4.0, -hop.x_meet, 12.0):
        xs = np.linspace(-depth, 0.0, 20001)
        half = np.minimum(hop.half_exit + (-xs) * math.tan(hop.theta), hop.half_channel)
        assert hop.region_area(depth) == pytest.approx(np.trapezoid(2 * half, xs), rel=1e-6)
