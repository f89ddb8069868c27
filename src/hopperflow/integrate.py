"""Time stepping: explicit Runge-Kutta on dr/dt = v(r, t).

The velocity function is the bubble model's: g(t, r) from the driving
(evaluated at every stage from that stage's time and positions), forces, then
the viscous solve (exact or lagged).  Methods:
    euler  r' = r + dt k1
    rk2    midpoint: k2 at (t + dt/2, r + dt/2 k1); r' = r + dt k2
    rk4    classic:  r' = r + dt/6 (k1 + 2 k2 + 2 k3 + k4)   (the reference)
Time is kept as step count x dt, never accumulated.

``advance`` runs many steps inside numba and returns to Python only for
events it cannot handle itself (a droplet leaving at the outlet's end needs a
replacement drawn from the run's RNG; a buffer is full; an error).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .driving import D_BLOCKED, driving_g
from .forces import contact_and_driving_forces
from .hopper import removable
from .neighbours import build_neighbours, max_displacement2
from .state import (
    C_DT,
    C_ERRTOL,
    C_MAXIT,
    C_METHOD,
    C_ORDER,
    C_SIZE,
    C_SKIN,
    C_SPAN,
    C_TOL,
    C_VISCOUS,
    I_ERR_DROPLET,
    I_ERR_VALUE,
    I_G,
    I_LEVEL,
    I_NEED,
    I_VHOP,
    I_VMAX,
    M_PAIRS,
    M_VALID,
    M_WALL,
    S_ESTIMATES,
    S_FLOORED,
    S_ITERS,
    S_MAXITERS,
    S_REBUILDS,
    S_REDOS,
    S_REJECTS,
    S_SOLVES,
    S_STEPS,
    TICKS_PER_DT,
)
from .viscous import exact_velocities, lagged_velocities

METHODS = {"euler": 0, "rk2": 1, "rk4": 2}
ORDERS = {"euler": 1, "rk2": 2, "rk4": 4}
VISCOUS = {"exact": 0, "lagged": 1}
MAX_SPAN = 2**20  # the longest step pair in ticks, whatever the cap

# return codes of advance()
(RET_DONE, RET_REMOVE, RET_NONFINITE, RET_RUNAWAY, RET_NOCONV, RET_LOGDOMAIN, RET_EXITBUF, RET_NBCAP,
 RET_CONTACTS, RET_ALIGN) = range(10)


def control_array(p, step_cap: float = math.inf) -> np.ndarray:
    """The integrator's settings as the kernels read them (layout C_* in state.py).

    ``step_cap``: adaptive steps' longest accepted step (stability.step_cap);
    the longest pair is the largest power of two of ticks whose half is at
    most that.  A pair's long step, only an error estimate, may then be
    unstable for the stiffest modes: it over-estimates their error (never
    under-estimates it), so the controller stays safe.
    The error's order p: the method's with the exact solve; 1 with lagged
    velocities, whose one Jacobi sweep per stage over the previous stage's
    velocities lags by a first-order error whatever the method.
    """
    ig = p.integrator
    ctrl = np.zeros(C_SIZE)
    adaptive = ig.step == "adaptive"
    ctrl[C_DT] = ig.dt / TICKS_PER_DT if adaptive else ig.dt
    if adaptive:
        ctrl[C_ERRTOL] = ig.error_tol * p.droplets.radius_mean
        ctrl[C_ORDER] = 1 if ig.viscous == "lagged" else ORDERS[ig.method]
        span = 2
        while span < MAX_SPAN and span * ctrl[C_DT] <= step_cap:
            span *= 2
        ctrl[C_SPAN] = span
    ctrl[C_METHOD] = METHODS[ig.method]
    ctrl[C_VISCOUS] = VISCOUS[ig.viscous]
    ctrl[C_TOL] = ig.tol
    ctrl[C_MAXIT] = ig.max_iter
    ctrl[C_SKIN] = ig.skin * p.droplets.radius_mean
    return ctrl


@njit(cache=True, inline="always")
def velocity(pos, rad, n, t, geom, drive, ctrl, nb, w, v_prev, v, c):
    """Stage velocity v(pos, t) into ``v``; returns an error code (0 = fine).

    ``nb`` is the NeighbourList, ``w`` the Work and ``c`` the Counters
    (state.py).  Lagged: one Jacobi sweep over ``v_prev``.  Exact: ``v``
    must hold the solve's initial guess.
    """
    stats, info = c.stats, c.info
    g, a_exc = driving_g(pos, rad, n, t, drive)
    if math.isnan(g):
        info[I_ERR_VALUE] = a_exc
        return RET_LOGDOMAIN
    info[I_G] = g
    lag = int(ctrl[C_VISCOUS]) == 1
    m, width = contact_and_driving_forces(pos, rad, n, g, nb.start, nb.idx, nb.inv, nb.wall, nb.meta[M_WALL], geom,
                                          w.F, w.nc, w.ell, lag, v_prev, w.S)
    if width < 0:
        return RET_CONTACTS
    if lag:
        lagged_velocities(w.F, w.S, rad, n, w.nc, v)
        return 0
    it = exact_velocities(w.F, rad, n, w.nc, w.ell, width, v, ctrl[C_TOL], int(ctrl[C_MAXIT]),
                          w.cg[0], w.cg[1], w.cg[2], w.cg[3], w.dinv)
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


@njit(cache=True, inline="always")
def take_step(pos, vel, rad, n, tick, m, geom, drive, ctrl, nb, w, c, have_k1=False):
    """One step of m ticks from ``pos`` (velocities ``vel``) at tick ``tick`` into ``w.xnew``.

    ``have_k1``: w.k[0] already holds the first stage (a step pair's steps
    from the same state share it).

    Returns 0, an error code, or -1 if a stage left the neighbour list's
    safe region (the caller rebuilds and redoes the step).  Times are
    (tick + c m) x tick length, so fixed steps (m = 1) compute exactly what
    step x dt did.

    Initial guesses of the exact solve, from velocities already known
    (linear extrapolation in time where it helps): k1 <- the previous step's
    last stage; rk4: k2 <- 2 k1 - k2(previous step), k3 <- k2,
    k4 <- 2 k3 - k1; rk2: k2 <- 2 k1 - k2(previous step).  A guess only
    changes the iteration count, never the tolerance met.
    """
    k, xs, xnew = w.k, w.xs, w.xnew
    q = ctrl[C_DT]
    mf = float(m)
    dt = mf * q
    method = int(ctrl[C_METHOD])
    exact = int(ctrl[C_VISCOUS]) == 0
    half_skin2 = (0.5 * ctrl[C_SKIN]) ** 2
    t = tick * q
    # stage 1 at (t, pos)
    if not have_k1:
        if exact:
            _lincomb(n, k[0], vel, 1.0, vel, 0.0)
        code = velocity(pos, rad, n, t, geom, drive, ctrl, nb, w, vel, k[0], c)
        if code != 0:
            return code
    if method == 0:
        _lincomb(n, xnew, pos, 1.0, k[0], dt)
        return 0
    n_more = 1 if method == 1 else 3
    for s in range(n_more):
        cs = 0.5 if s < 2 else 1.0  # rk2: (1/2); rk4: (1/2, 1/2, 1)
        if _stage_positions(n, xs, pos, k[s], cs * dt, nb.ref) >= half_skin2:
            return -1
        if exact:
            if s == 0:
                _lincomb(n, k[1], k[0], 2.0, k[1], -1.0)
            elif s == 1:
                _lincomb(n, k[2], k[1], 1.0, k[1], 0.0)
            else:
                _lincomb(n, k[3], k[2], 2.0, k[0], -1.0)
        code = velocity(xs, rad, n, (tick + cs * mf) * q, geom, drive, ctrl, nb, w, k[s], k[s + 1], c)
        if code != 0:
            return code
    if method == 1:
        _lincomb(n, xnew, pos, 1.0, k[1], dt)
    else:
        h = dt / 6.0
        for i in range(n):
            xnew[i, 0] = pos[i, 0] + h * (k[0, i, 0] + 2.0 * k[1, i, 0] + 2.0 * k[2, i, 0] + k[3, i, 0])
            xnew[i, 1] = pos[i, 1] + h * (k[0, i, 1] + 2.0 * k[1, i, 1] + 2.0 * k[2, i, 1] + k[3, i, 1])
    return 0


@njit(cache=True)
def _rebuild(d, n, ctrl, geom, nb, c):
    """A fresh neighbour list; False if its pair arrays are too short (info[I_NEED] says how long)."""
    m, nw = build_neighbours(d.pos, d.rad, n, ctrl[C_SKIN], geom, nb.start, nb.idx, nb.inv, nb.ref, nb.wall)
    c.stats[S_REBUILDS] += 1
    if m < 0:
        nb.meta[M_VALID] = 0
        c.info[I_NEED] = -m
        return False
    nb.meta[M_PAIRS] = m
    nb.meta[M_WALL] = nw
    nb.meta[M_VALID] = 1
    return True


@njit(cache=True)
def _step_check(pos, rad, n, xnew, dt, info):
    """0 if every droplet moved from ``pos`` to ``xnew`` by less than its radius, else the error code.

    info[I_VMAX] = the largest speed; info[I_VHOP] = the largest of droplets
    not wholly past the exit line at the step's start (without an outlet,
    every droplet present, so the two are equal).
    """
    vmax = 0.0
    vhop = 0.0
    for i in range(n):
        dx = xnew[i, 0] - pos[i, 0]
        dy = xnew[i, 1] - pos[i, 1]
        d2 = dx * dx + dy * dy
        if not (d2 < rad[i] * rad[i]):
            info[I_ERR_DROPLET] = i
            info[I_ERR_VALUE] = math.sqrt(d2) / dt
            return RET_NONFINITE if not math.isfinite(d2) else RET_RUNAWAY
        if d2 > vmax:
            vmax = d2
        if d2 > vhop and pos[i, 0] - rad[i] <= 0.0:
            vhop = d2
    info[I_VMAX] = math.sqrt(vmax) / dt
    info[I_VHOP] = math.sqrt(vhop) / dt
    return 0


@njit(cache=True)
def _update(d, n, tick, m, q, blocked, xnew, vnew, geom, nb, c):
    """The end of a step of m ticks from ``tick`` in one pass: exits (centre crossing x = 0, interpolated),
    positions ``xnew``, velocities ``vnew``.

    Returns (whether some droplet is now to be removed: wholly past the exit
    and past the outlet's end, the largest squared displacement since the
    list was built).
    """
    pos, rad = d.pos, d.rad
    exit_t, exit_slot, exit_count = c.exit_t, c.exit_slot, c.exit_count
    mf = float(m)
    remove = False
    disp2 = 0.0
    for i in range(n):
        x0 = pos[i, 0]
        x1 = xnew[i, 0]
        y1 = xnew[i, 1]
        if d.exited[i] == 0 and x0 < 0.0 and x1 >= 0.0 and not blocked:
            qe = exit_count[0]
            exit_t[qe] = (tick + mf * ((-x0) / (x1 - x0))) * q
            exit_slot[qe] = d.ids[i]
            exit_count[0] = qe + 1
            d.exited[i] = 1
        pos[i, 0] = x1
        pos[i, 1] = y1
        if removable(x1, rad[i], geom):
            remove = True
        d.vel[i, 0] = vnew[i, 0]
        d.vel[i, 1] = vnew[i, 1]
        dx = x1 - nb.ref[i, 0]
        dy = y1 - nb.ref[i, 1]
        d2 = dx * dx + dy * dy
        if d2 > disp2:
            disp2 = d2
    return remove, disp2


@njit(cache=True)
def advance(d, n, step0, max_steps, geom, drive, ctrl, w, nb, c):
    """Run up to ``max_steps`` steps from step ``step0``; return (code, steps taken).

    ``d`` the Droplets, ``w`` the Work, ``nb`` the NeighbourList and ``c``
    the Counters (state.py).  Exits (centre crossing x = 0, time
    interpolated linearly within the step) are appended to the counters'
    exit buffer.  Returns RET_REMOVE after a step that leaves some droplet
    to be removed (hopper.removable: wholly past the exit and past the
    outlet's end), for the caller to replace it.  On
    error the state is that before the failed step.
    """
    dt = ctrl[C_DT]
    half_skin = 0.5 * ctrl[C_SKIN]
    nstage = 4 if int(ctrl[C_METHOD]) == 2 else int(ctrl[C_METHOD]) + 1
    last = nstage - 1
    blocked = drive[D_BLOCKED] != 0.0
    disp2 = -1.0  # squared displacement since the build, carried from the previous step's update
    for s in range(max_steps):
        step = step0 + s
        if c.exit_count[0] > c.exit_t.shape[0] - n:  # room for every droplet exiting at once
            return RET_EXITBUF, s
        # rebuild before a step that could carry a droplet out of the safe region
        need = nb.meta[M_VALID] == 0
        if not need:
            dist = math.sqrt(disp2 if disp2 >= 0.0 else max_displacement2(d.pos, nb.ref, n))
            need = dist + 2.0 * dt * c.info[I_VMAX] >= half_skin
        redo = 0
        while True:
            if need and not _rebuild(d, n, ctrl, geom, nb, c):
                return RET_NBCAP, s
            code = take_step(d.pos, d.vel, d.rad, n, step, 1, geom, drive, ctrl, nb, w, c)
            if code == -1:
                # a stage left the safe region: rebuild and redo; if even a fresh
                # list is not enough, droplets move more than skin/2 per step, so
                # widen the skin (the results do not depend on it, only the cost)
                if redo > 0:
                    ctrl[C_SKIN] *= 2.0
                    half_skin = 0.5 * ctrl[C_SKIN]
                    if redo > 30:
                        return RET_RUNAWAY, s
                redo += 1
                need = True
                c.stats[S_REDOS] += 1
                continue
            break
        if code != 0:
            return code, s
        # sanity: finite, and no droplet moving by more than its radius per step
        code = _step_check(d.pos, d.rad, n, w.xnew, dt, c.info)
        if code != 0:
            return code, s
        remove, disp2 = _update(d, n, step, 1, dt, blocked, w.xnew, w.k[last], geom, nb, c)
        c.stats[S_STEPS] += 1
        if remove:
            return RET_REMOVE, s + 1
    return RET_DONE, max_steps


@njit(cache=True)
def _copy_rows(n, out, a):
    for i in range(n):
        out[i, 0] = a[i, 0]
        out[i, 1] = a[i, 1]


@njit(cache=True)
def _largest_gap(n, a, b):
    """max_i |a_i - b_i|; inf if any entry is not finite (a blown-up long step is simply a large error)."""
    best = 0.0
    for i in range(n):
        dx = a[i, 0] - b[i, 0]
        dy = a[i, 1] - b[i, 1]
        d2 = dx * dx + dy * dy
        if not math.isfinite(d2):
            return math.inf
        if d2 > best:
            best = d2
    return math.sqrt(best)


@njit(cache=True, inline="always")
def _step_pair(d, n, tick, m, geom, drive, ctrl, nb, w, c, last):
    """Step doubling over 2m ticks: one step of 2m into w.xbig, then two of m (w.xmid, w.vmid; w.xnew, w.k).

    Returns (code, error estimate).  Code 0: both short steps were taken (their
    results are in the buffers); -2: the long step left the list's safe region
    (nothing else was computed); -1: a short step did; else a short step's error.
    The estimate is max |x(two steps) - x(one step)| / (2^p - 1), Richardson's
    for a local error of order h^(p+1) (p = ctrl[C_ORDER]), or inf when the
    long step itself failed (no solution, a log of a non-positive number at a
    later stage: it may exceed the stability limit, the short ones may not).
    The long step sees everything the short ones do, the lagged scheme's
    first-order lag included (its stages read the previous stage's
    velocities, over twice the interval), which an embedded pair of the same
    lagged stages would not.
    """
    pos, vel, rad = d.pos, d.vel, d.rad
    code = take_step(pos, vel, rad, n, tick, 2 * m, geom, drive, ctrl, nb, w, c)
    if code == -1:
        return -2, 0.0
    shared = code == 0  # the short steps share the long one's first stage only if it completed
    if shared:
        _copy_rows(n, w.xbig, w.xnew)
    c.stats[S_ESTIMATES] += 1
    code = take_step(pos, vel, rad, n, tick, m, geom, drive, ctrl, nb, w, c, shared)
    if code != 0:
        return code, 0.0
    _copy_rows(n, w.xmid, w.xnew)
    _copy_rows(n, w.vmid, w.k[last])
    code = take_step(w.xmid, w.vmid, rad, n, tick + m, m, geom, drive, ctrl, nb, w, c)
    if code != 0:
        return code, 0.0
    if not shared:
        return 0, math.inf
    return 0, _largest_gap(n, w.xnew, w.xbig) / (2.0 ** ctrl[C_ORDER] - 1.0)


@njit(cache=True)
def advance_adaptive(d, n, tick0, nticks, geom, drive, ctrl, w, nb, c):
    """Adaptive steps from tick ``tick0`` over ``nticks`` ticks (ctrl[C_DT] each); return (code, ticks taken).

    Steps are m ticks, m a power of two, taken in pairs by step doubling
    (``_step_pair``): a pair is accepted when its error estimate is at most
    ctrl[C_ERRTOL] (or m is already one tick: counted in S_FLOORED), else
    redone with m halved.  After an accepted pair m doubles if the estimate,
    scaled by 2^(p+1), would still pass with a margin.  The pair's span 2m
    is capped by ctrl[C_SPAN] (the stability bound of the run's smallest
    droplet, or integrator.dt_max), by a quarter of the neighbour skin per
    pair at the last speed, and by alignment: a pair starts at a multiple of
    its span and ends by ``tick0 + nticks``, so every grid point of the run
    (whole multiples of integrator.dt) is a step's end.  The state of the
    controller (m) is info[I_LEVEL].  Exits are interpolated within the
    short step that carries them.  Everything is a function of the state,
    so a resumed run retraces the same steps.  On error the state is that
    before the failed pair, or between its two steps.
    """
    q = ctrl[C_DT]
    tol = ctrl[C_ERRTOL]
    span_max = int(ctrl[C_SPAN])
    grow = 2.0 ** (ctrl[C_ORDER] + 1.0)
    nstage = 4 if int(ctrl[C_METHOD]) == 2 else int(ctrl[C_METHOD]) + 1
    last = nstage - 1
    blocked = drive[D_BLOCKED] != 0.0
    disp2 = -1.0
    tick = tick0
    end = tick0 + nticks
    info, stats = c.info, c.stats
    while tick < end:
        if c.exit_count[0] > c.exit_t.shape[0] - 2 * n:  # room for every droplet exiting in both steps
            return RET_EXITBUF, tick - tick0
        level = int(info[I_LEVEL])
        m = level
        while m > 1 and (2 * m > span_max or 2 * m * q * info[I_VMAX] > 0.25 * ctrl[C_SKIN]
                         or tick % (2 * m) != 0 or tick + 2 * m > end):
            m //= 2
        if tick % 2 != 0 or tick + 2 > end:
            return RET_ALIGN, tick - tick0  # the grid is whole dt: never happens, but never step past it
        half_skin = 0.5 * ctrl[C_SKIN]
        need = nb.meta[M_VALID] == 0
        if not need:
            dist = math.sqrt(disp2 if disp2 >= 0.0 else max_displacement2(d.pos, nb.ref, n))
            need = dist + 2.0 * (2 * m) * q * info[I_VMAX] >= half_skin
        redo = 0
        fresh = False
        while True:
            if need:
                if not _rebuild(d, n, ctrl, geom, nb, c):
                    return RET_NBCAP, tick - tick0
                fresh = True
            code, err = _step_pair(d, n, tick, m, geom, drive, ctrl, nb, w, c, last)
            if code == -2:
                # the long step left the list: rebuild and redo; from a fresh list it is only a large
                # error (the long step may be unstable), unless it is already the shortest, which then
                # outruns the skin like a short step would
                if not fresh:
                    need = True
                    stats[S_REDOS] += 1
                    continue
                if m > 1:
                    code, err = 0, math.inf
                    break
                code = -1
            if code == -1:
                if redo > 0:
                    ctrl[C_SKIN] *= 2.0
                    half_skin = 0.5 * ctrl[C_SKIN]
                    if redo > 30:
                        return RET_RUNAWAY, tick - tick0
                redo += 1
                need = True
                stats[S_REDOS] += 1
                continue
            break
        if code != 0:
            return code, tick - tick0
        if err > tol and m > 1:
            stats[S_REJECTS] += 1
            info[I_LEVEL] = m // 2
            continue
        # from here on the pair's two short steps were computed from this state (never a rejected one's)
        if err > tol:
            stats[S_FLOORED] += 1
        # accept both steps: the first from d.pos to xmid, the second from xmid to xnew
        code = _step_check(d.pos, d.rad, n, w.xmid, m * q, info)
        if code != 0:
            return code, tick - tick0
        remove, disp2 = _update(d, n, tick, m, q, blocked, w.xmid, w.vmid, geom, nb, c)
        code = _step_check(d.pos, d.rad, n, w.xnew, m * q, info)
        if code != 0:
            return code, tick + m - tick0
        remove2, disp2 = _update(d, n, tick + m, m, q, blocked, w.xnew, w.k[last], geom, nb, c)
        stats[S_STEPS] += 2
        tick += 2 * m
        if m == level and 2 * level < span_max and err * grow * 1.25 <= tol:
            info[I_LEVEL] = 2 * level
        if remove or remove2:
            return RET_REMOVE, tick - tick0
    return RET_DONE, tick - tick0
