"""The engine: one hopper's droplets and the kernel calls that step them.

``Engine`` holds the state of one hopper (the kernel containers of state.py,
step count, outflow bookkeeping, RNG) and advances it with the numba
kernels, handling what the kernels return to Python for: droplets wholly
leaving at the outlet's end (hopper.removable: replaced at the back, or
removed when the hopper drains; each removal's time is kept in ``removed``),
full buffers, and errors (raised as ``SimulationError`` with a message
naming the time, step, droplet and likely cause).  It knows nothing of a
run's rules (run.py) or of when to take implicit steps (fastforward.py);
``implicit_step`` and ``accept_implicit`` only carry one out.

Every decision is taken at step counts fixed by the parameters (never by
wall-clock time), so a run resumed from a checkpoint retraces the
uninterrupted one bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from . import implicit
from .driving import D_AREMOVED, D_SIZE, drive_array, driving_state, log_argument, slab_area
from .hopper import G_SIZE, Hopper, removable
from .integrate import (
    RET_CONTACTS,
    RET_DONE,
    RET_EXITBUF,
    RET_LOGDOMAIN,
    RET_NBCAP,
    RET_NOCONV,
    RET_NONFINITE,
    RET_REMOVE,
    RET_RUNAWAY,
    advance,
    advance_adaptive,
    control_array,
)
from .neighbours import build_neighbours, max_displacement2
from .placement import fresh_droplet, place_at_back
from .stability import check_dt, dt_limit, step_cap
from .state import (
    C_DT,
    C_SIZE,
    C_SKIN,
    C_SPAN,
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
    TICKS_PER_DT,
    check_layout,
    grown_contacts,
    grown_pairs,
    new_counters,
    new_droplets,
    new_implicit_work,
    new_neighbour_list,
    new_work,
    wider_rows,
)

# implicit steps list pairs this many times the dynamics' skin further out (the next if a step outruns it)
BE_SKIN_FACTORS = (4.0, 12.0)


class SimulationError(RuntimeError):
    """The run cannot go on (blow-up, solver failure, log of a non-positive number)."""


def neumaier_add(total: float, comp: float, x: float) -> tuple[float, float]:
    """Compensated summation: (total, comp) + x without drift over many terms."""
    t = total + x
    if abs(total) >= abs(x):
        comp += (total - t) + x
    else:
        comp += (x - t) + total
    return t, comp


def fresh_list(pos, rad, n, skin, geom, nb):
    """A neighbour list built from ``pos``, its pair arrays grown until it fits; returns the list."""
    while True:
        m, nw = build_neighbours(pos, rad, n, skin, geom, nb.start, nb.idx, nb.inv, nb.ref, nb.wall)
        if m >= 0:
            nb.meta[M_PAIRS] = m
            nb.meta[M_WALL] = nw
            nb.meta[M_VALID] = 1
            return nb
        nb = grown_pairs(nb, -m)


class Engine:
    """One hopper's droplets and the machinery to step them.

    Attributes: ``drops`` (Droplets), ``nb`` (the dynamics' NeighbourList),
    ``work`` (Work), ``counters`` (Counters), ``geom``, ``drive`` and
    ``ctrl`` (the kernels' parameter arrays), ``n`` droplets live out of
    ``cap``, ``step`` and the compensated sum ``a_removed`` of removed area.
    """

    def __init__(self, p, pos, rad, ids, rng, blocked: bool | None = None):
        check_dt(p, rad)
        self.p = p
        self.hopper = Hopper.from_params(p, blocked=blocked)
        self.geom = check_layout("geom", self.hopper.as_array(), G_SIZE)
        self.drive = check_layout("drive", drive_array(p, 0.0, blocked=self.hopper.blocked), D_SIZE)
        self.adaptive = p.integrator.step == "adaptive"
        self.ctrl = check_layout("ctrl", control_array(p, step_cap(p, rad)), C_SIZE)
        # the clock: ticks of ctrl[C_DT]; with adaptive steps dt / TICKS_PER_DT, so the run's grids (whole
        # multiples of dt) are ticks too
        self.ticks_per_dt = TICKS_PER_DT if self.adaptive else 1
        n = pos.shape[0]
        self.cap = max(n, 1)
        self.drops = new_droplets(self.cap)
        self.drops.pos[:n] = pos
        self.drops.rad[:n] = rad
        self.drops.ids[:n] = ids
        self.n = n
        self.next_id = int(ids.max()) + 1 if n else 0
        self.rng = rng
        self.step = 0
        self.a_removed = (0.0, 0.0)  # compensated sum of removed areas
        self.removed: list[tuple[float, int]] = []  # (time, id) of each removal, for the run to collect
        self.nb = new_neighbour_list(self.cap)
        self.work = new_work(self.cap)
        self.counters = new_counters(self.cap)
        self.info[I_LEVEL] = TICKS_PER_DT // 2  # adaptive: the first pair's long step is integrator.dt
        self.iwork = None  # the implicit step's scratch and list, made on their first use
        self.inb = None
        # what the implicit list was built for (fastforward.reuse_list): the droplets' ids and the skin
        self.inb_ids = None
        self.inb_skin = 0.0

    # ---- the arrays by name ---------------------------------------------------
    pos = property(lambda self: self.drops.pos)
    rad = property(lambda self: self.drops.rad)
    ids = property(lambda self: self.drops.ids)
    exited = property(lambda self: self.drops.exited)
    vel = property(lambda self: self.drops.vel)
    stats = property(lambda self: self.counters.stats)
    info = property(lambda self: self.counters.info)

    @property
    def dt(self) -> float:
        """The clock's tick: integrator.dt with fixed steps, dt / TICKS_PER_DT with adaptive ones."""
        return self.ctrl[C_DT]

    def grid_ticks(self, t: float) -> int:
        """The tick of time ``t`` rounded to a whole number of integrator.dt (where the run's grids lie)."""
        return self.ticks_per_dt * int(round(t / self.p.integrator.dt))

    @property
    def time(self) -> float:
        return self.step * self.ctrl[C_DT]

    def driving(self) -> tuple[float, float, float]:
        """(g, A_excess, A_out) now."""
        self._sync_removed()
        return driving_state(self.pos, self.rad, self.n, self.time, self.drive)

    def _sync_removed(self):
        self.drive[D_AREMOVED] = self.a_removed[0] + self.a_removed[1]

    def invalidate_neighbours(self):
        self.nb.meta[M_VALID] = 0

    # ---- stepping -----------------------------------------------------------
    def advance(self, nsteps: int) -> list[tuple[float, int, float]]:
        """Advance the clock by ``nsteps`` ticks (fixed steps: ``nsteps`` steps); return the exits
        [(time, id, radius)] in that stretch."""
        if self.adaptive and nsteps % 2:
            raise ValueError(f"adaptive steps advance by an even number of ticks (asked for {nsteps}): use "
                             "grid_ticks(t) for a time t")
        exits = []
        c = self.counters
        left = nsteps
        kernel = advance_adaptive if self.adaptive else advance
        while left > 0:
            self._sync_removed()
            code, taken = kernel(self.drops, self.n, self.step, left, self.geom, self.drive, self.ctrl,
                                 self.work, self.nb, c)
            self.step += taken
            left -= taken
            k = int(c.exit_count[0])
            if k:
                slot_of = {int(self.ids[i]): i for i in range(self.n)}
                for q in range(k):
                    did = int(c.exit_slot[q])
                    exits.append((float(c.exit_t[q]), did, float(self.rad[slot_of[did]])))
                c.exit_count[0] = 0
            if code == RET_DONE or code == RET_EXITBUF:
                continue
            if code == RET_REMOVE:
                self._remove_exited()
            elif code == RET_CONTACTS:  # a droplet with more contacts than the rows hold
                self.work = self.work._replace(ell=wider_rows(self.work.ell))
            elif code == RET_NBCAP:
                self.nb = grown_pairs(self.nb, int(self.info[I_NEED]))
            else:
                self._fail(code)
        return exits

    def implicit_step(self, nsteps: int, ff) -> tuple[int, float, np.ndarray]:
        """Try one backward-Euler step of ``nsteps`` x dt (implicit.py); nothing is changed yet.

        Returns (code, local error estimate, (Newton iterations, force
        evaluations, growth rate)); ``accept_implicit`` applies a converged step.
        """
        n = self.n
        h = nsteps * self.dt
        self._sync_removed()
        # g at the step's end for the present segments beyond the exit (they move by the creep only)
        g, a_exc, _ = driving_state(self.pos, self.rad, n, (self.step + nsteps) * self.dt, self.drive)
        if math.isnan(g):
            self.info[I_ERR_VALUE] = a_exc
            self._fail(RET_LOGDOMAIN)
        if self.iwork is None:
            self.iwork = new_implicit_work(self.cap, self.work.ell)
        if self.inb is None:
            self.inb = new_neighbour_list(self.cap)
        if self.iwork.ellm.shape != self.work.ell.shape:
            self.iwork = self.iwork._replace(ellm=np.zeros_like(self.work.ell))
        xtol = ff.xtol * self.p.droplets.radius_mean
        kind = implicit.PRECONDITIONERS.index(ff.preconditioner)
        # its own list with a wider skin (a step may carry droplets a long way at low speed), widened
        # again if the step still outruns it; the dynamics' list is left as it was, so a rejected step
        # changes nothing.  Fresh for each try, or (reuse_list) the last try's while it still holds
        # the same droplets within a quarter of its skin of where it was built
        skins = [None] if ff.reuse_list and self._implicit_list_holds() else []
        for skin in skins + [f * self.ctrl[C_SKIN] for f in BE_SKIN_FACTORS]:
            if skin is None:
                skin = self.inb_skin
            else:
                self.inb = fresh_list(self.pos, self.rad, n, skin, self.geom, self.inb)
                self.inb_ids, self.inb_skin = self.ids[:n].copy(), skin
            while True:
                code = implicit.be_step(self.pos, self.vel, self.rad, n, g, h, self.geom, self.inb, 0.5 * skin,
                                        self.work, self.iwork, xtol, ff.max_newton, ff.max_cg, kind)
                if code != implicit.BE_CONTACTS:
                    break
                # more contacts than the rows (or the Jacobian's pair arrays) hold: widen and retry
                self.work = self.work._replace(ell=wider_rows(self.work.ell))
                self.iwork = grown_contacts(self.iwork, self.work.ell)
            if code != implicit.BE_SKIN:
                break
        out = self.iwork.out.copy()
        if code != implicit.BE_CONVERGED:
            return code, math.inf, out
        return code, float(implicit.step_error(self.pos, self.iwork.x1, self.vel, h, n)), out

    def _implicit_list_holds(self) -> bool:
        """Whether the implicit list was built for these droplets, all within a quarter skin of its build."""
        n = self.n
        if self.inb_ids is None or len(self.inb_ids) != n or not np.array_equal(self.inb_ids, self.ids[:n]):
            return False
        return max_displacement2(self.pos, self.inb.ref, n) < (0.25 * self.inb_skin) ** 2

    def accept_implicit(self, nsteps: int):
        """Apply the step ``implicit_step`` converged on: positions, clock, and the mean velocity."""
        n, h = self.n, nsteps * self.dt
        x1 = self.iwork.x1
        in_hopper = self.pos[:n, 0] - self.rad[:n] <= 0.0  # at the step's start, as the explicit steps count
        self.vel[:n] = (x1[:n] - self.pos[:n]) / h
        self.pos[:n] = x1[:n]
        self.step += nsteps
        self.work.k[:, :n] = self.vel[:n]  # the exact solver's first guesses
        speed = np.sqrt((self.vel[:n] ** 2).sum(axis=1))
        self.info[I_VMAX] = float(speed.max()) if n else 0.0
        self.info[I_VHOP] = float(speed[in_hopper].max()) if in_hopper.any() else 0.0
        # a droplet that exited before the stretch may now be due to leave: it does (and is
        # replaced) as after an explicit step, rather than drift away for the whole stretch
        if n and removable.py_func(self.pos[:n, 0], self.rad[:n], self.geom).any():
            self._remove_exited()

    def _remove_exited(self):
        """Droplets past the outlet's end leave; replaced at the back unless draining."""
        replace = self.p.run.replace
        i = 0
        while i < self.n:
            if removable.py_func(self.pos[i, 0], self.rad[i], self.geom):
                R = self.rad[i]
                self.removed.append((self.time, int(self.ids[i])))
                self.a_removed = neumaier_add(*self.a_removed, math.pi * R * R)
                if replace:
                    others = np.ones(self.n, bool)
                    others[i] = False
                    Rn, x, y = fresh_droplet(self.rng, self.p, self.pos[: self.n][others],
                                             self.rad[: self.n][others], self.hopper)
                    self._put(i, x, y, Rn, self.next_id)
                    self.next_id += 1
                else:
                    last = self.n - 1
                    for arr in self.drops:
                        arr[i] = arr[last]
                    self.n -= 1
                    continue
            i += 1
        self.invalidate_neighbours()

    def _put(self, i, x, y, R, did):
        self.pos[i] = (x, y)
        self.rad[i] = R
        self.ids[i] = did
        self.exited[i] = 0
        # an isolated droplet moves at speed g: the natural first guess
        self.vel[i] = (self.info[I_G], 0.0)

    def reinsert_at_back(self, slots: list[int]):
        """Move these droplets (same radius and id) to the back of the pile."""
        keep = np.ones(self.n, bool)
        keep[slots] = False
        for i in slots:
            x, y = place_at_back(self.rng, self.pos[: self.n][keep], self.rad[: self.n][keep], self.rad[i], self.hopper)
            self._put(i, x, y, self.rad[i], int(self.ids[i]))
            keep[i] = True
        self.invalidate_neighbours()

    def _fail(self, code):
        p = self.p
        t = self.time
        at = f"{'tick' if self.adaptive else 'step'} {self.step}"
        i = int(self.info[I_ERR_DROPLET])
        did = int(self.ids[i]) if i < self.n else -1
        rmin = float(self.rad[: self.n].min()) if self.n else p.droplets.radius_mean
        limit = dt_limit(p.integrator.method, rmin, p.hopper.wall_force)
        hint = (
            "adaptive steps: check integrator.error_tol (try a tenth) and the driving strength" if self.adaptive
            else f"dt = {self.dt:g} is above the {p.integrator.method} stability limit {limit:.3g} for the smallest "
            f"droplet (R = {rmin:.3g}, {p.hopper.wall_force} walls): reduce integrator.dt"
            if self.dt > limit
            else "check integrator.dt (try half) and the driving strength"
        )
        if code in (RET_NONFINITE, RET_RUNAWAY):
            what = "non-finite position" if code == RET_NONFINITE else f"runaway speed {self.info[I_ERR_VALUE]:.3g}"
            msg = f"{what} of droplet {did} at t = {t:.6g} ({at}); likely cause: {hint}"
        elif code == RET_NOCONV:
            msg = (f"viscous solver did not reach tol = {p.integrator.tol:g} in {p.integrator.max_iter} iterations "
                   f"at t = {t:.6g} ({at}); raise integrator.max_iter or tol, or check dt ({hint})")
        elif code == RET_LOGDOMAIN:
            arg = log_argument(self.info[I_ERR_VALUE], p.driving.stiffness)
            msg = (f"1 + s A_excess = {arg:.6g} <= 0 at t = {t:.6g} "
                   f"({at}): g = ln(1 + s A_excess) is undefined; far more has flowed out than the "
                   f"pump supplied (driving.stiffness {p.driving.stiffness:g} too large for this rate?)")
        else:
            msg = f"kernel returned code {code} at t = {t:.6g} ({at})"
        raise SimulationError(msg)

    # ---- inspection -------------------------------------------------------
    def exit_area_fraction(self, depth: float) -> float:
        """Area fraction of droplets in the hopper between x = -depth and the exit line.

        Each droplet contributes the part of its disk inside the slab
        (difference of two circular segments); the region is the hopper's
        cross-section over the slab.  Overlaps count twice, as in an image.
        """
        return float(slab_area(self.pos, self.rad, self.n, depth) / self.hopper.region_area(depth))

    def max_speed(self) -> float:
        return float(self.info[I_VMAX])

    def hopper_speed(self) -> float:
        """The largest speed of droplets not wholly past the exit line (what the clog rule and fast-forward see)."""
        return float(self.info[I_VHOP])

    # ---- checkpoint state ---------------------------------------------------
    def state(self) -> dict:
        n = self.n
        return {
            "pos": self.pos[:n].copy(), "rad": self.rad[:n].copy(), "ids": self.ids[:n].copy(),
            "exited": self.exited[:n].copy(), "vel": self.vel[:n].copy(), "n": n,
            "next_id": self.next_id, "step": self.step, "a_removed": list(self.a_removed),
            "stats": self.stats.copy(), "info": self.info.copy(), "ref_pos": self.nb.ref[:n].copy(),
            "nb_valid": int(self.nb.meta[M_VALID]), "rng": self.rng.bit_generator.state,
            "stages": self.work.k[:, :n].copy(),  # the exact solver's guesses read them
            "skin": float(self.ctrl[C_SKIN]),  # widened by the kernel if droplets outrun it
            # adaptive steps' longest pair: from the radii at the start, which later droplets may not share
            "span": float(self.ctrl[C_SPAN]),
            # the implicit list a reusing run would try next (fastforward.reuse_list): rebuilt as it was
            "implicit_list": None if self.inb_ids is None or not self.p.fastforward.reuse_list else {
                "ref": self.inb.ref[:len(self.inb_ids)].copy(), "ids": self.inb_ids.copy(), "skin": self.inb_skin},
        }

    def restore(self, st: dict):
        n = int(st["n"])
        self.n = n
        for name in ("pos", "rad", "ids", "exited", "vel"):
            getattr(self.drops, name)[:n] = st[name]
        self.next_id = int(st["next_id"])
        self.step = int(st["step"])
        self.a_removed = tuple(float(v) for v in st["a_removed"])
        self.stats[:] = st["stats"]
        self.info[:] = st["info"]
        self.rng.bit_generator.state = st["rng"]
        self.work.k[:, :n] = st["stages"]
        self.ctrl[C_SKIN] = st["skin"]
        self.ctrl[C_SPAN] = st["span"]
        il = st.get("implicit_list")
        # only a list the next try could reuse matters (any other is rebuilt, as it would have been)
        if il is not None and len(il["ids"]) == n and np.array_equal(il["ids"], self.ids[:n]):
            self.inb = fresh_list(il["ref"], self.rad, n, il["skin"], self.geom,
                                  self.inb if self.inb is not None else new_neighbour_list(self.cap))
            self.inb_ids, self.inb_skin = il["ids"].copy(), float(il["skin"])
        else:
            self.inb_ids = None  # whatever list this engine held is not the interrupted run's
        if int(st["nb_valid"]):
            # rebuild exactly the list the interrupted run had: same reference positions
            self.nb = fresh_list(st["ref_pos"], self.rad, n, self.ctrl[C_SKIN], self.geom, self.nb)
        else:
            self.nb.meta[M_VALID] = 0
