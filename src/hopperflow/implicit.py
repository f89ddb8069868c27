"""Large implicit steps for slow stretches: backward Euler by Newton-Krylov.

Between avalanches at low flux the hopper is nearly still: g creeps up,
droplets creep or slide at speeds ~1e-4 and below, and an explicit step is
capped by the stability limit of the fastest (contact) modes, ~1 time unit,
whatever the motion.  Backward Euler has no such cap (it is L-stable: the
fast modes relax to their slaved values in one step), so its step is set by
accuracy alone.

One step of length h from x0 solves
    M0 (x1 - x0) = h F(x1; g1)
with M0 the viscous matrix of the contacts at x0 (the exact scheme's
matrix, viscous.py) and g1 the driving at the step's end.  Newton on
R(x) = M0 (x - x0) - h F(x): each correction solves
    (M0 - h dF/dx) d = -R
by conjugate gradients (preconditioned by 2x2 block Jacobi, or by an
incomplete block factorization over the contacts), dF/dx
assembled analytically per contact (linearize) and, for the walls, by
central differences of the wall force.  M0 - h dF/dx is symmetric (up to
the differencing of the wall blocks), and positive definite unless the
packing has a mode growing faster than 1/h (an arch about to yield), where
CG meets negative curvature and the step is rejected.

Instability: near its yield point an arch has a mode growing at a small
rate lambda, which backward Euler would damp for h lambda > 2; the growth
rate is estimated from the Rayleigh quotients of the CG directions and of
the step, and steps with h lambda > GROWTH_LIMIT are rejected (shortened).

Accuracy: backward Euler's local error is about (h/2)|v1 - v0| per droplet,
v1 = (x1 - x0)/h and v0 the velocity entering the step; the run accepts a
step when the largest is below ``fastforward.xtol`` and scales h by
0.9 sqrt(xtol/error) (at most doubling).  As h -> infinity a step lands on
the force balance (the quasi-static limit), so a clog whose configuration
does not change costs a few long steps.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .driving import chamber_g, chamber_g_rate
from .forces import contact_and_driving_forces
from .hopper import F0, wall_force
from .state import M_WALL, O_EVALS, O_GROWTH, O_NEWTON
from .viscous import B_DROPLET, B_PLATE, apply_matrix

# be_step outcomes
BE_CONVERGED, BE_NONEWTON, BE_INDEFINITE, BE_CONTACTS, BE_EXIT, BE_SKIN = range(6)
# the conjugate gradients' preconditioner (fastforward.preconditioner)
PRECONDITIONERS = ("jacobi", "ilu")
PRE_JACOBI, PRE_ILU = range(2)
CG_RTOL = 1e-2  # inexact Newton: each linear solve to this relative residual
NEWTON_RTOL = 1e-2  # Newton stops when its largest correction is below this fraction of xtol
# largest h x growth rate accepted; below 1, BE amplifies a growing mode by 1/(1 - h lambda) >=
# exp(h lambda), never less than the dynamics does; 0.2 keeps that within 3% of it
GROWTH_LIMIT = 0.2


@njit(cache=True)
def _dot(a, b, n):
    s = 0.0
    for i in range(n):
        s += a[i, 0] * b[i, 0] + a[i, 1] * b[i, 1]
    return s


@njit(cache=True)
def linearize(x, rad, n, nb, n_wall, geom, pi, pj, pk, wk, pq):
    """The force Jacobian at x as pair blocks and wall blocks; returns the number of contacts.

    For a contact, F_i = f(d) u with u = (x_i - x_j)/d and f = F0 (1 - d/(R_i + R_j)), so
    dF_i/dx_i = f'(d) u u^T + (f/d)(I - u u^T) =: A (and dF_i/dx_j = -A); ``pk`` holds
    (A_xx, A_xy, A_yy) per contact and ``pq`` its position in the list.  Walls: the 2x2
    Jacobian of wall_force by central differences (it mixes funnel walls, channel walls and
    corners), ``wk``[i] per droplet (zero away from walls).  Returns -1 if ``pi`` is too short.
    """
    start, idx, wall_cand = nb.start, nb.idx, nb.wall
    m = 0
    for i in range(n):
        wk[i, 0] = 0.0
        wk[i, 1] = 0.0
        wk[i, 2] = 0.0
        wk[i, 3] = 0.0
        for q in range(start[i], start[i + 1]):
            j = idx[q]
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            sr = rad[i] + rad[j]
            d2 = dx * dx + dy * dy
            if d2 < sr * sr and d2 > 0.0:
                if m >= pi.shape[0]:
                    return -1
                d = math.sqrt(d2)
                ux = dx / d
                uy = dy / d
                fp = -F0 / sr
                fd = F0 * (1.0 / d - 1.0 / sr)
                pi[m] = i
                pj[m] = j
                pq[m] = q
                pk[m, 0] = fp * ux * ux + fd * (1.0 - ux * ux)
                pk[m, 1] = (fp - fd) * ux * uy
                pk[m, 2] = fp * uy * uy + fd * (1.0 - uy * uy)
                m += 1
    eps = 1e-6
    for q in range(n_wall):
        i = wall_cand[q]
        R = rad[i]
        ax, ay, _ = wall_force(x[i, 0] + eps, x[i, 1], R, geom)
        bx, by, _ = wall_force(x[i, 0] - eps, x[i, 1], R, geom)
        cx, cy, _ = wall_force(x[i, 0], x[i, 1] + eps, R, geom)
        ex, ey, _ = wall_force(x[i, 0], x[i, 1] - eps, R, geom)
        wk[i, 0] = (ax - bx) / (2 * eps)
        wk[i, 1] = (cx - ex) / (2 * eps)
        wk[i, 2] = (ay - by) / (2 * eps)
        wk[i, 3] = (cy - ey) / (2 * eps)
    return m


@njit(cache=True)
def apply_jacobian(rad, n, ncm, ellm, h, m, pi, pj, pk, wk, v, out):
    """out = (M0 - h dF/dx) v, from the viscous rows and the linearization; returns v.M0 v."""
    apply_matrix(rad, n, ncm, ellm, v, out)
    vmv = _dot(v, out, n)
    for i in range(n):
        out[i, 0] -= h * (wk[i, 0] * v[i, 0] + wk[i, 1] * v[i, 1])
        out[i, 1] -= h * (wk[i, 2] * v[i, 0] + wk[i, 3] * v[i, 1])
    for c in range(m):
        i = pi[c]
        j = pj[c]
        wx = v[i, 0] - v[j, 0]
        wy = v[i, 1] - v[j, 1]
        gx = h * (pk[c, 0] * wx + pk[c, 1] * wy)
        gy = h * (pk[c, 1] * wx + pk[c, 2] * wy)
        out[i, 0] -= gx
        out[i, 1] -= gy
        out[j, 0] += gx
        out[j, 1] += gy
    return vmv


@njit(cache=True)
def _diagonal_blocks(rad, n, h, ncm, m, pi, pj, pk, wk, pre, symmetric):
    """``pre`` = each droplet's 2x2 diagonal block of J = M0 - h dF/dx (its wall block symmetrized if
    ``symmetric``: the differenced wall Jacobian is symmetric only to its differencing)."""
    for i in range(n):
        dg = B_PLATE * rad[i] * rad[i] + B_DROPLET * ncm[i]
        pre[i, 0] = dg - h * wk[i, 0]
        if symmetric:
            pre[i, 1] = -0.5 * h * (wk[i, 1] + wk[i, 2])
            pre[i, 2] = pre[i, 1]
        else:
            pre[i, 1] = -h * wk[i, 1]
            pre[i, 2] = -h * wk[i, 2]
        pre[i, 3] = dg - h * wk[i, 3]
    for c in range(m):
        for e in (pi[c], pj[c]):
            pre[e, 0] -= h * pk[c, 0]
            pre[e, 1] -= h * pk[c, 1]
            pre[e, 2] -= h * pk[c, 1]
            pre[e, 3] -= h * pk[c, 2]


@njit(cache=True)
def _preconditioner(rad, n, h, ncm, m, pi, pj, pk, wk, pre):
    """``pre`` = the inverse of each droplet's 2x2 diagonal block of J = M0 - h dF/dx (block Jacobi)."""
    _diagonal_blocks(rad, n, h, ncm, m, pi, pj, pk, wk, pre, False)
    for i in range(n):
        # a droplet squeezed between neighbours has a negative tangential stiffness of its own; the
        # whole packing may still be stable (CG tells), so precondition it by its largest diagonal entry
        _invert_block(pre, i, B_PLATE * rad[i] * rad[i] + B_DROPLET * ncm[i])


@njit(cache=True)
def _invert_block(pre, i, fallback):
    """pre[i] := its inverse if it is positive definite, else the inverse of ``fallback`` x I."""
    det = pre[i, 0] * pre[i, 3] - pre[i, 1] * pre[i, 2]
    if not det > 0.0 or not pre[i, 0] > 0.0:
        big = max(pre[i, 0], pre[i, 3], fallback)
        pre[i, 0] = 1.0 / big
        pre[i, 1] = 0.0
        pre[i, 2] = 0.0
        pre[i, 3] = 1.0 / big
        return
    a00 = pre[i, 3] / det
    a01 = -pre[i, 1] / det
    a10 = -pre[i, 2] / det
    a11 = pre[i, 0] / det
    pre[i, 0] = a00
    pre[i, 1] = a01
    pre[i, 2] = a10
    pre[i, 3] = a11


@njit(cache=True)
def _factor_ilu(x0, rad, n, h, nb, ncm, m, pq, pk, wk, iw):
    """An incomplete block factorization of J = M0 - h dF/dx: returns its off-diagonal entries, or -1.

    The preconditioner is P = (D + L) D^-1 (D + L^T), L the strictly lower
    block triangle of J itself on the pairs in contact at the start (M0's
    drag) or at x1 (the Jacobian's), and D the diagonal blocks reduced as a
    block Cholesky factorization would reduce them without fill-in,
    D_j = J_jj - sum_(i<j) J_ij D_i^-1 J_ij (J's blocks are symmetric; the
    wall blocks, differenced, are symmetrized).  P is symmetric positive
    definite whenever every D_j is: a D_j that is not (a packing near its
    yield point, where J itself may be indefinite) is replaced by its largest
    diagonal entry, as block Jacobi does, so CG sees a positive definite
    preconditioner always and negative curvature comes from J alone.  Unlike
    block Jacobi it couples neighbours, the slow collective modes of a
    contact network that keep Jacobi-preconditioned CG iterating.
    ``iw.pre`` receives the inverted D, ``iw.cs``/``cj``/``cb`` the rows.
    """
    start, idx = nb.start, nb.idx
    pre, cs, cj, cb = iw.pre, iw.cs, iw.cj, iw.cb
    _diagonal_blocks(rad, n, h, ncm, m, iw.pi, iw.pj, pk, wk, pre, True)
    c = 0
    k = 0
    for i in range(n):
        cs[i] = k
        for q in range(start[i], start[i + 1]):
            j = idx[q]
            bxx = 0.0
            bxy = 0.0
            byy = 0.0
            hit = False
            if c < m and pq[c] == q:
                # the contact's force Jacobian off the diagonal: -h dF_i/dx_j = h A
                bxx = h * pk[c, 0]
                bxy = h * pk[c, 1]
                byy = h * pk[c, 2]
                hit = True
                c += 1
            dx = x0[i, 0] - x0[j, 0]
            dy = x0[i, 1] - x0[j, 1]
            sr = rad[i] + rad[j]
            d2 = dx * dx + dy * dy
            if d2 < sr * sr and d2 > 0.0:  # in M0: the pair drag's -B_DROPLET off the diagonal
                bxx -= B_DROPLET
                byy -= B_DROPLET
                hit = True
            if hit:
                if k >= cj.shape[0]:
                    return -1
                cj[k] = j
                cb[k, 0] = bxx
                cb[k, 1] = bxy
                cb[k, 2] = byy
                k += 1
    cs[n] = k
    for i in range(n):
        _invert_block(pre, i, B_PLATE * rad[i] * rad[i] + B_DROPLET * ncm[i])
        a00, a01, a10, a11 = pre[i, 0], pre[i, 1], pre[i, 2], pre[i, 3]
        for e in range(cs[i], cs[i + 1]):
            j = cj[e]
            bxx, bxy, byy = cb[e, 0], cb[e, 1], cb[e, 2]
            # D_j -= B D_i^-1 B (B = J_ij = J_ji, symmetric)
            t00 = a00 * bxx + a01 * bxy
            t01 = a00 * bxy + a01 * byy
            t10 = a10 * bxx + a11 * bxy
            t11 = a10 * bxy + a11 * byy
            pre[j, 0] -= bxx * t00 + bxy * t10
            pre[j, 1] -= bxx * t01 + bxy * t11
            pre[j, 2] -= bxy * t00 + byy * t10
            pre[j, 3] -= bxy * t01 + byy * t11
    return k


@njit(cache=True)
def _apply_ilu(iw, n, r, z):
    """z = P^-1 r for P = (D + L) D^-1 (D + L^T) (_factor_ilu): a forward and a backward sweep."""
    pre, cs, cj, cb = iw.pre, iw.cs, iw.cj, iw.cb
    for i in range(n):
        z[i, 0] = r[i, 0]
        z[i, 1] = r[i, 1]
    # (D + L) y = r: rows in order, each scattering its solved block to the rows below
    for i in range(n):
        yx = pre[i, 0] * z[i, 0] + pre[i, 1] * z[i, 1]
        yy = pre[i, 2] * z[i, 0] + pre[i, 3] * z[i, 1]
        z[i, 0] = yx
        z[i, 1] = yy
        for e in range(cs[i], cs[i + 1]):
            j = cj[e]
            z[j, 0] -= cb[e, 0] * yx + cb[e, 1] * yy
            z[j, 1] -= cb[e, 1] * yx + cb[e, 2] * yy
    # (D + L^T) z = D y: z_i = y_i - D_i^-1 sum_(j>i) J_ij z_j, rows in reverse
    for i in range(n - 1, -1, -1):
        sx = 0.0
        sy = 0.0
        for e in range(cs[i], cs[i + 1]):
            j = cj[e]
            sx += cb[e, 0] * z[j, 0] + cb[e, 1] * z[j, 1]
            sy += cb[e, 1] * z[j, 0] + cb[e, 2] * z[j, 1]
        z[i, 0] -= pre[i, 0] * sx + pre[i, 1] * sy
        z[i, 1] -= pre[i, 2] * sx + pre[i, 3] * sy


@njit(cache=True)
def _precondition(pre, r, z, i):
    z[i, 0] = pre[i, 0] * r[i, 0] + pre[i, 1] * r[i, 1]
    z[i, 1] = pre[i, 2] * r[i, 0] + pre[i, 3] * r[i, 1]


@njit(cache=True)
def _newton_correction(rad, n, h, m, iw, max_cg, grow, kind):
    """CG on J d = -R (J = M0 - h dF/dx, vectors in ``iw.vec``) to CG_RTOL relative residual.

    ``kind`` is the preconditioner (PRE_JACOBI: ``iw.pre`` per droplet, applied
    inside the vector loops; PRE_ILU: _apply_ilu after them).

    Returns (status, work, grow): status 0 converged or out of iterations,
    1 zero residual (x1 already solves the step), 2 negative curvature
    (``iw.out[O_GROWTH]`` then says how much shorter to go); work in
    Jacobian products; grow the largest growth rate seen along the CG
    directions.
    """
    R, d, r, z, p, q = iw.vec[0], iw.vec[1], iw.vec[2], iw.vec[3], iw.vec[4], iw.vec[5]
    pre = iw.pre
    for i in range(n):
        d[i, 0] = 0.0
        d[i, 1] = 0.0
        r[i, 0] = -R[i, 0]
        r[i, 1] = -R[i, 1]
        if kind == PRE_JACOBI:
            _precondition(pre, r, z, i)
    if kind == PRE_ILU:
        _apply_ilu(iw, n, r, z)
    for i in range(n):
        p[i, 0] = z[i, 0]
        p[i, 1] = z[i, 1]
    rz = _dot(r, z, n)
    r0 = math.sqrt(_dot(r, r, n))
    if r0 == 0.0:
        return 1, 0, grow
    work = 0
    for _ in range(max_cg):
        pmp = apply_jacobian(rad, n, iw.ncm, iw.ellm, h, m, iw.pi, iw.pj, iw.pk, iw.wk, p, q)
        work += 1
        pq = _dot(p, q, n)
        if not pq > 0.0:  # h x growth rate >= 1 along p: out says how much shorter to go
            iw.out[O_GROWTH] = (pmp - pq) / (h * pmp) if pmp > 0.0 else math.inf
            return 2, work, grow
        # growth rate of the dynamics along p (> 0: an unstable direction, an arch yielding)
        grow = max(grow, (pmp - pq) / (h * pmp)) if pmp > 0.0 else grow
        alpha = rz / pq
        for i in range(n):
            d[i, 0] += alpha * p[i, 0]
            d[i, 1] += alpha * p[i, 1]
            r[i, 0] -= alpha * q[i, 0]
            r[i, 1] -= alpha * q[i, 1]
            if kind == PRE_JACOBI:
                _precondition(pre, r, z, i)
        if kind == PRE_ILU:
            _apply_ilu(iw, n, r, z)
        if math.sqrt(_dot(r, r, n)) <= CG_RTOL * r0:
            break
        rz_new = _dot(r, z, n)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n):
            p[i, 0] = z[i, 0] + beta * p[i, 0]
            p[i, 1] = z[i, 1] + beta * p[i, 1]
    return 0, work, grow


@njit(cache=True)
def _predict(x0, v0, x1, h, n, half_skin):
    """x1 = x0 + h v0 (creep is smooth), or x0 if that would leave the neighbour list."""
    reach2 = 0.0
    for i in range(n):
        reach2 = max(reach2, (h * v0[i, 0]) ** 2 + (h * v0[i, 1]) ** 2)
    lead = h if reach2 < 0.25 * half_skin * half_skin else 0.0
    for i in range(n):
        x1[i, 0] = x0[i, 0] + lead * v0[i, 0]
        x1[i, 1] = x0[i, 1] + lead * v0[i, 1]


@njit(cache=True)
def _apply_correction(x0, x1, d, ref, n, half_skin2):
    """x1 += d; returns (code, largest |d|^2): BE_SKIN or BE_EXIT if x1 leaves the list or crosses the exit."""
    dmax2 = 0.0
    for i in range(n):
        x1[i, 0] += d[i, 0]
        x1[i, 1] += d[i, 1]
        d2 = d[i, 0] * d[i, 0] + d[i, 1] * d[i, 1]
        if d2 > dmax2:
            dmax2 = d2
        ex = x1[i, 0] - ref[i, 0]
        ey = x1[i, 1] - ref[i, 1]
        if ex * ex + ey * ey >= half_skin2:
            return BE_SKIN, dmax2
        if x0[i, 0] < 0.0 <= x1[i, 0]:
            return BE_EXIT, dmax2
    return BE_CONVERGED, dmax2


@njit(cache=True)
def be_step(x0, v0, rad, n, g, h, geom, nb, half_skin, w, iw, xtol, max_newton, max_cg, kind):
    """One backward-Euler step of length h from x0 into ``iw.x1`` (driving g held at the step's end).

    ``nb`` is the step's own NeighbourList, ``w`` the explicit Work (its
    force arrays F, nc, ell, S are borrowed) and ``iw`` the ImplicitWork
    (state.py).  ``iw.out`` = (Newton iterations, work in force-evaluation
    units: one per force evaluation and one per Jacobian product, and the
    largest growth rate lambda = -(v.K v)/(v.M0 v) seen along the CG
    directions and the step, K = -dF/dx).  Backward Euler damps a mode
    growing at rate lambda > 0 once h lambda > 2 (its factor 1/(1 - h lambda)
    has modulus < 1 there): a yielding arch would look stable, so the caller
    rejects steps with h lambda above GROWTH_LIMIT.

    ``iw.ncm``/``iw.ellm`` receive the contacts at x0 (the matrix M0).  Newton
    stops when the largest correction is below NEWTON_RTOL x ``xtol``; ``kind``
    is CG's preconditioner (PRE_JACOBI or PRE_ILU).
    Returns a BE_* code.
    """
    x1, R, d, q, F1, out = iw.x1, iw.vec[0], iw.vec[1], iw.vec[5], iw.vec[6], iw.out
    n_wall = nb.meta[M_WALL]
    # the matrix M0: the contacts at the start
    _, width = contact_and_driving_forces(x0, rad, n, g, nb.start, nb.idx, nb.inv, nb.wall, n_wall, geom,
                                          F1, iw.ncm, iw.ellm, False, iw.zero, w.S)
    evals = 1
    if width < 0:
        return BE_CONTACTS
    _predict(x0, v0, x1, h, n, half_skin)
    for a in range(iw.vec.shape[0]):
        iw.vec[a][n, 0] = 0.0
        iw.vec[a][n, 1] = 0.0
    newton_tol = NEWTON_RTOL * xtol
    grow = 0.0
    for it in range(max_newton):
        # residual R = M0 (x1 - x0) - h F(x1), and the Jacobian at x1
        contact_and_driving_forces(x1, rad, n, g, nb.start, nb.idx, nb.inv, nb.wall, n_wall, geom,
                                   F1, w.nc, w.ell, True, iw.zero, w.S)
        evals += 1
        m = linearize(x1, rad, n, nb, n_wall, geom, iw.pi, iw.pj, iw.pk, iw.wk, iw.pq)
        if m < 0:
            return BE_CONTACTS
        for i in range(n):
            d[i, 0] = x1[i, 0] - x0[i, 0]
            d[i, 1] = x1[i, 1] - x0[i, 1]
        apply_matrix(rad, n, iw.ncm, iw.ellm, d, R)
        for i in range(n):
            R[i, 0] -= h * F1[i, 0]
            R[i, 1] -= h * F1[i, 1]
        if kind == PRE_ILU:
            if _factor_ilu(x0, rad, n, h, nb, iw.ncm, m, iw.pq, iw.pk, iw.wk, iw) < 0:
                return BE_CONTACTS
        else:
            _preconditioner(rad, n, h, iw.ncm, m, iw.pi, iw.pj, iw.pk, iw.wk, iw.pre)
        status, work, grow = _newton_correction(rad, n, h, m, iw, max_cg, grow, kind)
        evals += work
        if status == 1:
            out[O_NEWTON] = it
            out[O_EVALS] = evals
            return BE_CONVERGED
        if status == 2:
            return BE_INDEFINITE
        code, dmax2 = _apply_correction(x0, x1, d, nb.ref, n, half_skin * half_skin)
        if code != BE_CONVERGED:
            return code
        if math.sqrt(dmax2) <= newton_tol:
            # and along the step itself, which follows an unstable mode once it dominates
            for i in range(n):
                d[i, 0] = x1[i, 0] - x0[i, 0]
                d[i, 1] = x1[i, 1] - x0[i, 1]
            dmd = apply_jacobian(rad, n, iw.ncm, iw.ellm, h, m, iw.pi, iw.pj, iw.pk, iw.wk, d, q)
            if dmd > 0.0:
                grow = max(grow, (dmd - _dot(d, q, n)) / (h * dmd))
            out[O_NEWTON] = it + 1
            out[O_EVALS] = evals + 1
            out[O_GROWTH] = grow
            return BE_CONVERGED
    return BE_NONEWTON


@njit(cache=True)
def step_error(x0, x1, v0, h, n):
    """Backward Euler's local error estimate: max over droplets of (h/2) |v1 - v0|."""
    e2 = 0.0
    for i in range(n):
        ex = (x1[i, 0] - x0[i, 0]) / h - v0[i, 0]
        ey = (x1[i, 1] - x0[i, 1]) / h - v0[i, 1]
        s = ex * ex + ey * ey
        if s > e2:
            e2 = s
    return 0.5 * h * math.sqrt(e2)


def jump_time(ff, rate: float, stiffness: float, a0: float, a_excess: float) -> float:
    """The stretch over which g = ln(1 + s A_excess) rises by ``ff.dg`` if nothing leaves (a step's cap).

    dg/dt is driving.chamber_g_rate.
    """
    return min(ff.dg / chamber_g_rate(rate, stiffness, a0, a_excess), ff.max_jump)


def interpolate_samples(t0, t1, a_out0, a_out1, phi0, phi1, times, rate, stiffness, a0, a_excess0=0.0,
                        fixed_g=None):
    """g, A_excess, A_out and phi at ``times`` inside an implicit step (linear in its end states).

    Backward Euler moves every droplet on a straight line at the step's mean
    velocity, so A_out and phi are interpolated linearly too; A_excess and g
    then follow exactly from the clock (at fixed g: g = ``fixed_g``, A_excess
    recorded as 0, as the explicit samples do).
    """
    times = np.asarray(times, float)
    w = (times - t0) / (t1 - t0) if t1 > t0 else np.ones_like(times)
    a_out = a_out0 + w * (a_out1 - a_out0)
    if fixed_g is not None:
        a_exc = np.zeros_like(times)
        g = np.full_like(times, fixed_g)
    else:
        a_exc = rate * a0 * times + a_excess0 - a_out
        g = chamber_g(a_exc, stiffness)
    phi = phi0 + w * (phi1 - phi0)
    return g, a_exc, a_out, phi
