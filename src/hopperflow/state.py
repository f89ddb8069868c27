"""The kernels' state: a few named containers of arrays, each built in one place.

The numba kernels take these named tuples instead of long positional lists
of arrays (numba caches functions over named tuples of arrays; it does not
cache functions that take a jitclass).  Every array is sized here, for a
capacity of ``cap`` droplets of which the first ``n`` are live; rows past
``n`` are scratch.  Several arrays carry one row more, row ``cap``: it stays
zero and is the target of the contact rows' padding (forces.py, viscous.py).

The small float arrays of parameters and counters are laid out by index
constants defined beside the code that reads them, each list ending in its
size: ``geom`` (hopper.py, ``G_SIZE``), ``drive`` (driving.py, ``D_SIZE``),
``ctrl``, ``stats`` and ``info`` (this module: ``C_SIZE``, ``S_SIZE``,
``I_SIZE``).  ``check_layout`` refuses an array of the wrong size before a
kernel reads past its end.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

MAX_CONTACTS = 24  # contacts one droplet may have at first (2D disks: about 6 at most); rows double when full
PAIRS_PER_DROPLET = 16  # first size of the neighbour and contact pair arrays, per droplet (they grow on demand)
PAIRS_SLACK = 64  # and a few more, so a tiny system is not resized at once
EXITS_PER_DROPLET = 4  # exit buffer, per droplet (the kernel returns before it could overflow)
MAX_STAGES = 4  # Runge-Kutta stages of the longest method (rk4)
CG_VECTORS = 4  # the viscous solve's conjugate-gradient vectors r, z, p, q (viscous.py)
IMPLICIT_VECTORS = 7  # backward Euler's work vectors: R, d, r, z, p, q, F1 (implicit.py)
JACOBIAN_WALL_BLOCK = 4  # a wall's 2x2 force Jacobian, row-major (implicit.py)
CONTACT_BLOCK = 3  # a contact's symmetric 2x2 Jacobian block: xx, xy, yy (implicit.py)

# adaptive steps: the clock's tick is dt / TICKS_PER_DT, so steps down to dt / 16 keep an integer clock (time =
# ticks x tick, never accumulated) and every multiple of dt, where the run's grids lie, is a tick
TICKS_PER_DT = 16
# ctrl: the integrator's settings (float array).  C_DT is the clock's tick: dt with fixed steps, dt /
# TICKS_PER_DT with adaptive ones; C_ERRTOL (a length), C_SPAN (the longest step pair in ticks)
# and C_ORDER (the error's order in the step) are read by the adaptive steps only
C_DT, C_METHOD, C_VISCOUS, C_TOL, C_MAXIT, C_SKIN, C_ERRTOL, C_SPAN, C_ORDER, C_SIZE = range(10)
# stats: what the kernels count (int64 array); S_STEPS counts accepted steps (two per accepted pair with
# adaptive steps), S_ESTIMATES the pairs' extra double-length steps, S_REJECTS rejected pairs and
# S_FLOORED pairs accepted above the tolerance because the step was already the shortest
S_STEPS, S_REBUILDS, S_ITERS, S_SOLVES, S_MAXITERS, S_REDOS, S_ESTIMATES, S_REJECTS, S_FLOORED, S_SIZE = range(10)
# info: what the kernels report back (float array)
# I_VHOP: the largest speed of droplets not wholly past the exit line at the step's start (the clog rule
# and fast-forward's entry read it: droplets drifting through an outlet do not count)
# I_LEVEL: the adaptive controller's step in ticks (its state: checkpointed with the counters)
I_VMAX, I_ERR_DROPLET, I_ERR_VALUE, I_G, I_NEED, I_VHOP, I_LEVEL, I_SIZE = range(8)
# NeighbourList.meta (int64): pairs listed, wall candidates, whether the list is valid
M_PAIRS, M_WALL, M_VALID, M_SIZE = range(4)
# ImplicitWork.out (float): Newton iterations, force-evaluation units, largest growth rate
O_NEWTON, O_EVALS, O_GROWTH, O_SIZE = range(4)


class Droplets(NamedTuple):
    """The droplets.

    pos    (cap, 2)      centres
    rad    (cap,)        radii
    ids    (cap,) int64  identifiers (never reused)
    exited (cap,) uint8  1 once the centre has crossed the exit line
    vel    (cap + 1, 2)  velocities of the last step (the lagged scheme's and the solvers' guesses)
    """

    pos: np.ndarray
    rad: np.ndarray
    ids: np.ndarray
    exited: np.ndarray
    vel: np.ndarray


class NeighbourList(NamedTuple):
    """A Verlet list in CSR form (neighbours.py) and its wall candidates.

    start (cap + 1,) int64  row i is idx[start[i]:start[i + 1]]
    idx   (M,) int64        the listed j > i
    inv   (M,)              1/(R_i + R_j) of each listed pair
    ref   (cap, 2)          positions at the build (the skin criterion's reference)
    wall  (cap,) int64      droplets near a wall at the build
    meta  (M_SIZE,) int64   pairs listed, wall candidates, valid (0 forces a rebuild)
    """

    start: np.ndarray
    idx: np.ndarray
    inv: np.ndarray
    ref: np.ndarray
    wall: np.ndarray
    meta: np.ndarray


class Work(NamedTuple):
    """Scratch of the explicit step (integrate.py) and of the force and viscous kernels.

    k    (MAX_STAGES, cap + 1, 2) the Runge-Kutta stages' velocities
    xs   (cap, 2)               stage positions
    xnew (cap, 2)               the step's end positions
    xbig (cap, 2)               adaptive steps: the end of the pair's double-length step
    xmid (cap, 2)               adaptive steps: the end of the pair's first step
    vmid (cap + 1, 2)           adaptive steps: the velocities of the pair's first step
    F    (cap + 1, 2)           forces
    nc   (cap,) int64           contacts per droplet
    ell  (cap + 1, width) int64 each droplet's contacts, padded with cap (forces.py)
    S    (cap + 1, 2)           lagged scheme: sum of the neighbours' previous velocities
    cg   CG_VECTORS x (cap + 1, 2) conjugate-gradient vectors r, z, p, q (viscous.py)
    dinv (cap,)                 the viscous matrix's inverse diagonal
    """

    k: np.ndarray
    xs: np.ndarray
    xnew: np.ndarray
    xbig: np.ndarray
    xmid: np.ndarray
    vmid: np.ndarray
    F: np.ndarray
    nc: np.ndarray
    ell: np.ndarray
    S: np.ndarray
    cg: tuple
    dinv: np.ndarray


class Counters(NamedTuple):
    """What the kernels count and report, and the exits of a stretch of steps.

    stats      (S_SIZE,) int64  steps, rebuilds, solver iterations, solves, most iterations, redos,
                                    and the adaptive steps' estimates, rejections and floored pairs
    info       (I_SIZE,)        largest speed, failing droplet, failing value, last g, pairs needed,
                                    largest speed in the hopper (I_VHOP), the adaptive step (I_LEVEL)
    exit_t     (E,)             exit times (centre crossings) since the caller last emptied the buffer
    exit_slot  (E,) int64       the exiting droplets' ids
    exit_count (1,) int64       entries in use
    """

    stats: np.ndarray
    info: np.ndarray
    exit_t: np.ndarray
    exit_slot: np.ndarray
    exit_count: np.ndarray


class ImplicitWork(NamedTuple):
    """Scratch of a backward-Euler step (implicit.py).

    x1   (cap + 1, 2)                  the step's end positions
    zero (cap + 1, 2)                  zeros (the lagged force kernel's unused velocities)
    ncm  (cap + 1,) int64              contacts at the step's start (the matrix M0)
    ellm like Work.ell                 their rows
    vec  (IMPLICIT_VECTORS, cap + 1, 2) Newton and CG vectors R, d, r, z, p, q, F1
    pi, pj (P,) int64                  the contacts' droplets
    pk   (P, CONTACT_BLOCK)            the contacts' Jacobian blocks
    wk   (cap + 1, JACOBIAN_WALL_BLOCK) wall Jacobians
    pre  (cap + 1, JACOBIAN_WALL_BLOCK) the block preconditioner (inverse diagonal blocks)
    out  (O_SIZE,)                     Newton iterations, work, largest growth rate
    pq   (P,) int64                    each contact's position in the step's neighbour list
    cs   (cap + 2,) int64              the incomplete factorization's rows: cj[cs[i]:cs[i + 1]]
    cj   (2P,) int64                   its off-diagonal columns j > i (contacts at the start or the end)
    cb   (2P, CONTACT_BLOCK)           its off-diagonal blocks of M0 - h dF/dx
    """

    x1: np.ndarray
    zero: np.ndarray
    ncm: np.ndarray
    ellm: np.ndarray
    vec: np.ndarray
    pi: np.ndarray
    pj: np.ndarray
    pk: np.ndarray
    wk: np.ndarray
    pre: np.ndarray
    out: np.ndarray
    pq: np.ndarray
    cs: np.ndarray
    cj: np.ndarray
    cb: np.ndarray


def pair_capacity(cap: int) -> int:
    return PAIRS_PER_DROPLET * cap + PAIRS_SLACK


def new_droplets(cap: int) -> Droplets:
    return Droplets(pos=np.zeros((cap, 2)), rad=np.ones(cap), ids=np.zeros(cap, np.int64),
                    exited=np.zeros(cap, np.uint8), vel=np.zeros((cap + 1, 2)))


def new_neighbour_list(cap: int, pairs: int | None = None) -> NeighbourList:
    m = pair_capacity(cap) if pairs is None else pairs
    return NeighbourList(start=np.zeros(cap + 1, np.int64), idx=np.zeros(m, np.int64), inv=np.zeros(m),
                         ref=np.zeros((cap, 2)), wall=np.zeros(cap, np.int64), meta=np.zeros(M_SIZE, np.int64))


def grown_pairs(nb: NeighbourList, need: int) -> NeighbourList:
    """The same list with room for ``need`` pairs (twice that, so growth is rare)."""
    m = 2 * need + PAIRS_SLACK
    return nb._replace(idx=np.zeros(m, np.int64), inv=np.zeros(m))


def new_work(cap: int) -> Work:
    return Work(k=np.zeros((MAX_STAGES, cap + 1, 2)), xs=np.zeros((cap, 2)), xnew=np.zeros((cap, 2)),
                xbig=np.zeros((cap, 2)), xmid=np.zeros((cap, 2)), vmid=np.zeros((cap + 1, 2)),
                F=np.zeros((cap + 1, 2)), nc=np.zeros(cap, np.int64),
                ell=np.zeros((cap + 1, MAX_CONTACTS), np.int64), S=np.zeros((cap + 1, 2)),
                cg=tuple(np.zeros((cap + 1, 2)) for _ in range(CG_VECTORS)), dinv=np.zeros(cap))


def wider_rows(ell: np.ndarray) -> np.ndarray:
    """Contact rows twice as wide (a droplet had more contacts than the rows held)."""
    return np.zeros((ell.shape[0], 2 * ell.shape[1]), np.int64)


def new_counters(cap: int) -> Counters:
    e = EXITS_PER_DROPLET * cap + PAIRS_SLACK
    return Counters(stats=np.zeros(S_SIZE, np.int64), info=np.zeros(I_SIZE), exit_t=np.zeros(e),
                    exit_slot=np.zeros(e, np.int64), exit_count=np.zeros(1, np.int64))


def new_implicit_work(cap: int, ell: np.ndarray) -> ImplicitWork:
    c = cap + 1
    m = PAIRS_PER_DROPLET * c
    return ImplicitWork(x1=np.zeros((c, 2)), zero=np.zeros((c, 2)), ncm=np.zeros(c, np.int64),
                        ellm=np.zeros_like(ell), vec=np.zeros((IMPLICIT_VECTORS, c, 2)),
                        pi=np.zeros(m, np.int64), pj=np.zeros(m, np.int64), pk=np.zeros((m, CONTACT_BLOCK)),
                        wk=np.zeros((c, JACOBIAN_WALL_BLOCK)), pre=np.zeros((c, JACOBIAN_WALL_BLOCK)),
                        out=np.zeros(O_SIZE), pq=np.zeros(m, np.int64), cs=np.zeros(c + 1, np.int64),
                        cj=np.zeros(2 * m, np.int64), cb=np.zeros((2 * m, CONTACT_BLOCK)))


def grown_contacts(iw: ImplicitWork, ell: np.ndarray) -> ImplicitWork:
    """The implicit scratch with contact rows like ``ell`` and twice the Jacobian's pair arrays."""
    m = 2 * iw.pi.size
    return iw._replace(ellm=np.zeros_like(ell), pi=np.zeros(m, np.int64), pj=np.zeros(m, np.int64),
                       pk=np.zeros((m, CONTACT_BLOCK)), pq=np.zeros(m, np.int64), cj=np.zeros(2 * m, np.int64),
                       cb=np.zeros((2 * m, CONTACT_BLOCK)))


def check_layout(name: str, arr: np.ndarray, size: int) -> np.ndarray:
    """``arr`` if it is a 1-d array of ``size`` entries; a kernel would read past a shorter one."""
    if arr.shape != (size,):
        raise ValueError(f"{name} array has shape {arr.shape}, its layout needs ({size},)")
    return arr
