"""The run's NetCDF file: what is stored, with units and long names (CF-1.8).

Dimensions: ``exit`` (one per droplet that crossed the exit line, in time
order; coordinate ``exit``, the exit number), ``sample_time`` (samples every
run.sample_dt; named ``time`` in files written before the CF metadata, which
runfile.open_run still reads), ``clog`` and ``arch_member`` (fixed g),
``snapshot`` and ``slot`` (configurations at run.snapshot_times).
Attributes hold the full parameter set as YAML, the seed, package, numpy,
numba and Python versions, git commit, why the run stopped, and the
transient rule's outcome, beside CF's ``Conventions``, ``history`` and
``references``.  Wall time is an attribute, not a variable, so that data
variables of a resumed run equal an uninterrupted one bit for bit.

The model's units are dimensionless (F0 = b_droplet = b_plate = 1): such a
variable has ``units = "1"`` and its scale in ``long_name``; integers are
int32 (``int32`` refuses values that do not fit); coordinates have no
``_FillValue``.  packing.py and summaries.py use the same helpers.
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
from .provenance import file_attrs, provenance
from .runfile import SAMPLE_TIME
from .state import S_ESTIMATES, S_FLOORED, S_ITERS, S_REBUILDS, S_REDOS, S_REJECTS, S_SOLVES, S_STEPS

TITLE = "hopperflow simulation run"
# the scale of a dimensionless model quantity, said in its long_name (its units are "1")
T_SCALE = "units of b_droplet <R> / F0"
L_SCALE = "simulation length units, mean radius <R> = droplets.radius_mean"
A_SCALE = "simulation length units squared"
G_SCALE = "units of F0 / <R>^2"
INT32 = np.iinfo(np.int32)


def int32(values, name: str) -> np.ndarray:
    """``values`` as int32, equal value for value; ``OutputError`` naming ``name`` if one does not fit."""
    a = np.asarray(values)
    if a.size and (a.min() < INT32.min or a.max() > INT32.max):
        raise OutputError(f"cannot store {name} as int32: its values run from {a.min()} to {a.max()}, "
                          f"outside [{INT32.min}, {INT32.max}]")
    with np.errstate(invalid="ignore"):
        out = a.astype(np.int32)
    if not np.array_equal(out, a):
        raise OutputError(f"cannot store {name} as int32: it holds values that are not integers")
    return out


def scaled(long_name: str, scale: str) -> str:
    return f"{long_name} ({scale})"


def _storable(attrs: dict) -> None:
    """Attributes netCDF can hold: a boolean as int8 0/1, None as the string "none"."""
    for k, v in attrs.items():
        if isinstance(v, bool | np.bool_):
            attrs[k] = np.int8(v)
        elif v is None:
            attrs[k] = "none"


def cf_dataset(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` ready to write: coordinates without a ``_FillValue`` (CF 2.5.1), attributes netCDF can hold."""
    _storable(ds.attrs)
    for name in ds.variables:
        _storable(ds[name].attrs)
    for name in ds.coords:
        ds[name].encoding["_FillValue"] = None
    return ds


def _v(dims, data, units, long_name, **extra):
    return (dims, data, {"units": units, "long_name": long_name, **extra})


def _t(dims, data, long_name):
    return _v(dims, np.asarray(data, float), "1", scaled(long_name, T_SCALE))


def _l(dims, data, long_name):
    return _v(dims, data, "1", scaled(long_name, L_SCALE))


def _n(dims, data, name, long_name, **extra):
    return _v(dims, int32(data, name), "1", long_name, **extra)


def _removal_times(rec, exit_ids) -> np.ndarray:
    """Each exit's removal time, matched by droplet id (ids are never reused)."""
    when = dict(zip(rec.removal_id, rec.removal_time))
    return np.array([when.get(int(i), np.nan) for i in exit_ids], float)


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
    s = SAMPLE_TIME
    data = {
        "exit_time": _t("exit", et, "time the droplet centre crossed the exit line x = 0"),
        "droplet_id": _n("exit", np.asarray(r.exit_id, np.int64)[order], "droplet_id",
                         "identifier of the exiting droplet"),
        "droplet_radius": _l("exit", np.asarray(r.exit_radius, float)[order], "radius of the exiting droplet"),
        "removal_time": _t("exit", _removal_times(r, np.asarray(r.exit_id, np.int64)[order]),
                           "time the droplet was removed at the outlet's end (NaN: still present at the end)"),
        "steady": _v("exit", steady.astype(np.int8), "1", "exit after the initial transient (1) or during it (0)",
                     flag_values=np.array([0, 1], np.int8), flag_meanings="transient steady"),
        "g": _v(s, np.asarray(r.sample_g, float), "1", scaled("driving force per R^2, g", G_SCALE)),
        "A_excess": _v(s, np.asarray(r.sample_excess, float), "1",
                       scaled("area pumped in minus area out, r a0 t - A_out", A_SCALE)),
        "A_out": _v(s, np.asarray(r.sample_out, float), "1",
                    scaled("area that has left: removed droplets plus segments beyond x = 0", A_SCALE)),
        "phi_exit": _v(s, np.asarray(r.sample_phi, float), "1",
                       "area fraction of droplets within run.phi_depth d behind the exit"),
        "clog_time": _t("clog", r.clog_time, "time of the last exit before the clog"),
        "unclog_time": _t("clog", r.unclog_time, "time the clog was detected and its arch removed"),
        "clog_exits": _n("clog", np.asarray(r.clog_exits, np.int64), "clog_exits",
                         "droplets exited since the previous clog"),
        "arch_size": _n("clog", np.asarray([len(a) for a in r.arch_ids], np.int64), "arch_size",
                        "droplets in the arch"),
        "arch_droplet_id": _n(("clog", "arch_member"), arch, "arch_droplet_id",
                              "identifiers of the arch droplets (-1 = none)"),
        "snapshot_x": _l(("snapshot", "slot"), pad(r.snap_x, np.nan, float), "droplet centre, flow direction"),
        "snapshot_y": _l(("snapshot", "slot"), pad(r.snap_y, np.nan, float), "droplet centre, transverse"),
        "snapshot_radius": _l(("snapshot", "slot"), pad(r.snap_r, np.nan, float), "droplet radius"),
        "snapshot_droplet_id": _n(("snapshot", "slot"), pad(r.snap_id, -1, np.int64), "snapshot_droplet_id",
                                  "droplet identifier (-1 = empty)"),
        "n_steps": _n((), st[S_STEPS], "n_steps", "time steps taken"),
        "n_neighbour_rebuilds": _n((), st[S_REBUILDS], "n_neighbour_rebuilds", "neighbour-list rebuilds"),
        "n_step_redos": _n((), st[S_REDOS], "n_step_redos", "steps redone after a stage left the skin"),
        "n_error_estimates": _n((), st[S_ESTIMATES], "n_error_estimates",
                                "adaptive steps: double-length steps taken to estimate the error"),
        "n_rejected_pairs": _n((), st[S_REJECTS], "n_rejected_pairs", "adaptive steps: step pairs rejected"),
        "n_floored_pairs": _n((), st[S_FLOORED], "n_floored_pairs",
                              "adaptive steps: pairs accepted above error_tol at the shortest step"),
        "mean_solver_iterations": _v((), float(st[S_ITERS]) / solves if solves else 0.0, "1",
                                     "mean conjugate-gradient iterations per viscous solve (exact only)"),
        "final_time": _t((), e.time, "simulated time at the end of the run"),
        "n_droplets_left": _n((), e.n, "n_droplets_left", "droplets present at the end (hopper and outlet)"),
    }
    coords = {
        "exit": _n("exit", np.arange(et.size), "exit", "exit number in time order (0 = first exit)"),
        s: _t(s, r.sample_time, "sample time"),
        "snapshot_time": _t("snapshot", r.snap_time, "snapshot time"),
    }
    attrs = {
        **file_attrs(TITLE),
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
    return cf_dataset(xr.Dataset(data, coords=coords, attrs=attrs))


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


def csv_text(header, rows) -> str:
    """A CSV table as text (the csv module: fields with commas, quotes or newlines are quoted)."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def write_text_atomic(text: str, path: str | os.PathLike, what: str = "table") -> None:
    """A text file (a generated Markdown table) written like the NetCDF outputs: whole or not at all."""
    with atomic_file(path, what) as tmp, open(tmp, "w") as f:
        f.write(text)
