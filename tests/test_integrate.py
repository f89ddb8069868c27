"""Explicit RK stepping (integrate.py): analytic pair relaxation, a lone droplet at speed g, convergence orders,
rk4 against the numpy reference."""

import math

import numpy as np
import pytest
from conftest import free_engine, params


def test_pair_separation_follows_the_analytic_solution():
    """Two overlapping droplets: u = R1 + R2 - d decays as exp(-lambda t),
    lambda = (R1^2 + R2^2) / ((R1 + R2) D), D = (b_p R1^2 + b)(b_p R2^2 + b) - b^2."""
    R1, R2, d0 = 1.0, 0.8, 1.2
    s = R1 + R2
    D = (R1**2 + 1) * (R2**2 + 1) - 1
    lam = (R1**2 + R2**2) / (s * D)
    # tight solver tolerance: the default 1e-8 alone gives relative errors ~1e-9
    e = free_engine([[0.0, 0.0], [d0, 0.0]], [R1, R2], integrator__dt=0.01, integrator__tol=1e-13)
    e.advance(500)
    d = e.pos[1, 0] - e.pos[0, 0]
    u = (s - d0) * math.exp(-lam * e.time)
    assert s - d == pytest.approx(u, rel=1e-9)
    assert abs(e.pos[0, 1]) < 1e-15 and abs(e.pos[1, 1]) < 1e-15
    # the plate drags: the weighted centre R1^2 x1 + R2^2 x2 does not move
    c = R1**2 * (e.pos[0, 0] + 1000) + R2**2 * (e.pos[1, 0] + 1000)
    assert c == pytest.approx(R2**2 * d0, abs=1e-10)


def test_isolated_droplet_moves_at_speed_g():
    for R in (0.7, 1.0, 1.3):
        e = free_engine([[0.0, 0.0]], [R], driving__g=0.037)
        e.advance(1000)
        # 1000 additions at |x| ~ 1000 (ulp 1.1e-13) round to at most ~1e-10
        assert e.pos[0, 0] - (-1000.0) == pytest.approx(0.037 * e.time, abs=1e-10)
        assert e.vel[0, 0] == pytest.approx(0.037, rel=1e-12)


def _pair_error(method, dt, T=4.0):
    R1, R2, d0 = 1.0, 0.8, 1.0
    s = R1 + R2
    lam = (R1**2 + R2**2) / (s * ((R1**2 + 1) * (R2**2 + 1) - 1))
    e = free_engine([[0.0, 0.0], [d0, 0.0]], [R1, R2], integrator__dt=dt, integrator__method=method,
                    integrator__tol=1e-14)
    e.advance(round(T / dt))
    return abs((s - (e.pos[1, 0] - e.pos[0, 0])) - (s - d0) * math.exp(-lam * T))


@pytest.mark.parametrize("method,order", [("rk4", 4), ("rk2", 2), ("euler", 1)])
def test_convergence_order_on_pair_relaxation(method, order):
    e1, e2 = _pair_error(method, 0.4), _pair_error(method, 0.2)
    assert e1 / e2 == pytest.approx(2**order, rel=0.12)


@pytest.mark.parametrize("method,order", [("rk4", 4), ("rk2", 2), ("euler", 1)])
def test_convergence_order_with_time_dependent_compliance_drive(method, order):
    """An isolated droplet far from the exit under g(t) = ln(1 + c t), c = s r a0
    (nothing flows out): x(T) - x(0) = ((1 + cT) ln(1 + cT) - cT) / c."""
    def err(dt):
        p = params({"hopper": {"channel_width": 400.0}, "driving": {"rate": 1.0, "stiffness": 0.1},
                    "integrator": {"dt": dt, "method": method}})
        from hopperflow.engine import Engine

        e = Engine(p, np.array([[-1000.0, 0.0]]), np.array([1.0]), np.arange(1), np.random.default_rng(0))
        T = 8.0
        e.advance(round(T / dt))
        c = p.driving.stiffness * p.driving.rate * p.a0
        exact = ((1 + c * T) * math.log1p(c * T) - c * T) / c
        return abs(e.pos[0, 0] + 1000.0 - exact)

    assert err(0.4) / err(0.2) == pytest.approx(2**order, rel=0.15)


def test_numba_rk4_step_matches_numpy_reference(jammed):
    from hopperflow import reference
    from hopperflow.engine import Engine

    p, pk = jammed
    e = Engine(p.replace({"integrator.tol": 1e-13}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
    x0 = e.pos[: e.n].copy()
    e.advance(1)
    ref = reference.rk4_step(x0, e.rad[: e.n], 0.0, e.dt, p, e.hopper)
    assert np.abs(e.pos[: e.n] - ref).max() < 1e-12
