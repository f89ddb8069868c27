"""Fast-forward through clogs: follow mechanical equilibrium while g creeps up.

In a clog of a compliance run nothing exits, so A_excess grows exactly as
r a0 t (less the straddling segments, which barely move) and g(t) rises
slowly; the droplets sit at the force balance of the current g and creep
along with it at speeds ~ (dx*/dg)(dg/dt), far below anything the dynamics
resolves.  Integrating that stretch with fixed RK4 steps costs 1/(r dt) steps
per unit of A_excess for no information.

Instead the run jumps: time advances by a whole stretch Dt (an integer number
of steps, so time stays step count x dt), g is raised to its value at the
new time, and the droplets are moved to the mechanical equilibrium of that g
(net force F_i = 0 on every droplet: contact + wall + g R_i^2 along x; the
viscous forces vanish with the velocities).  The forces are conservative at
fixed g, so the equilibrium is a local minimum of the energy and is found by
FIRE (Bitzek et al. 2006; the semi-implicit variant with the half-step
correction of Guenole et al. 2020), started from the previous equilibrium.

A jump is rejected, and the run falls back to the dynamics, when there is no
equilibrium nearby: the arch yields or a plastic rearrangement starts.  Then
FIRE either lets a droplet cross the exit line, moves one further than
``d_yield`` from where it started, or does not converge in ``max_iter``
force evaluations.  The jump is then halved (bisection towards the yield
point) until it is shorter than ``min_jump``; from there RK4 takes over.

Error control: a jump changes g by at most ``dg``, so the g at which a clog
breaks is known to within dg (plus the quasi-static lag of the real
dynamics, ~ (dg/dt) x relaxation time, negligible at the rates where
fast-forward pays).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .forces import contact_and_driving_forces
from .neighbours import build_neighbours, max_displacement2

# relax() outcomes
QS_CONVERGED, QS_YIELD, QS_NOCONV, QS_NBCAP = range(4)

# FIRE constants (Bitzek et al. 2006)
N_DELAY = 5
F_INC = 1.1
F_DEC = 0.5
ALPHA0 = 0.1
F_ALPHA = 0.99


@njit(cache=True)
def relax(pos, rad, n, g, geom, skin, nb_start, nb_idx, nb_inv, ref_pos, wall_cand, nb_meta,
          F, nc, ell, S, zero, v, x0, ftol, max_iter, d_yield, dt_max, out):
    """Move ``pos`` to the force balance at driving g, by FIRE with mass R_i^2.

    Returns a QS_* code; ``out`` gets (force evaluations, largest residual
    force, largest displacement from the start).  ``pos`` is left where the
    search stopped: the caller restores it on anything but QS_CONVERGED.
    Masses R_i^2 make every droplet's contact frequency scale like its
    relaxation rate in the dynamics, so one FIRE step size suits all radii.
    """
    for i in range(n):
        x0[i, 0] = pos[i, 0]
        x0[i, 1] = pos[i, 1]
        v[i, 0] = 0.0
        v[i, 1] = 0.0
    dt = 0.1 * dt_max
    alpha = ALPHA0
    n_pos = 0
    half_skin2 = (0.5 * skin) ** 2
    d_yield2 = d_yield * d_yield
    fmax = math.inf
    dmax2 = 0.0
    it = 0
    while it < max_iter:
        if nb_meta[2] == 0 or max_displacement2(pos, ref_pos, n) >= half_skin2:
            m, nw = build_neighbours(pos, rad, n, skin, geom, nb_start, nb_idx, nb_inv, ref_pos, wall_cand)
            if m < 0:
                nb_meta[2] = 0
                out[0] = -m
                return QS_NBCAP
            nb_meta[0] = m
            nb_meta[1] = nw
            nb_meta[2] = 1
        _, w = contact_and_driving_forces(pos, rad, n, g, nb_start, nb_idx, nb_inv, wall_cand, nb_meta[1], geom,
                                          F, nc, ell, True, zero, S)
        it += 1
        f2max = 0.0
        p = 0.0
        ff = 0.0
        for i in range(n):
            f2 = F[i, 0] * F[i, 0] + F[i, 1] * F[i, 1]
            if f2 > f2max:
                f2max = f2
            p += F[i, 0] * v[i, 0] + F[i, 1] * v[i, 1]
            ff += f2 / (rad[i] * rad[i])
        fmax = math.sqrt(f2max)
        if fmax <= ftol:
            out[0] = it
            out[1] = fmax
            out[2] = math.sqrt(dmax2)
            return QS_CONVERGED
        if p > 0.0:
            n_pos += 1
            if n_pos > N_DELAY:
                dt = min(dt * F_INC, dt_max)
                alpha *= F_ALPHA
        else:
            n_pos = 0
            dt *= F_DEC
            alpha = ALPHA0
            for i in range(n):  # step back half a step: the uphill move is undone
                pos[i, 0] -= 0.5 * dt * v[i, 0]
                pos[i, 1] -= 0.5 * dt * v[i, 1]
                v[i, 0] = 0.0
                v[i, 1] = 0.0
        # semi-implicit Euler, then FIRE's mixing of v towards F (mass-weighted norms)
        vv = 0.0
        for i in range(n):
            if F[i, 0] * v[i, 0] + F[i, 1] * v[i, 1] < 0.0:
                # this droplet is moving uphill while the global power is still positive (the pile
                # behind it descending): stop it, or its momentum carries it over shallow barriers the
                # overdamped dynamics cannot cross -- out through a marginal arch, above all
                v[i, 0] = 0.0
                v[i, 1] = 0.0
            m_i = rad[i] * rad[i]
            v[i, 0] += dt * F[i, 0] / m_i
            v[i, 1] += dt * F[i, 1] / m_i
            vv += m_i * (v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1])
        mix = alpha * math.sqrt(vv / ff) if ff > 0.0 else 0.0
        for i in range(n):
            m_i = rad[i] * rad[i]
            vx = (1.0 - alpha) * v[i, 0] + mix * F[i, 0] / m_i
            vy = (1.0 - alpha) * v[i, 1] + mix * F[i, 1] / m_i
            v[i, 0] = vx
            v[i, 1] = vy
            xo = pos[i, 0]
            xn = xo + dt * vx
            pos[i, 0] = xn
            pos[i, 1] += dt * vy
            if xo < 0.0 <= xn:  # a centre crossing the exit line: the arch is going
                out[0] = it
                return QS_YIELD
            dx = xn - x0[i, 0]
            dy = pos[i, 1] - x0[i, 1]
            d2 = dx * dx + dy * dy
            if d2 > dmax2:
                dmax2 = d2
                if d2 > d_yield2:
                    out[0] = it
                    out[2] = math.sqrt(d2)
                    return QS_YIELD
    out[0] = it
    out[1] = fmax
    out[2] = math.sqrt(dmax2)
    return QS_NOCONV


def fire_step_max(smallest_radius: float) -> float:
    """FIRE's largest step for mass R^2: contact stiffness ~ F0/R per contact, up to ~6 contacts.

    Velocity Verlet is stable for omega dt < 2 with omega^2 ~ 6 F0 / R^3;
    half of that bound leaves room for the wall springs.
    """
    return 0.5 * 2.0 / math.sqrt(6.0 / smallest_radius**3)


def jump_time(ff, rate: float, stiffness: float, a0: float, a_excess: float) -> float:
    """The stretch over which g = ln(1 + s A_excess) rises by ``ff.dg`` with the exit blocked.

    dg/dt = s r a0 / (1 + s A_excess) while nothing leaves.
    """
    dgdt = stiffness * rate * a0 / (1.0 + stiffness * a_excess)
    return min(ff.dg / dgdt, ff.max_jump)


def interpolate_samples(t0, t1, a_out0, a_out1, phi0, phi1, times, rate, stiffness, a0, a_excess0=0.0):
    """g, A_excess, A_out and phi at ``times`` inside a jump (linear in the end states).

    A_out moves only by the creep of the straddling segments, phi by the creep
    of the packing: linear interpolation between the two equilibria is exact
    to first order in the jump.
    """
    times = np.asarray(times, float)
    w = (times - t0) / (t1 - t0) if t1 > t0 else np.ones_like(times)
    a_out = a_out0 + w * (a_out1 - a_out0)
    a_exc = rate * a0 * times + a_excess0 - a_out
    g = np.log1p(stiffness * a_exc)
    phi = phi0 + w * (phi1 - phi0)
    return g, a_exc, a_out, phi
