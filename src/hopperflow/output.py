"""The run's NetCDF file: what is stored, with units and long names.

Dimensions: ``exit`` (one per droplet that crossed the exit line, in time
order), ``time`` (samples every run.sample_dt), ``clog`` and ``arch_member``
(fixed g), ``snapshot`` and ``slot`` (configurations at run.snapshot_times).
Attributes hold the full parameter set as YAML, the seed, package version,
git commit, why the run stopped, and the transient rule's outcome.  Wall
time is an attribute, not a variable, so that data variables of a resumed
run equal an uninterrupted one bit for bit.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from .errors import OutputError
from .provenance import provenance
from .state import S_ITERS, S_REBUILDS, S_REDOS, S_SOLVES, S_STEPS

T_UNITS = "b_droplet <R> / F0 (simulation time)"
L_UNITS = "simulation length (radius_mean = mean radius)"
A_UNITS = "simulation length^2"


def _v(dims, data, units, long_name, **extra):
    return (dims, data, {"units": units, "long_name": long_name, **extra})


def run_dataset(run) -> xr.Dataset:
    p, e, r = run.p, run.e, run.rec
    order = np.argsort(np.asarray(r.exit_time, float), kind="stable")
    et = np.asarray(r.exit_time, float)[order]
    steady = et > run.transient_end if run.transient_end is not None else np.zeros(et.size, bool)
    nclog = len(r.clog_time)
    amax = max((len(a) for a in r.arch_ids), default=0)
    arch = np.full((nclog, amax), -1, np.int64)
    for k, a in enumerate(r.arch_ids):
        arch[k, : len(a)] = a
    nsnap = len(r.snap_time)
    smax = max((len(x) for x in r.snap_x), default=0)

    def pad(rows, fill, dtype):
        out = np.full((nsnap, smax), fill, dtype)
        for k, row in enumerate(rows):
            out[k, : len(row)] = row
        return out

    st = e.stats
    solves = int(st[S_SOLVES])
    data = {
        "exit_time": _v("exit", et, T_UNITS, "time the droplet centre crossed the exit line x = 0"),
        "droplet_id": _v("exit", np.asarray(r.exit_id, np.int64)[order], "1", "identifier of the exiting droplet"),
        "droplet_radius": _v("exit", np.asarray(r.exit_radius, float)[order], L_UNITS, "radius of the exiting droplet"),
        "steady": _v("exit", steady.astype(np.int8), "1", "exit after the initial transient (1) or during it (0)"),
        "g": _v("time", np.asarray(r.sample_g, float), "F0 / <R>^2", "driving force per R^2"),
        "A_excess": _v("time", np.asarray(r.sample_excess, float), A_UNITS, "area pumped in minus area out, r a0 t - A_out"),
        "A_out": _v("time", np.asarray(r.sample_out, float), A_UNITS,
                    "area that has left: removed droplets plus segments beyond x = 0"),
        "phi_exit": _v("time", np.asarray(r.sample_phi, float), "1",
                       "area fraction of droplets within run.phi_depth d behind the exit"),
        "clog_time": _v("clog", np.asarray(r.clog_time, float), T_UNITS, "time of the last exit before the clog"),
        "unclog_time": _v("clog", np.asarray(r.unclog_time, float), T_UNITS,
                          "time the clog was detected and its arch removed"),
        "clog_exits": _v("clog", np.asarray(r.clog_exits, np.int64), "1", "droplets exited since the previous clog"),
        "arch_size": _v("clog", np.asarray([len(a) for a in r.arch_ids], np.int64), "1", "droplets in the arch"),
        "arch_droplet_id": _v(("clog", "arch_member"), arch, "1", "identifiers of the arch droplets (-1 = none)"),
        "snapshot_x": _v(("snapshot", "slot"), pad(r.snap_x, np.nan, float), L_UNITS, "droplet centre, flow direction"),
        "snapshot_y": _v(("snapshot", "slot"), pad(r.snap_y, np.nan, float), L_UNITS, "droplet centre, transverse"),
        "snapshot_radius": _v(("snapshot", "slot"), pad(r.snap_r, np.nan, float), L_UNITS, "droplet radius"),
        "snapshot_droplet_id": _v(("snapshot", "slot"), pad(r.snap_id, -1, np.int64), "1", "droplet identifier (-1 = empty)"),
        "n_steps": _v((), np.int64(st[S_STEPS]), "1", "time steps taken"),
        "n_neighbour_rebuilds": _v((), np.int64(st[S_REBUILDS]), "1", "neighbour-list rebuilds"),
        "n_step_redos": _v((), np.int64(st[S_REDOS]), "1", "steps redone after a stage left the skin"),
        "mean_solver_iterations": _v((), float(st[S_ITERS]) / solves if solves else 0.0, "1",
                                     "mean conjugate-gradient iterations per viscous solve (exact only)"),
        "final_time": _v((), e.time, T_UNITS, "simulated time at the end of the run"),
        "n_droplets_left": _v((), np.int64(e.n), "1", "droplets in the hopper at the end"),
    }
    coords = {
        "time": ("time", np.asarray(r.sample_time, float), {"units": T_UNITS, "long_name": "sample time"}),
        "snapshot_time": ("snapshot", np.asarray(r.snap_time, float), {"units": T_UNITS, "long_name": "snapshot time"}),
    }
    attrs = {
        "title": "hopperflow simulation run",
        "config": p.to_yaml(),
        "seed": p.run.seed,
        "driving_mode": p.driving.mode,
        "a0": p.a0,
        "stop_reason": run.stop_reason or "unfinished",
        "transient_end_time": run.transient_end if run.transient_end is not None else np.nan,
        "transient_exits_count": run.transient_end_exit if run.transient_end_exit is not None else len(et),
        "wall_seconds": run.wall_seconds,
        "packing": run.packing_source,
        **{f"fastforward_{k}": v for k, v in run.ff.stats.items()},
        **provenance(),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _free_space(folder: Path) -> str:
    try:
        return f" ({shutil.disk_usage(folder).free / 2**20:.3g} MiB free there)"
    except OSError:
        return ""


def file_mode() -> int:
    """The mode a new file gets under the current umask (0644 under the usual 022)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_file(path: str | os.PathLike, what: str = "output"):
    """Yield a temporary name beside ``path``; on success it becomes ``path`` (mode as the umask says).

    On any failure the temporary file is removed and ``path`` is left as it
    was (a previous checkpoint stays intact); a failed write (a full disk,
    say) is raised as ``OutputError`` with one line naming the file.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
        yield tmp
        os.chmod(tmp, file_mode())
        os.replace(tmp, path)
        tmp = None
    except (OSError, RuntimeError) as exc:  # netCDF4 reports a full disk as RuntimeError("NetCDF: HDF error")
        reason = getattr(exc, "strerror", None) or str(exc)
        raise OutputError(f"cannot write {what} {path}: {reason}{_free_space(path.parent)}") from None
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def write_atomic(ds: xr.Dataset, path: str | os.PathLike, what: str = "output") -> None:
    """Write to a temporary file beside ``path``, then rename over it."""
    with atomic_file(path, what) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
