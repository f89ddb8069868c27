"""Backward-Euler steps (implicit.py): the exact map on a lone droplet, a rejected step, the jump length."""

import math

import numpy as np
import pytest
from conftest import SLOW, params

from hopperflow import implicit
from hopperflow.engine import Engine
from hopperflow.run import make_run


def test_implicit_step_of_a_lone_droplet_is_the_exact_backward_euler_map():
    """A droplet pressed on the closed exit relaxes linearly: x' = -lam (x - x_eq), lam = F0/(b_plate R^3).

    Backward Euler maps x0 - x_eq to (x0 - x_eq)/(1 + lam h) exactly; at h = 50/lam (over 100 times the
    explicit RK4 limit) the step must land there and be stable.
    """
    R, g = 0.8, 0.05
    p = params({"hopper": {"exit_blocked": True}, "droplets": {"n": 1}, "driving": {"mode": "fixed", "g": g},
                "run": {"max_time": 1e9}})
    e = Engine(p, np.array([[-R, 0.3]]), np.array([R]), np.arange(1), np.random.default_rng(0), blocked=True)
    lam = 1.0 / R**3
    x_eq = -R * (1.0 - g * R * R)
    nsteps = round(50.0 / lam / e.dt)
    h = nsteps * e.dt
    code, err, _ = e.implicit_step(nsteps, p.fastforward)
    assert code == implicit.BE_CONVERGED
    x1 = e.iwork.x1[0]
    assert x1[0] - x_eq == pytest.approx((-R - x_eq) / (1.0 + lam * h), rel=1e-6)
    assert x1[1] == pytest.approx(0.3, abs=1e-12)  # no force across
    e.accept_implicit(nsteps)
    assert e.step == nsteps and e.time == nsteps * e.dt
    assert e.vel[0, 0] == pytest.approx((x1[0] + R) / h)
    assert err == pytest.approx(0.5 * h * abs(e.vel[0, 0]), rel=1e-12)  # v0 was 0


def test_a_rejected_step_leaves_the_state_untouched(small_packing):
    p = params(SLOW, fastforward__enabled=True, fastforward__max_newton=1, fastforward__max_cg=1)
    e = make_run(p, small_packing).e
    e.advance(500)
    st = e.state()
    code, err, _ = e.implicit_step(3000, p.fastforward)
    assert code != implicit.BE_CONVERGED and err == math.inf
    after = e.state()
    for k in ("pos", "vel", "step", "a_removed", "stages"):
        assert np.array_equal(np.asarray(st[k]), np.asarray(after[k])), k


def test_jump_length_follows_the_g_tolerance():
    ff = params({}).fastforward
    r, s, a0 = 1e-4, 1e-4, math.pi
    for a_exc in (0.0, 50.0, 1e4):
        T = implicit.jump_time(ff, r, s, a0, a_exc)
        dg = math.log1p(s * (a_exc + r * a0 * T)) - math.log1p(s * a_exc)
        assert dg <= ff.dg * (1 + 1e-12) and (T == ff.max_jump or dg > 0.99 * ff.dg)
