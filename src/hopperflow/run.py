"""The run loop: steps, exits, replacement, clogs, samples, checkpoints.

``Engine`` holds the state of one hopper (droplets, step count, outflow
bookkeeping, RNG) and advances it with the numba kernel, handling what the
kernel returns to Python for: droplets wholly past the exit (replaced at the
back, or removed when the hopper drains), full buffers and errors.
``simulate`` adds what a run needs on top: the transient rule, stop rules,
clog detection and arch removal (fixed g), samples, snapshots, checkpoints
and progress.  ``settle`` (packing.py) uses the same engine with the exit
blocked.

Every decision is taken at step counts fixed by the parameters (never by
wall-clock time), so a run resumed from a checkpoint retraces the
uninterrupted one bit for bit.
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import arches, implicit
from .driving import D_AEX0, D_AREMOVED, drive_array, driving_state, slab_area
from .hopper import Hopper
from .integrate import (
    C_DT,
    C_SKIN,
    I_ERR_DROPLET,
    I_ERR_VALUE,
    I_G,
    I_NEED,
    I_VMAX,
    METHODS,
    RET_CONTACTS,
    RET_DONE,
    RET_EXITBUF,
    RET_LOGDOMAIN,
    RET_NBCAP,
    RET_NOCONV,
    RET_NONFINITE,
    RET_REMOVE,
    RET_RUNAWAY,
    VISCOUS,
    Buffers,
    advance,
)
from .neighbours import build_neighbours
from .placement import fresh_droplet, place_at_back
from .stability import check_dt, dt_limit

CHUNK_STEPS_MAX = 1000  # longest stretch inside the kernel between Python-side checks
# implicit steps list pairs this many times the dynamics' skin further out (the next if a step outruns it)
BE_SKIN_FACTORS = (4.0, 12.0)


def fresh_list(pos, rad, n, skin, geom, start, idx, inv, ref, wall):
    """build_neighbours, growing the pair arrays until the list fits; (pairs, wall candidates, idx, inv)."""
    while True:
        m, nw = build_neighbours(pos, rad, n, skin, geom, start, idx, inv, ref, wall)
        if m >= 0:
            return m, nw, idx, inv
        idx = np.zeros(2 * (-m) + 64, np.int64)
        inv = np.zeros(2 * (-m) + 64)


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


@dataclass
class Records:
    """What a run stores: exits, samples, clogs, snapshots (all Python lists)."""

    exit_time: list = field(default_factory=list)
    exit_id: list = field(default_factory=list)
    exit_radius: list = field(default_factory=list)
    sample_time: list = field(default_factory=list)
    sample_g: list = field(default_factory=list)
    sample_excess: list = field(default_factory=list)
    sample_out: list = field(default_factory=list)
    sample_phi: list = field(default_factory=list)
    clog_time: list = field(default_factory=list)
    unclog_time: list = field(default_factory=list)
    clog_exits: list = field(default_factory=list)
    arch_ids: list = field(default_factory=list)  # list of lists
    snap_time: list = field(default_factory=list)
    snap_x: list = field(default_factory=list)
    snap_y: list = field(default_factory=list)
    snap_r: list = field(default_factory=list)
    snap_id: list = field(default_factory=list)


class Engine:
    """One hopper's droplets and the machinery to step them."""

    def __init__(self, p, pos, rad, ids, rng, blocked: bool | None = None):
        check_dt(p, rad)
        self.p = p
        self.hopper = Hopper.from_params(p, blocked=blocked)
        self.geom = self.hopper.as_array()
        self.drive = drive_array(p, 0.0, blocked=self.hopper.blocked)
        n = pos.shape[0]
        self.cap = max(n, 1)
        self.pos = np.zeros((self.cap, 2))
        self.rad = np.ones(self.cap)
        self.ids = np.zeros(self.cap, np.int64)
        self.exited = np.zeros(self.cap, np.uint8)
        self.vel = np.zeros((self.cap + 1, 2))  # row cap: zero target of contact padding
        self.pos[:n] = pos
        self.rad[:n] = rad
        self.ids[:n] = ids
        self.n = n
        self.next_id = int(ids.max()) + 1 if n else 0
        self.rng = rng
        self.step = 0
        self.a_removed = (0.0, 0.0)  # compensated sum of removed areas
        self.buf = Buffers(self.cap)
        self.exit_t = np.zeros(4 * self.cap + 64)
        self.exit_slot = np.zeros(4 * self.cap + 64, np.int64)
        self.exit_count = np.zeros(1, np.int64)
        self.stats = np.zeros(6, np.int64)
        self.info = np.zeros(5)
        ig = p.integrator
        self.ctrl = np.array(
            [ig.dt, METHODS[ig.method], VISCOUS[ig.viscous], ig.tol, ig.max_iter, ig.skin * p.droplets.radius_mean]
        )

    # ---- derived ----------------------------------------------------------
    @property
    def dt(self) -> float:
        return self.ctrl[C_DT]

    @property
    def time(self) -> float:
        return self.step * self.ctrl[C_DT]

    def driving(self) -> tuple[float, float, float]:
        """(g, A_excess, A_out) now."""
        self.drive[D_AREMOVED] = self.a_removed[0] + self.a_removed[1]
        return driving_state(self.pos, self.rad, self.n, self.time, self.drive)

    def invalidate_neighbours(self):
        self.buf.nb_meta[2] = 0

    # ---- stepping -----------------------------------------------------------
    def advance(self, nsteps: int) -> list[tuple[float, int, float]]:
        """Step ``nsteps`` times; return the exits [(time, id, radius)] in that stretch."""
        exits = []
        b = self.buf
        left = nsteps
        while left > 0:
            self.drive[D_AREMOVED] = self.a_removed[0] + self.a_removed[1]
            code, taken = advance(
                self.pos, self.rad, self.exited, self.ids, self.n, self.step, left, self.geom, self.drive,
                self.ctrl, self.vel, b.k, b.xs, b.xnew, b.F, b.nc, b.ell, b.S, b.cg, b.dinv,
                b.nb_start, b.nb_idx, b.nb_inv, b.ref_pos, b.wall_cand, b.nb_meta,
                self.exit_t, self.exit_slot, self.exit_count, self.stats, self.info,
            )
            self.step += taken
            left -= taken
            c = int(self.exit_count[0])
            if c:
                slot_of = {int(self.ids[i]): i for i in range(self.n)}
                for q in range(c):
                    did = int(self.exit_slot[q])
                    exits.append((float(self.exit_t[q]), did, float(self.rad[slot_of[did]])))
                self.exit_count[0] = 0
            if code == RET_DONE or code == RET_EXITBUF:
                continue
            if code == RET_REMOVE:
                self._remove_exited()
            elif code == RET_CONTACTS:  # a droplet with more contacts than the rows hold
                b.ell = np.zeros((b.ell.shape[0], 2 * b.ell.shape[1]), np.int64)
            elif code == RET_NBCAP:
                need = int(self.info[I_NEED])
                b.nb_idx = np.zeros(2 * need + 64, np.int64)
                b.nb_inv = np.zeros(2 * need + 64)
            else:
                self._fail(code)
        return exits

    def implicit_step(self, nsteps: int, ff) -> tuple[int, float, np.ndarray]:
        """Try one backward-Euler step of ``nsteps`` x dt (implicit.py); nothing is changed yet.

        Returns (code, local error estimate, (Newton iterations, force
        evaluations)); ``accept_implicit`` applies a converged step.
        """
        n, b = self.n, self.buf
        h = nsteps * self.dt
        self.drive[D_AREMOVED] = self.a_removed[0] + self.a_removed[1]
        # g at the step's end for the present segments beyond the exit (they move by the creep only)
        g, a_exc, _ = driving_state(self.pos, self.rad, n, (self.step + nsteps) * self.dt, self.drive)
        if math.isnan(g):
            self.info[I_ERR_VALUE] = a_exc
            self._fail(RET_LOGDOMAIN)
        if not hasattr(self, "_be"):
            c = self.cap + 1
            self._be = {"x1": np.zeros((c, 2)), "zero": np.zeros((c, 2)), "ncm": np.zeros(c, np.int64),
                        "work": np.zeros((7, c, 2)), "out": np.zeros(3), "start": np.zeros(c, np.int64),
                        "pi": np.zeros(16 * c, np.int64), "pj": np.zeros(16 * c, np.int64), "pk": np.zeros((16 * c, 3)),
                        "wk": np.zeros((c, 4)), "pre": np.zeros((c, 4)),
                        "idx": np.zeros(16 * c, np.int64), "inv": np.zeros(16 * c), "ref": np.zeros((c, 2)),
                        "wall": np.zeros(c, np.int64)}
        be = self._be
        if "ellm" not in be or be["ellm"].shape != b.ell.shape:
            be["ellm"] = np.zeros_like(b.ell)
        xtol = ff.xtol * self.p.droplets.radius_mean
        # its own list, fresh, with a wider skin (a step may carry droplets a long way at low
        # speed), widened again if the step still outruns it; the dynamics' list is left as
        # it was, so a rejected step changes nothing
        for factor in BE_SKIN_FACTORS:
            skin = factor * self.ctrl[C_SKIN]
            m, nw, be["idx"], be["inv"] = fresh_list(self.pos, self.rad, n, skin, self.geom, be["start"], be["idx"],
                                                     be["inv"], be["ref"], be["wall"])
            while True:
                code = implicit.be_step(self.pos, self.vel, be["x1"], be["ref"], 0.5 * skin, self.rad, n, g, h,
                                        self.geom, (be["start"], be["idx"], be["inv"]), be["wall"], nw, b.F, b.nc,
                                        b.ell, b.S, be["zero"], be["ncm"], be["ellm"], be["work"], be["pi"],
                                        be["pj"], be["pk"], be["wk"], be["pre"], xtol, ff.max_newton, ff.max_cg,
                                        be["out"])
                if code != implicit.BE_CONTACTS:
                    break
                b.ell = np.zeros((b.ell.shape[0], 2 * b.ell.shape[1]), np.int64)
                be["ellm"] = np.zeros_like(b.ell)
            if code != implicit.BE_SKIN:
                break
        if code != implicit.BE_CONVERGED:
            return code, math.inf, be["out"].copy()
        return code, float(implicit.step_error(self.pos, be["x1"], self.vel, h, n)), be["out"].copy()

    def accept_implicit(self, nsteps: int):
        """Apply the step ``implicit_step`` converged on: positions, clock, and the mean velocity."""
        n, h = self.n, nsteps * self.dt
        x1 = self._be["x1"]
        self.vel[:n] = (x1[:n] - self.pos[:n]) / h
        self.pos[:n] = x1[:n]
        self.step += nsteps
        self.buf.k[:, :n] = self.vel[:n]  # the exact solver's first guesses
        self.info[I_VMAX] = float(np.sqrt((self.vel[:n] ** 2).sum(axis=1)).max()) if n else 0.0
        # a droplet that exited before the stretch may now be wholly past the exit: it leaves
        # (and is replaced) as after an explicit step, rather than drift away for the whole stretch
        if n and bool(np.any(self.pos[:n, 0] - self.rad[:n] > 0.0)):
            self._remove_exited()

    def _remove_exited(self):
        """Droplets wholly past the exit leave; replaced at the back unless draining."""
        replace = self.p.run.replace
        i = 0
        while i < self.n:
            if self.pos[i, 0] - self.rad[i] > 0.0:
                R = self.rad[i]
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
                    for arr in (self.pos, self.rad, self.ids, self.exited, self.vel):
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
        i = int(self.info[I_ERR_DROPLET])
        did = int(self.ids[i]) if i < self.n else -1
        rmin = float(self.rad[: self.n].min()) if self.n else p.droplets.radius_mean
        limit = dt_limit(p.integrator.method, rmin, p.hopper.wall_force)
        hint = (
            f"dt = {self.dt:g} is above the {p.integrator.method} stability limit {limit:.3g} for the smallest "
            f"droplet (R = {rmin:.3g}, {p.hopper.wall_force} walls): reduce integrator.dt"
            if self.dt > limit
            else "check integrator.dt (try half) and the driving strength"
        )
        if code in (RET_NONFINITE, RET_RUNAWAY):
            what = "non-finite position" if code == RET_NONFINITE else f"runaway speed {self.info[I_ERR_VALUE]:.3g}"
            msg = f"{what} of droplet {did} at t = {t:.6g} (step {self.step}); likely cause: {hint}"
        elif code == RET_NOCONV:
            msg = (f"viscous solver did not reach tol = {p.integrator.tol:g} in {p.integrator.max_iter} iterations "
                   f"at t = {t:.6g} (step {self.step}); raise integrator.max_iter or tol, or check dt ({hint})")
        elif code == RET_LOGDOMAIN:
            msg = (f"1 + s A_excess = {1 + p.driving.stiffness * self.info[I_ERR_VALUE]:.6g} <= 0 at t = {t:.6g} "
                   f"(step {self.step}): g = ln(1 + s A_excess) is undefined; far more has flowed out than the "
                   f"pump supplied (driving.stiffness {p.driving.stiffness:g} too large for this rate?)")
        else:
            msg = f"kernel returned code {code} at t = {t:.6g} (step {self.step})"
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

    # ---- checkpoint state ---------------------------------------------------
    def state(self) -> dict:
        b = self.buf
        return {
            "pos": self.pos[: self.n].copy(), "rad": self.rad[: self.n].copy(), "ids": self.ids[: self.n].copy(),
            "exited": self.exited[: self.n].copy(), "vel": self.vel[: self.n].copy(), "n": self.n,
            "next_id": self.next_id, "step": self.step, "a_removed": list(self.a_removed),
            "stats": self.stats.copy(), "info": self.info.copy(), "ref_pos": b.ref_pos[: self.n].copy(),
            "nb_valid": int(b.nb_meta[2]), "rng": self.rng.bit_generator.state,
            "stages": b.k[:, : self.n].copy(),  # the exact solver's guesses read them
            "skin": float(self.ctrl[C_SKIN]),  # widened by the kernel if droplets outrun it
        }

    def restore(self, st: dict):
        n = int(st["n"])
        self.n = n
        for name in ("pos", "rad", "ids", "exited", "vel"):
            getattr(self, name)[:n] = st[name]
        self.next_id = int(st["next_id"])
        self.step = int(st["step"])
        self.a_removed = tuple(float(v) for v in st["a_removed"])
        self.stats[:] = st["stats"]
        self.info[:] = st["info"]
        self.rng.bit_generator.state = st["rng"]
        b = self.buf
        b.k[:, :n] = st["stages"]
        self.ctrl[C_SKIN] = st["skin"]
        if int(st["nb_valid"]):
            # rebuild exactly the list the interrupted run had: same reference positions
            m, nw, b.nb_idx, b.nb_inv = fresh_list(st["ref_pos"], self.rad, n, self.ctrl[C_SKIN], self.geom,
                                                   b.nb_start, b.nb_idx, b.nb_inv, b.ref_pos, b.wall_cand)
            b.nb_meta[:] = (m, nw, 1)
        else:
            b.nb_meta[2] = 0


def _steps(t: float, dt: float) -> int:
    return int(math.floor(t / dt + 1e-9))


class Run:
    """One simulation: an Engine plus the run's rules and records."""

    def __init__(self, p, engine: Engine):
        self.p = p
        self.e = engine
        self.rec = Records()
        dt = p.integrator.dt
        self.sample_every = max(1, int(round(p.run.sample_dt / dt)))
        self.chunk = min(self.sample_every, CHUNK_STEPS_MAX)
        self.snap_steps = [int(round(t / dt)) for t in p.run.snapshot_times]
        self.max_step = _steps(p.run.max_time, dt) if math.isfinite(p.run.max_time) else None
        self.fixed = p.driving.mode == "fixed"
        self.transient_end = None if (p.run.transient_exits > 0 or not self.fixed) else 0.0
        self.transient_end_exit = 0 if self.transient_end == 0.0 else None
        if self.transient_end == 0.0:
            self._schedule_transient_snapshots()
        self.last_event = 0.0  # time of the last exit or unclog
        self.exits_since_clog = 0
        self.steady_exits = 0
        self.stop_reason = None
        self.wall_seconds = 0.0
        # fast-forward (implicit.py): through compliance clogs and ramps, and at fixed g
        # through the creep that precedes a clog's detection
        self.ff_on = p.fastforward.enabled
        self.ff_active = False
        self.ff_scale = math.inf  # longest jump allowed now (halved on each rejection)
        self.quiet_start = 0.0  # since when the hopper has been quiescent (at chunk boundaries)
        self.ff_backoff = 1  # quiet_time multiplier: doubles on each hand-back until a jump or an exit succeeds
        self.ff_stats = {"jumps": 0, "rejected": 0, "handbacks": 0, "jumped_time": 0.0, "evaluations": 0}

    # ---- rules ------------------------------------------------------------
    def _on_exit(self, t, did, R):
        r = self.rec
        r.exit_time.append(t)
        r.exit_id.append(did)
        r.exit_radius.append(R)
        self.last_event = max(self.last_event, t)
        self.ff_backoff = 1
        self.exits_since_clog += 1
        if self.transient_end is None:
            self._check_transient()
        elif t > self.transient_end:
            self.steady_exits += 1

    def _check_transient(self):
        """Compliance: the outflow rate over the last K exits is within tol of r,
        and at least ``transient_exits`` have exited.  Fixed g: the count alone."""
        run = self.p.run
        k = len(self.rec.exit_time)
        if k < run.transient_exits:
            return
        if self.fixed:
            ok = True
        else:
            K = run.transient_window
            if k <= K:
                return
            times = self.rec.exit_time
            span = times[-1] - times[-1 - K]
            rate = K / span if span > 0 else math.inf
            ok = abs(rate / self.p.driving.rate - 1.0) <= run.transient_tol
        if ok:
            self.transient_end = self.rec.exit_time[-1]
            self.transient_end_exit = k
            self._schedule_transient_snapshots()

    def _schedule_transient_snapshots(self):
        """Snapshots from the end of the transient on, every transient_snapshot_dt."""
        run = self.p.run
        if run.transient_snapshots:
            every = max(1, int(round(run.transient_snapshot_dt / self.p.integrator.dt)))
            first = self.e.step + 1
            self.snap_steps = sorted(set(self.snap_steps) | {first + k * every for k in range(run.transient_snapshots)})

    def _sample(self):
        g, a_exc, a_out = self.e.driving()
        r = self.rec
        r.sample_time.append(self.e.time)
        r.sample_g.append(g)
        r.sample_excess.append(a_exc)
        r.sample_out.append(a_out)
        r.sample_phi.append(self.e.exit_area_fraction(self.p.run.phi_depth * self.p.diameter))

    def _snapshot(self):
        e, r = self.e, self.rec
        r.snap_time.append(e.time)
        r.snap_x.append(e.pos[: e.n, 0].copy())
        r.snap_y.append(e.pos[: e.n, 1].copy())
        r.snap_r.append(e.rad[: e.n].copy())
        r.snap_id.append(e.ids[: e.n].copy())

    def _check_clog(self) -> bool:
        """Fixed g: no exit for quiet_time and every droplet slower than v_max; True if a clog was recorded."""
        e, c = self.e, self.p.clog
        if e.time - self.last_event < c.quiet_time or e.max_speed() >= c.v_max:
            return False
        arch = arches.find_arch(e.pos[: e.n], e.rad[: e.n], e.geom)
        r = self.rec
        r.clog_time.append(self.last_event)
        r.unclog_time.append(e.time)
        r.clog_exits.append(self.exits_since_clog)
        r.arch_ids.append([int(e.ids[i]) for i in arch])
        self.exits_since_clog = 0
        if not self.p.run.replace:
            self.stop_reason = "clogged"
        elif not arch:
            self.stop_reason = "stalled"
        else:
            e.reinsert_at_back(arch)
            self.last_event = e.time
            if len(r.clog_time) >= self.p.run.clogs:
                self.stop_reason = "clogs"
        return True

    # ---- fast-forward ---------------------------------------------------------
    def _check_quiescent(self):
        """Start jumping once no droplet has moved faster than v_enter, nor exited, for quiet_time.

        At fixed g also slower than v_enter_g x g: a droplet with no contact moves at g, so a
        hopper whose fastest droplet is near g is flowing slowly, not creeping to a clog.
        """
        e, ff = self.e, self.p.fastforward
        v_enter = min(ff.v_enter, ff.v_enter_g * self.p.driving.g) if self.fixed else ff.v_enter
        if e.max_speed() >= v_enter:
            self.quiet_start = e.time
        elif e.n and e.time - max(self.quiet_start, self.last_event) >= ff.quiet_time * self.ff_backoff:
            self.ff_active = True
            self.ff_scale = math.inf

    def _jump(self):
        """One implicit step, or its rejection (shorter next try; below min_jump back to the dynamics)."""
        e, p, ff = self.e, self.p, self.p.fastforward
        s0, dt = e.step, e.dt
        t0 = e.time
        _, a_exc0, a_out0 = e.driving()
        # at fixed g nothing rises while the hopper is stuck: only max_jump and the error control cap a step
        cap = ff.max_jump if self.fixed else implicit.jump_time(ff, p.driving.rate, p.driving.stiffness, p.a0, a_exc0)
        T = min(cap, self.ff_scale)
        # whole chunks, so the run's chunk, sample and clog grid stays aligned
        m = max(1, int(T / dt) // self.chunk) * self.chunk
        later = [k for k in self.snap_steps if k > s0]
        if self.max_step is not None:
            later.append(self.max_step)
        if later:
            m = min(m, min(later) - s0)
        phi_depth = p.run.phi_depth * p.diameter
        phi0 = e.exit_area_fraction(phi_depth)
        code, err, out = e.implicit_step(m, ff)
        self.ff_stats["evaluations"] += int(out[1])
        xtol = ff.xtol * p.droplets.radius_mean
        h = m * dt
        unstable = (code == implicit.BE_CONVERGED and h * out[2] > implicit.GROWTH_LIMIT
                    or code == implicit.BE_INDEFINITE and 0.0 < out[2] < math.inf)
        if code != implicit.BE_CONVERGED or err > xtol or unstable:
            self.ff_stats["rejected"] += 1
            # too inaccurate: the step the error estimate allows; a growing mode: the step that
            # resolves it; no solution (an exit, too far for the list): a quarter, bisecting
            if unstable:
                shrink = max(0.1, 0.9 * implicit.GROWTH_LIMIT / (h * out[2]))
            elif code == implicit.BE_CONVERGED:
                shrink = max(0.1, 0.9 * math.sqrt(xtol / err))
            else:
                shrink = 0.25
            self.ff_scale = shrink * m * dt
            # hand back below min_jump, or below one chunk (steps are whole chunks: a shorter
            # try is not possible, and the same rejection would repeat for ever)
            if self.ff_scale < max(ff.min_jump, self.chunk * dt):
                self.ff_active = False
                self.ff_stats["handbacks"] += 1
                # the dynamics gets quiet_time (doubling while tries keep failing) before the next try
                self.quiet_start = e.time
                self.ff_backoff = min(2 * self.ff_backoff, 64)
            return
        e.accept_implicit(m)
        grow_cap = 0.9 * implicit.GROWTH_LIMIT / (h * out[2]) if out[2] > 0 else 2.0
        self.ff_scale = h * min(2.0, grow_cap, 0.9 * math.sqrt(xtol / err) if err > 0 else 2.0)
        self.ff_backoff = 1
        self.ff_stats["jumps"] += 1
        self.ff_stats["jumped_time"] += m * dt
        _, _, a_out1 = e.driving()
        phi1 = e.exit_area_fraction(phi_depth)
        ks = range((s0 // self.sample_every + 1) * self.sample_every, s0 + m + 1, self.sample_every)
        if len(ks):
            times = [k * dt for k in ks]
            g, a_exc, a_out, phi = implicit.interpolate_samples(
                t0, e.time, a_out0, a_out1, phi0, phi1, times, p.driving.rate, p.driving.stiffness, p.a0,
                e.drive[D_AEX0], fixed_g=p.driving.g if self.fixed else None)
            r = self.rec
            r.sample_time.extend(times)
            r.sample_g.extend(g.tolist())
            r.sample_excess.extend(a_exc.tolist())
            r.sample_out.extend(a_out.tolist())
            r.sample_phi.extend(phi.tolist())
        if e.step in self.snap_steps:
            self._snapshot()
        if self.fixed and e.n:
            # the clog rule on the jump's end state (speeds: the step's mean velocities, which bound
            # a decaying creep's final speed from above); a clog's arch goes back to the dynamics
            if self._check_clog():
                self.ff_active = False
                self.quiet_start = e.time

    def _check_stop(self):
        if self.stop_reason:
            return True
        e, run = self.e, self.p.run
        if e.n == 0:
            self.stop_reason = "empty"
        elif self.steady_exits >= run.exits:
            self.stop_reason = "exits"
        elif self.max_step is not None and e.step >= self.max_step:
            self.stop_reason = "max_time"
        return self.stop_reason is not None

    # ---- the loop -----------------------------------------------------------
    def _next_boundary(self) -> int:
        s = self.e.step
        cands = [(s // self.chunk + 1) * self.chunk, (s // self.sample_every + 1) * self.sample_every]
        cands += [k for k in self.snap_steps if k > s]
        if self.max_step is not None:
            cands.append(self.max_step)
        return min(k for k in cands if k > s)

    def execute(self, checkpoint=None, progress=None):
        """Run to a stop rule.  ``checkpoint(run)`` is called at chunk boundaries."""
        e = self.e
        t0 = time.perf_counter()
        if e.step == 0 and not self.rec.sample_time:
            self._sample()
            if 0 in self.snap_steps:
                self._snapshot()
        while not self._check_stop():
            if self.ff_active:
                self._jump()  # ends on a chunk boundary (or a snapshot / max_time step)
            else:
                target = self._next_boundary()
                for t, did, R in sorted(e.advance(target - e.step)):
                    self._on_exit(t, did, R)
                s = e.step
                if s % self.sample_every == 0:
                    self._sample()
                if s in self.snap_steps:
                    self._snapshot()
                if s % self.chunk:
                    continue
                if self.fixed and e.n:
                    self._check_clog()
                if self.ff_on and not self.stop_reason:
                    self._check_quiescent()
            if progress:
                progress(self)
            if checkpoint:
                self.wall_seconds += time.perf_counter() - t0
                t0 = time.perf_counter()
                checkpoint(self)
        self.wall_seconds += time.perf_counter() - t0
        return self


def make_run(p, packing=None) -> Run:
    """A fresh run from a packing (or one settled now from the same seed)."""
    from .packing import load_packing, make_packing

    pk = make_packing(p) if packing is None else load_packing(packing, p)
    rng = np.random.default_rng([p.run.seed, 1])
    eng = Engine(p, pk["pos"], pk["rad"], pk["ids"], rng)
    return Run(p, eng)


def progress_bar(p, quiet: bool):
    """A tqdm callback on stderr: simulated time, exits, ETA (towards the exit target)."""
    if quiet:
        return None, lambda: None
    from tqdm import tqdm

    target = p.run.exits if math.isfinite(p.run.exits) else None
    bar = tqdm(total=target, unit="exit", file=sys.stderr, mininterval=1.0, dynamic_ncols=True,
               disable=not sys.stderr or os.environ.get("HOPPERFLOW_NO_PROGRESS") == "1")

    last = [0.0]

    def update(run: Run):
        now = time.monotonic()
        if now - last[0] < 1.0:  # redraw at most once a second
            return
        last[0] = now
        done = run.steady_exits if target else len(run.rec.exit_time)
        bar.n = min(done, target) if target else done
        g = run.rec.sample_g[-1] if run.rec.sample_g else float("nan")
        bar.set_postfix_str(f"t={run.e.time:.4g} exits={len(run.rec.exit_time)} g={g:.3g}", refresh=False)
        bar.refresh()

    return update, bar.close


def _packing_digest(path) -> str:
    import hashlib

    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4") as ds:
        h = hashlib.sha256()
        for name in ("x", "y", "radius", "droplet_id"):
            h.update(np.ascontiguousarray(ds[name].values).tobytes())
    return h.hexdigest()[:16]


def simulate(p, output, packing=None, quiet: bool = True):
    """Run to completion and write ``output`` atomically; resume from its checkpoint if one fits.

    Returns the xarray Dataset that was written.  On failure no output file
    is written and the checkpoint is removed.
    """
    from . import checkpoint as ckpt
    from .output import run_dataset, write_atomic

    key = p.digest(exclude=("run.checkpoint_every_s",)) + ":" + (_packing_digest(packing) if packing else "generated")
    ck = ckpt.checkpoint_path(output)
    blob = ckpt.load(ck, key)
    if blob is not None:
        st = blob["engine"]
        eng = Engine(p, st["pos"], st["rad"], st["ids"], np.random.default_rng([p.run.seed, 1]))
        run = Run(p, eng)
        ckpt.restore(run, blob)
    else:
        run = make_run(p, packing)
    run.packing_source = str(packing) if packing else f"generated from seed {p.run.seed}"

    every = p.run.checkpoint_every_s
    last = [time.monotonic()]

    def checkpoint(r):
        if time.monotonic() - last[0] >= every:
            ckpt.save(r, ck, key)
            last[0] = time.monotonic()

    update, close = progress_bar(p, quiet)
    try:
        run.execute(checkpoint=checkpoint, progress=update)
    except SimulationError:
        if ck.exists():
            ck.unlink()
        raise
    finally:
        close()
    ds = run_dataset(run)
    write_atomic(ds, output)
    if ck.exists():
        ck.unlink()
    return ds
