"""Time stepping: explicit Runge-Kutta on dr/dt = v(r, t).

The velocity function is the bubble model's: g(t, r) from the driving
(evaluated at every stage from that stage's time and positions), forces, then
the viscous solve (exact or lagged).  Methods:
    euler  r' = r + dt k1
    rk2    midpoint: k2 at (t + dt/2, r + dt/2 k1); r' = r + dt k2
    rk4    classic:  r' = r + dt/6 (k1 + 2 k2 + 2 k3 + k4)   (the reference)
Time is kept as step count x dt, never accumulated.

``advance`` runs many steps inside numba and returns to Python only for
events it cannot handle itself (a droplet wholly past the exit needs a
replacement drawn from the run's RNG; a buffer is full; an error).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .driving import D_BLOCKED, driving_g
from .forces import contact_and_driving_forces
from .neighbours import build_neighbours, max_displacement2
from .viscous import exact_velocities, lagged_velocities

METHODS = {"euler": 0, "rk2": 1, "rk4": 2}
VISCOUS = {"exact": 0, "lagged": 1}
MAX_CONTACTS = 24  # contacts one droplet may have (2D disks: about 6 at most)

# return codes of advance()
(RET_DONE, RET_REMOVE, RET_NONFINITE, RET_RUNAWAY, RET_NOCONV, RET_LOGDOMAIN, RET_EXITBUF, RET_NBCAP,
 RET_CONTACTS) = range(9)
# ctrl array layout
C_DT, C_METHOD, C_VISCOUS, C_TOL, C_MAXIT, C_SKIN = range(6)
# stats (int64) layout
S_STEPS, S_REBUILDS, S_ITERS, S_SOLVES, S_MAXITERS, S_REDOS = range(6)
# info (float) layout
I_VMAX, I_ERR_DROPLET, I_ERR_VALUE, I_G, I_NEED = range(5)


class Buffers:
    """Work arrays for the kernels, sized for ``cap`` droplets."""

    def __init__(self, cap: int):
        self.k = np.zeros((4, cap + 1, 2))
        self.xs = np.zeros((cap, 2))
        self.xnew = np.zeros((cap, 2))
        self.F = np.zeros((cap + 1, 2))
        self.nc = np.zeros(cap, np.int64)
        # each droplet's contacts, padded (forces.py); row cap is the zero target
        self.ell = np.zeros((cap + 1, MAX_CONTACTS), np.int64)
        self.S = np.zeros((cap + 1, 2))
        self.cg = tuple(np.zeros((cap + 1, 2)) for _ in range(4))
        self.dinv = np.zeros(cap)
        self.nb_start = np.zeros(cap + 1, np.int64)
        self.nb_idx = np.zeros(16 * cap + 64, np.int64)
        self.nb_inv = np.zeros(16 * cap + 64)
        self.ref_pos = np.zeros((cap, 2))
        self.wall_cand = np.zeros(cap, np.int64)
        self.nb_meta = np.zeros(3, np.int64)  # [n_pairs, n_wall, valid]


@njit(cache=True)
def velocity(pos, rad, n, t, geom, drive, ctrl, nb, wall_cand, n_wall, F, nc, ell, S,
             v_prev, v, cg, dinv, stats, info):
    """Stage velocity v(pos, t) into ``v``; returns an error code (0 = fine).

    ``nb`` = (start, idx, inv_s) is the neighbour list.  Lagged: one Jacobi
    sweep over ``v_prev``.  Exact: ``v`` must hold the solve's initial guess.
    """
    g, a_exc = driving_g(pos, rad, n, t, drive)
    if math.isnan(g):
        info[I_ERR_VALUE] = a_exc
        return RET_LOGDOMAIN
    info[I_G] = g
    lag = int(ctrl[C_VISCOUS]) == 1
    m, w = contact_and_driving_forces(pos, rad, n, g, nb[0], nb[1], nb[2], wall_cand, n_wall, geom,
                                      F, nc, ell, lag, v_prev, S)
    if w < 0:
        return RET_CONTACTS
    if lag:
        lagged_velocities(F, S, rad, n, nc, v)
        return 0
    it = exact_velocities(F, rad, n, nc, ell, w, v, ctrl[C_TOL], int(ctrl[C_MAXIT]),
                          cg[0], cg[1], cg[2], cg[3], dinv)
    stats[S_SOLVES] += 1
    if it < 0:
        stats[S_ITERS] += int(ctrl[C_MAXIT])
        return RET_NOCONV
    stats[S_ITERS] += it
    if it > stats[S_MAXITERS]:
        stats[S_MAXITERS] = it
    return 0


@njit(cache=True)
def _lincomb(n, out, a, ca, b, cb):
    """out = ca a + cb b over the first n rows (stage positions, updates, solver guesses)."""
    for i in range(n):
        out[i, 0] = ca * a[i, 0] + cb * b[i, 0]
        out[i, 1] = ca * a[i, 1] + cb * b[i, 1]


@njit(cache=True)
def _stage_positions(n, xs, pos, k, h, ref_pos):
    """xs = pos + h k, and the largest squared displacement of xs since the list was built (one pass)."""
    best = 0.0
    for i in range(n):
        x = pos[i, 0] + h * k[i, 0]
        y = pos[i, 1] + h * k[i, 1]
        xs[i, 0] = x
        xs[i, 1] = y
        dx = x - ref_pos[i, 0]
        dy = y - ref_pos[i, 1]
        d2 = dx * dx + dy * dy
        if d2 > best:
            best = d2
    return best


@njit(cache=True)
def take_step(pos, rad, n, step, geom, drive, ctrl, nb, wall_cand, n_wall, ref_pos,
              vel, k, xs, xnew, F, nc, ell, S, cg, dinv, stats, info):
    """One step from ``pos`` at time step*dt into ``xnew``.

    Returns 0, an error code, or -1 if a stage left the neighbour list's
    safe region (the caller rebuilds and redoes the step).

    Initial guesses of the exact solve, from velocities already known
    (linear extrapolation in time where it helps): k1 <- the previous step's
    last stage; rk4: k2 <- 2 k1 - k2(previous step), k3 <- k2,
    k4 <- 2 k3 - k1; rk2: k2 <- 2 k1 - k2(previous step).  A guess only
    changes the iteration count, never the tolerance met.
    """
    dt = ctrl[C_DT]
    method = int(ctrl[C_METHOD])
    exact = int(ctrl[C_VISCOUS]) == 0
    half_skin2 = (0.5 * ctrl[C_SKIN]) ** 2
    t = step * dt
    # stage 1 at (t, pos)
    if exact:
        _lincomb(n, k[0], vel, 1.0, vel, 0.0)
    code = velocity(pos, rad, n, t, geom, drive, ctrl, nb, wall_cand, n_wall,
                    F, nc, ell, S, vel, k[0], cg, dinv, stats, info)
    if code != 0:
        return code
    if method == 0:
        _lincomb(n, xnew, pos, 1.0, k[0], dt)
        return 0
    n_more = 1 if method == 1 else 3
    for s in range(n_more):
        c = 0.5 if s < 2 else 1.0  # rk2: (1/2); rk4: (1/2, 1/2, 1)
        if _stage_positions(n, xs, pos, k[s], c * dt, ref_pos) >= half_skin2:
            return -1
        if exact:
            if s == 0:
                _lincomb(n, k[1], k[0], 2.0, k[1], -1.0)
            elif s == 1:
                _lincomb(n, k[2], k[1], 1.0, k[1], 0.0)
            else:
                _lincomb(n, k[3], k[2], 2.0, k[0], -1.0)
        code = velocity(xs, rad, n, (step + c) * dt, geom, drive, ctrl, nb, wall_cand,
                        n_wall, F, nc, ell, S, k[s], k[s + 1], cg, dinv, stats, info)
        if code != 0:
            return code
    if method == 1:
        _lincomb(n, xnew, pos, 1.0, k[1], dt)
    else:
        w = dt / 6.0
        for i in range(n):
            xnew[i, 0] = pos[i, 0] + w * (k[0, i, 0] + 2.0 * k[1, i, 0] + 2.0 * k[2, i, 0] + k[3, i, 0])
            xnew[i, 1] = pos[i, 1] + w * (k[0, i, 1] + 2.0 * k[1, i, 1] + 2.0 * k[2, i, 1] + k[3, i, 1])
    return 0


@njit(cache=True)
def advance(pos, rad, exited, ids, n, step0, max_steps, geom, drive, ctrl,
            vel, k, xs, xnew, F, nc, ell, S, cg, dinv,
            nb_start, nb_idx, nb_inv, ref_pos, wall_cand, nb_meta,
            exit_t, exit_slot, exit_count, stats, info):
    """Run up to ``max_steps`` steps from step ``step0``; return (code, steps taken).

    Exits (centre crossing x = 0, time interpolated linearly within the step)
    are appended to exit_t/exit_slot.  Returns RET_REMOVE after a step that
    leaves some droplet wholly past the exit (x - R > 0), for the caller to
    replace it.  On error the state is that before the failed step.
    """
    dt = ctrl[C_DT]
    skin = ctrl[C_SKIN]
    half_skin = 0.5 * skin
    nstage = 4 if int(ctrl[C_METHOD]) == 2 else int(ctrl[C_METHOD]) + 1
    last = nstage - 1
    blocked = drive[D_BLOCKED] != 0.0
    disp2 = -1.0  # squared displacement since the build, carried from the previous step's update
    for s in range(max_steps):
        step = step0 + s
        if exit_count[0] > exit_t.shape[0] - n:  # room for every droplet exiting at once
            return RET_EXITBUF, s
        # rebuild before a step that could carry a droplet out of the safe region
        need = nb_meta[2] == 0
        if not need:
            d = math.sqrt(disp2 if disp2 >= 0.0 else max_displacement2(pos, ref_pos, n))
            need = d + 2.0 * dt * info[I_VMAX] >= half_skin
        redo = 0
        while True:
            if need:
                m, nw = build_neighbours(pos, rad, n, skin, geom, nb_start, nb_idx, nb_inv, ref_pos, wall_cand)
                stats[S_REBUILDS] += 1
                if m < 0:
                    nb_meta[2] = 0
                    info[I_NEED] = -m
                    return RET_NBCAP, s
                nb_meta[0] = m
                nb_meta[1] = nw
                nb_meta[2] = 1
            code = take_step(pos, rad, n, step, geom, drive, ctrl, (nb_start, nb_idx, nb_inv), wall_cand,
                             nb_meta[1], ref_pos, vel, k, xs, xnew, F, nc, ell, S, cg, dinv, stats, info)
            if code == -1:
                # a stage left the safe region: rebuild and redo; if even a fresh
                # list is not enough, droplets move more than skin/2 per step, so
                # widen the skin (the results do not depend on it, only the cost)
                if redo > 0:
                    ctrl[C_SKIN] *= 2.0
                    half_skin = 0.5 * ctrl[C_SKIN]
                    skin = ctrl[C_SKIN]
                    if redo > 30:
                        return RET_RUNAWAY, s
                redo += 1
                need = True
                stats[S_REDOS] += 1
                continue
            break
        if code != 0:
            return code, s
        # sanity: finite, and no droplet moving by more than its radius per step
        vmax = 0.0
        for i in range(n):
            dx = xnew[i, 0] - pos[i, 0]
            dy = xnew[i, 1] - pos[i, 1]
            d2 = dx * dx + dy * dy
            if not (d2 < rad[i] * rad[i]):
                info[I_ERR_DROPLET] = i
                info[I_ERR_VALUE] = math.sqrt(d2) / dt
                return (RET_NONFINITE if not math.isfinite(d2) else RET_RUNAWAY), s
            if d2 > vmax:
                vmax = d2
        info[I_VMAX] = math.sqrt(vmax) / dt
        # one pass: exits (centre crossing x = 0, interpolated), the update, the velocities
        # and the next step's displacement
        remove = False
        disp2 = 0.0
        for i in range(n):
            x0 = pos[i, 0]
            x1 = xnew[i, 0]
            y1 = xnew[i, 1]
            if exited[i] == 0 and x0 < 0.0 and x1 >= 0.0 and not blocked:
                c = exit_count[0]
                exit_t[c] = (step + (-x0) / (x1 - x0)) * dt
                exit_slot[c] = ids[i]
                exit_count[0] = c + 1
                exited[i] = 1
            pos[i, 0] = x1
            pos[i, 1] = y1
            if x1 - rad[i] > 0.0:
                remove = True
            vel[i, 0] = k[last, i, 0]
            vel[i, 1] = k[last, i, 1]
            dx = x1 - ref_pos[i, 0]
            dy = y1 - ref_pos[i, 1]
            d2 = dx * dx + dy * dy
            if d2 > disp2:
                disp2 = d2
        stats[S_STEPS] += 1
        if remove:
            return RET_REMOVE, s + 1
    return RET_DONE, max_steps
