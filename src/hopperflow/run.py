"""A run: the rules on top of the engine, and ``simulate``.

``Run`` drives an ``Engine`` (engine.py) to a stop rule: the transient rule,
stop rules (exits, clogs, max_time, an empty hopper), clog detection and
arch removal (fixed g), samples, snapshots, checkpoints and progress, and
hands slow stretches to fast-forward (fastforward.py).  ``simulate`` makes
or resumes a run and writes its file; ``settle`` (packing.py) uses the same
engine with the exit blocked.

Every decision is taken at step counts fixed by the parameters (never by
wall-clock time), so a run resumed from a checkpoint retraces the
uninterrupted one bit for bit.
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from . import arches, preflight, progress
from . import checkpoint as ckpt
from .engine import Engine, SimulationError
from .errors import OutputError
from .fastforward import FastForward
from .interrupts import StopRequests
from .output import run_dataset, write_atomic
from .packing import load_packing, make_packing
from .progress import PackingProgress, RunProgress, warn

CHUNK_STEPS_MAX = 1000  # longest stretch inside the kernel between Python-side checks

__all__ = ["Records", "Run", "SimulationError", "make_run", "simulate"]


@dataclass
class Records:
    """What a run stores: exits, samples, clogs, snapshots (all Python lists)."""

    exit_time: list = field(default_factory=list)
    exit_id: list = field(default_factory=list)
    exit_radius: list = field(default_factory=list)
    removal_time: list = field(default_factory=list)  # when each droplet left at the outlet's end
    removal_id: list = field(default_factory=list)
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

    def add_samples(self, times, g, a_exc, a_out, phi):
        """Append samples given as sequences or arrays (fast-forward's interpolated ones)."""
        self.sample_time.extend(times)
        self.sample_g.extend(np.asarray(g).tolist())
        self.sample_excess.extend(np.asarray(a_exc).tolist())
        self.sample_out.extend(np.asarray(a_out).tolist())
        self.sample_phi.extend(np.asarray(phi).tolist())


def _steps(t: float, dt: float) -> int:
    return int(math.floor(t / dt + 1e-9))


class Run:
    """One simulation: an Engine plus the run's rules and records."""

    def __init__(self, p, engine: Engine):
        self.p = p
        self.e = engine
        self.rec = Records()
        # the grids, in the engine's clock ticks (fixed steps: steps of dt; adaptive: TICKS_PER_DT per dt)
        dt, unit = p.integrator.dt, engine.ticks_per_dt
        self.sample_every = unit * sample_steps(p)
        self.chunk = min(self.sample_every, unit * CHUNK_STEPS_MAX)
        self.snap_steps = [engine.grid_ticks(t) for t in p.run.snapshot_times]
        self.max_step = unit * _steps(p.run.max_time, dt) if math.isfinite(p.run.max_time) else None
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
        self.packing_source = "not recorded"  # what the run started from (make_run and simulate set it)
        # fast-forward: through compliance clogs and ramps, and at fixed g through the
        # creep that precedes a clog's detection
        self.ff = FastForward(p)

    # ---- rules ------------------------------------------------------------
    def _on_exit(self, t, did, R):
        r = self.rec
        r.exit_time.append(t)
        r.exit_id.append(did)
        r.exit_radius.append(R)
        self.last_event = max(self.last_event, t)
        self.ff.on_exit()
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
            unit = self.e.ticks_per_dt
            every = unit * max(1, int(round(run.transient_snapshot_dt / self.p.integrator.dt)))
            first = (self.e.step // unit + 1) * unit
            self.snap_steps = sorted(set(self.snap_steps) | {first + k * every for k in range(run.transient_snapshots)})

    def _sample(self):
        g, a_exc, a_out = self.e.driving()
        r = self.rec
        r.sample_time.append(self.e.time)
        r.sample_g.append(g)
        r.sample_excess.append(a_exc)
        r.sample_out.append(a_out)
        r.sample_phi.append(self.e.exit_area_fraction(self.p.run.phi_depth * self.p.diameter))

    def snapshot(self):
        e, r = self.e, self.rec
        r.snap_time.append(e.time)
        r.snap_x.append(e.pos[: e.n, 0].copy())
        r.snap_y.append(e.pos[: e.n, 1].copy())
        r.snap_r.append(e.rad[: e.n].copy())
        r.snap_id.append(e.ids[: e.n].copy())

    def check_clog(self) -> bool:
        """Fixed g: no exit for quiet_time, every droplet in the hopper below v_max; True if a clog was recorded."""
        e, c = self.e, self.p.clog
        if e.time - self.last_event < c.quiet_time or e.hopper_speed() >= c.v_max:
            return False
        # the arch holds the droplets still behind the exit line: those in an outlet (touching its
        # walls, at no cost behind the line) would otherwise make a spurious "arch" there
        inside = np.nonzero(e.exited[: e.n] == 0)[0]
        arch = [int(inside[i]) for i in arches.find_arch(e.pos[inside], e.rad[inside], e.geom)]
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

    def _collect_removals(self):
        """Move the engine's removals (time, id) into the records."""
        e = self.e
        if e.removed:
            self.rec.removal_time.extend(t for t, _ in e.removed)
            self.rec.removal_id.extend(did for _, did in e.removed)
            e.removed.clear()

    # ---- the loop -----------------------------------------------------------
    def stops_after(self, s: int) -> list[int]:
        """The steps after ``s`` that a stretch of steps must stop at: snapshots and max_time."""
        later = [k for k in self.snap_steps if k > s]
        if self.max_step is not None:
            later.append(self.max_step)
        return later

    def _next_boundary(self) -> int:
        s = self.e.step
        cands = [(s // self.chunk + 1) * self.chunk, (s // self.sample_every + 1) * self.sample_every]
        cands += self.stops_after(s)
        return min(k for k in cands if k > s)

    def execute(self, checkpoint=None, progress=None):
        """Run to a stop rule.  ``checkpoint(run)`` is called at chunk boundaries."""
        e = self.e
        t0 = time.perf_counter()
        if e.step == 0 and not self.rec.sample_time:
            self._sample()
            if 0 in self.snap_steps:
                self.snapshot()
        while not self._check_stop():
            if self.ff.active:
                self.ff.jump(self)  # ends on a chunk boundary (or a snapshot / max_time step)
                self._collect_removals()
            else:
                target = self._next_boundary()
                for t, did, R in sorted(e.advance(target - e.step)):
                    self._on_exit(t, did, R)
                self._collect_removals()  # before any `continue`: a run may stop off the chunk grid
                s = e.step
                if s % self.sample_every == 0:
                    self._sample()
                if s in self.snap_steps:
                    self.snapshot()
                if s % self.chunk:
                    continue
                if self.fixed and e.n:
                    self.check_clog()
                if self.ff.enabled and not self.stop_reason:
                    self.ff.check_quiescent(self)
            if progress:
                progress(self)
            if checkpoint:
                self.wall_seconds += time.perf_counter() - t0
                t0 = time.perf_counter()
                checkpoint(self)
        self.wall_seconds += time.perf_counter() - t0
        return self


def sample_steps(p) -> int:
    """Steps of ``integrator.dt`` between samples (at least one): the sample grid, and the chunk's unless
    it is longer than CHUNK_STEPS_MAX."""
    return max(1, int(round(p.run.sample_dt / p.integrator.dt)))


def make_run(p, packing=None, on_chunk=None) -> Run:
    """A fresh run from a packing: a file, one in memory from make_packing (a dict), or None to settle one
    now from the same seed (``on_chunk`` as make_packing's)."""
    if packing is None:
        pk, source = make_packing(p, on_chunk), f"generated from seed {p.run.seed}"
    elif isinstance(packing, dict):
        pk, source = packing, "settled in memory"
    else:
        pk, source = load_packing(packing, p), str(packing)
    if not pk["settled"]:
        warn(f"the packing {'settled now' if packing is None else source} did not settle: largest speed "
             f"above packing.v_settle = {p.packing.v_settle:g} at packing.max_time = {p.packing.max_time:g}")
    rng = np.random.default_rng([p.run.seed, 1])
    run = Run(p, Engine(p, pk["pos"], pk["rad"], pk["ids"], rng))
    run.packing_source = source
    return run


def _packing_digest(path) -> str:
    with xr.open_dataset(path, engine="netcdf4") as ds:
        h = hashlib.sha256()
        for name in ("x", "y", "radius", "droplet_id"):
            h.update(np.ascontiguousarray(ds[name].values).tobytes())
    return h.hexdigest()[:16]


def _start(p, output, packing, stop: StopRequests, quiet: bool):
    """The run to execute: resumed from the checkpoint beside ``output`` if it fits, else fresh."""
    key = p.digest(exclude=("run.checkpoint_every_s",)) + ":" + (_packing_digest(packing) if packing else "generated")
    ck = ckpt.checkpoint_path(output)
    blob = ckpt.load(ck, key, warn=warn)
    if blob is not None:
        st = blob["engine"]
        run = Run(p, Engine(p, st["pos"], st["rad"], st["ids"], np.random.default_rng([p.run.seed, 1])))
        ckpt.restore(run, blob)
        progress.note(f"resuming from checkpoint {ck} at t = {run.e.time:.6g} "
                      f"({len(run.rec.exit_time)} exits, {len(run.rec.clog_time)} clogs so far)")
    else:
        shown = PackingProgress(p, quiet) if packing is None else None

        def on_chunk(eng):
            shown(eng)
            stop.check("stopped while settling the packing (no checkpoint: the packing restarts)")

        try:
            run = make_run(p, packing, on_chunk if shown else None)
        finally:
            if shown:
                shown.close()
    run.packing_source = str(packing) if packing else f"generated from seed {p.run.seed}"
    return run, ck, key


def simulate(p, output, packing=None, quiet: bool = True):
    """Run to completion and write ``output`` atomically; resume from its checkpoint if one fits.

    The output and checkpoint locations and the packing are checked before
    any work.  Returns the xarray Dataset that was written.  On failure no
    output file is written and the checkpoint is removed; on SIGINT or
    SIGTERM a checkpoint is written and ``Interrupted`` raised, so the same
    call resumes.
    """
    output = preflight.output_path(output)
    preflight.output_path(ckpt.checkpoint_path(output), "checkpoint")
    if packing is not None:
        preflight.input_file(packing, "packing")
    progress.announce_compilation(quiet)
    every = p.run.checkpoint_every_s
    with StopRequests() as stop:
        run, ck, key = _start(p, output, packing, stop, quiet)
        last = [time.monotonic()]

        def checkpoint(r):
            if stop.signum is not None:
                ckpt.save(r, ck, key)
                stop.check(f"checkpoint written to {ck} at t = {r.e.time:.6g}: run the same command to resume")
            if time.monotonic() - last[0] >= every:
                ckpt.save(r, ck, key)
                last[0] = time.monotonic()

        shown = RunProgress(p, quiet)
        try:
            run.execute(checkpoint=checkpoint, progress=shown)
        except SimulationError:
            if ck.exists():
                ck.unlink()
            raise
        finally:
            shown.close(run)
    ds = run_dataset(run)
    try:
        write_atomic(ds, output)
    except OutputError as exc:
        if ck.exists():
            raise OutputError(f"{exc}; its last checkpoint {ck} is kept: the same command resumes from it") from None
        raise
    if ck.exists():
        ck.unlink()
    return ds
