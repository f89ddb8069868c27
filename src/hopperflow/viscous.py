"""Velocities from forces: the overdamped balance of the bubble model.

For every droplet the forces sum to zero,
    F_i - b_plate R_i^2 v_i + b sum_j (v_j - v_i) = 0   (j over contacts),
i.e. the sparse symmetric positive-definite system
    (b_plate R_i^2 + b n_i) v_i - b sum_j v_j = F_i,
the same matrix for both components.  It depends only on *which* pairs
overlap, not on their distances.

- ``exact_velocities``: Jacobi-preconditioned conjugate gradients on both
  components at once, warm-started from the previous velocities, until
  ||residual||_2 <= tol ||F||_2.
- ``lagged_velocities``: one Jacobi sweep using the neighbours' previous
  velocities (the classic codes' scheme): cheap, approximate.

The contacts arrive as padded rows (``ell``, see forces.py): row i lists
the n_i droplets touching i, then the dummy index n up to the row width;
the work arrays keep a zero row n for the padding to point at.
"""

from __future__ import annotations

import math

from numba import njit

B_DROPLET = 1.0  # droplet-droplet drag coefficient (fixes the time unit with F0)
B_PLATE = 1.0  # plate drag coefficient per R^2


@njit(cache=True)
def lagged_velocities(F, S, rad, n, nc, v):
    """v_i = (F_i + b S_i) / (b_plate R_i^2 + b n_i), S_i = sum of the neighbours'
    previous velocities (accumulated by the force kernel)."""
    for i in range(n):
        inv = 1.0 / (B_PLATE * rad[i] * rad[i] + B_DROPLET * nc[i])
        v[i, 0] = (F[i, 0] + B_DROPLET * S[i, 0]) * inv
        v[i, 1] = (F[i, 1] + B_DROPLET * S[i, 1]) * inv


@njit(cache=True, inline="always")
def row_sum(x, ell, i, w):
    """Sum of x over the first w entries of row i of ``ell`` (both components)."""
    s0 = 0.0
    s1 = 0.0
    for c in range(w):
        j = ell[i, c]
        s0 += x[j, 0]
        s1 += x[j, 1]
    return s0, s1


@njit(cache=True)
def apply_matrix(rad, n, nc, ell, x, y):
    """y = A x for the viscous matrix A (rows of ``ell``, n_i entries each)."""
    for i in range(n):
        dg = B_PLATE * rad[i] * rad[i] + B_DROPLET * nc[i]
        s0, s1 = row_sum(x, ell, i, nc[i])
        y[i, 0] = dg * x[i, 0] - B_DROPLET * s0
        y[i, 1] = dg * x[i, 1] - B_DROPLET * s1


@njit(cache=True)
def exact_velocities(F, rad, n, nc, ell, w, v, tol, max_iter, r, z, p, q, dinv):
    """Solve A v = F in place (v holds the initial guess): Jacobi-preconditioned CG.

    Both components run their own CG recurrences over the shared matrix and
    stop together when ||r||_2 <= tol ||F||_2 over both.  One iteration is two
    passes: a gather pass computing w = A z and with it p = z + beta p,
    q = A p = w + beta q and p.q; then the updates of v, r and z.  The work
    arrays have a row n kept at zero, the target of the padding in ``ell``.
    Returns the number of iterations, or -1 if ``max_iter`` was reached first.
    """
    fnorm2 = 0.0
    for i in range(n):
        dinv[i] = 1.0 / (B_PLATE * rad[i] * rad[i] + B_DROPLET * nc[i])
        fnorm2 += F[i, 0] * F[i, 0] + F[i, 1] * F[i, 1]
    target2 = tol * tol * fnorm2
    v[n, 0] = 0.0
    v[n, 1] = 0.0
    z[n, 0] = 0.0
    z[n, 1] = 0.0
    rr = 0.0
    rz0 = 0.0
    rz1 = 0.0
    for i in range(n):
        s0, s1 = row_sum(v, ell, i, w)
        dg = B_PLATE * rad[i] * rad[i] + B_DROPLET * nc[i]
        r0 = F[i, 0] - (dg * v[i, 0] - B_DROPLET * s0)
        r1 = F[i, 1] - (dg * v[i, 1] - B_DROPLET * s1)
        r[i, 0] = r0
        r[i, 1] = r1
        z0 = dinv[i] * r0
        z1 = dinv[i] * r1
        z[i, 0] = z0
        z[i, 1] = z1
        p[i, 0] = 0.0
        p[i, 1] = 0.0
        q[i, 0] = 0.0
        q[i, 1] = 0.0
        rr += r0 * r0 + r1 * r1
        rz0 += r0 * z0
        rz1 += r1 * z1
    if rr <= target2:
        return 0
    b0 = 0.0
    b1 = 0.0
    for it in range(1, max_iter + 1):
        pq0 = 0.0
        pq1 = 0.0
        for i in range(n):
            s0, s1 = row_sum(z, ell, i, w)
            dg = B_PLATE * rad[i] * rad[i] + B_DROPLET * nc[i]
            p0 = z[i, 0] + b0 * p[i, 0]
            p1 = z[i, 1] + b1 * p[i, 1]
            q0 = dg * z[i, 0] - B_DROPLET * s0 + b0 * q[i, 0]
            q1 = dg * z[i, 1] - B_DROPLET * s1 + b1 * q[i, 1]
            p[i, 0] = p0
            p[i, 1] = p1
            q[i, 0] = q0
            q[i, 1] = q1
            pq0 += p0 * q0
            pq1 += p1 * q1
        a0 = rz0 / pq0 if pq0 > 0.0 else 0.0
        a1 = rz1 / pq1 if pq1 > 0.0 else 0.0
        rr = 0.0
        nz0 = 0.0
        nz1 = 0.0
        for i in range(n):
            v[i, 0] += a0 * p[i, 0]
            v[i, 1] += a1 * p[i, 1]
            r0 = r[i, 0] - a0 * q[i, 0]
            r1 = r[i, 1] - a1 * q[i, 1]
            r[i, 0] = r0
            r[i, 1] = r1
            z0 = dinv[i] * r0
            z1 = dinv[i] * r1
            z[i, 0] = z0
            z[i, 1] = z1
            rr += r0 * r0 + r1 * r1
            nz0 += r0 * z0
            nz1 += r1 * z1
        if rr <= target2:
            return it
        b0 = nz0 / rz0 if rz0 > 0.0 else 0.0
        b1 = nz1 / rz1 if rz1 > 0.0 else 0.0
        rz0 = nz0
        rz1 = nz1
    return -1


@njit(cache=True)
def residual_norm(F, rad, n, nc, ell, v, q):
    """||F - A v||_2 / ||F||_2 (for tests and diagnostics)."""
    apply_matrix(rad, n, nc, ell, v, q)
    num = 0.0
    den = 0.0
    for i in range(n):
        num += (F[i, 0] - q[i, 0]) ** 2 + (F[i, 1] - q[i, 1]) ** 2
        den += F[i, 0] ** 2 + F[i, 1] ** 2
    return math.sqrt(num / den) if den > 0.0 else math.sqrt(num)
