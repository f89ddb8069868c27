"""Putting droplets into the hopper without overlap.

``back_position`` is the replacement rule (docs/model.md, "Exits and outflow bookkeeping"): a droplet of radius R
at transverse position y slides in from the open back (x -> -inf) along +x
and stops at its first contact with a droplet already present, or with the
funnel walls if nothing is in its way.  It never overlaps anything.
``deposit`` fills an empty hopper by repeating this N times (a random
sequential "rain" of droplets onto the closed exit), the start of a packing.
"""

from __future__ import annotations

import math

import numpy as np

from .hopper import Hopper
from .radii import draw_radii


def wall_limit_x(hopper: Hopper, R: float, y: float) -> float:
    """Largest x at which a disk (R, y) fits inside the hopper, behind the exit.

    The disk must clear both funnel walls (as lines: the hopper widens going
    back, so clearing the line clears the segment and the corners) and must
    not reach past the exit line (x <= -R).
    """
    s, c = math.sin(hopper.theta), math.cos(hopper.theta)
    hw = hopper.half_exit
    x = -R
    for ys in (y, -y):
        # inward distance to the funnel line: h = -x s - (ys - hw) c >= R
        x = min(x, (-R - (ys - hw) * c) / s)
    return x


def back_position(pos: np.ndarray, rad: np.ndarray, R: float, y: float, hopper: Hopper) -> float:
    """x where a droplet (R, y) entering from the back first touches something."""
    x = wall_limit_x(hopper, R, y)
    if pos.shape[0]:
        dy = y - pos[:, 1]
        s = R + rad
        strip = np.abs(dy) < s
        if strip.any():
            touch = pos[strip, 0] - np.sqrt(s[strip] ** 2 - dy[strip] ** 2)
            x = min(x, float(touch.min()))
    return x


def random_y(rng: np.random.Generator, R: float, hopper: Hopper) -> float:
    """Uniform transverse position of a disk of radius R inside the channel."""
    span = hopper.half_channel - R
    return float(rng.uniform(-span, span))


def place_at_back(rng, pos, rad, R, hopper: Hopper) -> tuple[float, float]:
    """Position for a replacement droplet of radius R: random y, touching from behind."""
    y = random_y(rng, R, hopper)
    return back_position(pos, rad, R, y, hopper), y


def deposit(rng: np.random.Generator, radii: np.ndarray, hopper: Hopper) -> np.ndarray:
    """Drop the droplets in one at a time from the back onto the closed exit."""
    pos = np.zeros((radii.size, 2))
    for i, R in enumerate(radii):
        pos[i] = place_at_back(rng, pos[:i], radii[:i], R, hopper)
    return pos


def fresh_droplet(rng, p, pos, rad, hopper):
    """A replacement: a fresh radius from the distribution, placed at the back."""
    R = float(draw_radii(rng, 1, p.droplets.radius_mean, p.droplets.polydispersity)[0])
    x, y = place_at_back(rng, pos, rad, R, hopper)
    return R, x, y
