"""The viscous solve (viscous.py): the exact solver's tolerance and a direct sparse solve, the lagged Jacobi sweep."""

import numpy as np
from conftest import _build, _contacts, _forces, _pairs, free_engine

from hopperflow.viscous import exact_velocities, lagged_velocities, residual_norm


def test_exact_solver_meets_its_tolerance(jammed):
    from hopperflow.engine import Engine

    p, pk = jammed
    for tol in (1e-6, 1e-8, 1e-11):
        e = Engine(p.replace({"integrator.tol": tol}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
        _m, w = _forces(e, g=0.01)
        b, n = e.work, e.n
        v = np.zeros((n + 1, 2))
        it = exact_velocities(b.F, e.rad, n, b.nc, b.ell, w, v, tol, 1000, *b.cg, b.dinv)
        assert it > 0
        assert residual_norm(b.F, e.rad, n, b.nc, b.ell, v, b.cg[3]) <= tol


def test_exact_velocities_match_a_direct_sparse_solve(jammed):
    from hopperflow import reference
    from hopperflow.engine import Engine

    p, pk = jammed
    e = Engine(p.replace({"integrator.tol": 1e-12}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
    _m, w = _forces(e, g=0.01)
    b, n = e.work, e.n
    v = np.zeros((n + 1, 2))
    exact_velocities(b.F, e.rad, n, b.nc, b.ell, w, v, 1e-12, 1000, *b.cg, b.dinv)
    ref = reference.velocities(e.pos[:n], e.rad[:n], 0.01, e.hopper)
    assert np.abs(v[:n] - ref).max() < 1e-10 * np.abs(ref).max()


def test_lagged_agrees_with_exact_on_a_jammed_packing(jammed):
    """Stated bound: over 200 time units of compaction under g = 0.01 the
    lagged scheme's positions stay within 2% of the distance droplets moved."""
    from hopperflow.engine import Engine

    p, pk = jammed
    runs = {}
    for visc in ("exact", "lagged"):
        e = Engine(p.replace({"integrator.viscous": visc}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
        e.advance(2000)
        runs[visc] = e.pos[: e.n].copy()
    moved = np.hypot(*(runs["exact"] - pk["pos"]).T).max()
    diff = np.hypot(*(runs["lagged"] - runs["exact"]).T).max()
    assert moved > 1e-2
    assert diff < 0.02 * moved


def test_lagged_is_one_jacobi_sweep():
    e = free_engine([[0.0, 0.0], [1.5, 0.0], [0.0, 1.7]], [1.0, 0.9, 1.1])
    prev = np.array([[0.1, 0.2], [0.3, -0.1], [0.0, 0.05]])
    _, nw = _build(e)
    pairs = (_contacts(e, 0.02, nw), _pairs(e))[1]
    _contacts(e, 0.02, nw, lag=True, v_prev=prev)
    b = e.work
    v = np.zeros((3, 2))
    lagged_velocities(b.F, b.S, e.rad, 3, b.nc, v)
    assert pairs == {(0, 1), (0, 2)}
    for i in range(3):
        nb = [j for a, j in pairs if a == i] + [a for a, j in pairs if j == i]
        expect = (b.F[i] + prev[nb].sum(0)) / (e.rad[i] ** 2 + len(nb))
        assert np.allclose(v[i], expect, rtol=1e-14, atol=0)
