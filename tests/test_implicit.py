"""Backward-Euler steps (implicit.py): the exact map on a lone droplet, a rejected step, the jump length."""

import math

import numpy as np
import pytest
from conftest import SLOW, params

from hopperflow import implicit
from hopperflow.engine import Engine
from hopperflow.run import make_run
from hopperflow.state import M_WALL, O_EVALS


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


STEPPED = 200  # explicit steps in the tried implicit step (20 time units: it converges)


def _stepped_engine(small_packing, **dotted):
    """An engine of the small packing a while into a compliance run, with one implicit step tried."""
    p = params(SLOW, fastforward__enabled=True, **dotted)
    e = make_run(p, small_packing).e
    e.advance(2000)
    code, err, _ = e.implicit_step(STEPPED, p.fastforward)
    assert code == implicit.BE_CONVERGED
    return p, e


def _dense(apply, n):
    """The 2n x 2n matrix of a linear map on (n, 2) arrays (padded by one zero row, as the kernels expect)."""
    cols = []
    for k in range(2 * n):
        v = np.zeros((n + 1, 2))
        v[k // 2, k % 2] = 1.0
        cols.append(apply(v)[:n].ravel())
    return np.array(cols).T


def test_the_incomplete_factorization_is_symmetric_positive_definite_and_inverted_exactly(small_packing):
    """P = (D + L) D^-1 (D + L^T): L is the Jacobian's own lower block triangle (its pattern covers every
    coupling of J), P is symmetric positive definite, and _apply_ilu applies P^-1 to round-off."""
    p, e = _stepped_engine(small_packing, fastforward__preconditioner="ilu")
    iw, n, h = e.iwork, e.n, STEPPED * e.dt
    m = implicit.linearize(iw.x1, e.rad, n, e.inb, int(e.inb.meta[M_WALL]), e.geom, iw.pi, iw.pj, iw.pk, iw.wk,
                           iw.pq)
    k = implicit._factor_ilu(e.pos, e.rad, n, h, e.inb, iw.ncm, m, iw.pq, iw.pk, iw.wk, iw)
    assert k >= m > 0

    def jac(v):
        out = np.zeros_like(v)
        implicit.apply_jacobian(e.rad, n, iw.ncm, iw.ellm, h, m, iw.pi, iw.pj, iw.pk, iw.wk, v, out)
        return out

    J = _dense(jac, n)
    D = np.zeros((2 * n, 2 * n))
    L = np.zeros((2 * n, 2 * n))
    for i in range(n):
        D[2 * i:2 * i + 2, 2 * i:2 * i + 2] = np.linalg.inv(iw.pre[i].reshape(2, 2))
        for c in range(iw.cs[i], iw.cs[i + 1]):
            j = iw.cj[c]
            b = iw.cb[c]
            L[2 * j:2 * j + 2, 2 * i:2 * i + 2] = [[b[0], b[1]], [b[1], b[2]]]
    off = J - np.kron(np.eye(n), np.ones((2, 2))) * J
    # the factor's off-diagonal blocks are J's, and J couples no pair outside them
    assert np.allclose(np.tril(off), L, rtol=0, atol=1e-12 * np.abs(J).max())
    assert np.allclose(off, L + L.T, rtol=0, atol=1e-12 * np.abs(J).max())
    P = (D + L) @ np.linalg.inv(D) @ (D + L).T
    assert np.allclose(P, P.T, rtol=0, atol=1e-12 * np.abs(P).max())
    # the reduced diagonal is what makes P a factorization: P's diagonal blocks are J's (the blocks
    # symmetrized, as the walls' differenced ones are), wherever no block fell back to Jacobi's
    Js = 0.5 * (J + J.T)
    same = [i for i in range(n) if np.allclose(P[2 * i:2 * i + 2, 2 * i:2 * i + 2],
                                               Js[2 * i:2 * i + 2, 2 * i:2 * i + 2], rtol=1e-10, atol=0)]
    assert len(same) == n
    assert np.linalg.eigvalsh(0.5 * (P + P.T)).min() > 0
    r = np.random.default_rng(3).normal(size=(n + 1, 2))
    r[n] = 0.0
    z = np.zeros_like(r)
    implicit._apply_ilu(iw, n, (P @ r[:n].ravel()).reshape(n, 2), z)
    assert np.abs(z[:n] - r[:n]).max() < 1e-9 * np.abs(r).max()


def test_both_preconditioners_land_on_the_same_step(small_packing):
    """The preconditioner changes how CG gets there, not where Newton stops: the two steps agree far
    inside the error tolerance (each stops when its last correction is below NEWTON_RTOL x xtol), and the
    incomplete factorization needs fewer Jacobian products."""
    p, a = _stepped_engine(small_packing)
    _, b = _stepped_engine(small_packing, fastforward__preconditioner="ilu")
    assert np.array_equal(a.pos, b.pos)
    xtol = p.fastforward.xtol * p.droplets.radius_mean
    diff = np.abs(a.iwork.x1[:a.n] - b.iwork.x1[:b.n]).max()
    print("largest difference / xtol", diff / xtol, a.iwork.out, b.iwork.out)
    assert diff < 2 * implicit.NEWTON_RTOL * xtol
    assert b.iwork.out[O_EVALS] < a.iwork.out[O_EVALS]


def test_the_implicit_list_is_kept_while_it_holds_and_rebuilt_when_not(small_packing, monkeypatch):
    """reuse_list: a second try from the same state takes the list as it is and lands on the same step as a
    fresh list (a valid Verlet list lists the contacts in the same order); other droplets, or droplets
    moved a quarter skin from where it was built, get a fresh one."""
    from hopperflow import engine as engine_module

    p, e = _stepped_engine(small_packing, fastforward__reuse_list=True)
    first = e.iwork.x1[:e.n].copy()
    builds = []
    real = engine_module.fresh_list
    monkeypatch.setattr(engine_module, "fresh_list", lambda *a: builds.append(1) or real(*a))
    assert e.implicit_step(STEPPED, p.fastforward)[0] == implicit.BE_CONVERGED
    assert builds == [] and np.array_equal(e.iwork.x1[:e.n], first)
    e.inb.ref[3, 0] += 0.26 * e.inb_skin  # as if droplet 3 had moved that far since the build
    e.implicit_step(STEPPED, p.fastforward)
    assert len(builds) == 1 and np.array_equal(e.iwork.x1[:e.n], first)
    e.ids[0] = e.next_id  # another droplet in slot 0
    e.implicit_step(STEPPED, p.fastforward)
    assert len(builds) == 2


def test_the_preconditioner_key_offers_what_the_kernel_has():
    from hopperflow.params import SPEC

    assert SPEC["fastforward"]["preconditioner"].choices == implicit.PRECONDITIONERS
