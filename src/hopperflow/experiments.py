"""Exit-time data from anywhere: our runs, CSV files of exit times, particle tracks.

An *experiment* is one sequence of exit times plus metadata.  Accepted inputs:

- a hopperflow run (``.nc``): its steady-state exits; metadata from the
  file (rate, stiffness, exit width, phi_exit averaged over the steady state);
- a CSV of exit times (``.csv`` with a column ``exit_time``, in seconds),
  with an optional sidecar ``<name>.yaml`` holding ``id``, ``phi``,
  ``source`` and ``time_units`` (must be ``s`` if given);
- particle trajectories in trackpy's table layout (``.csv`` with columns
  ``frame, particle, x, y``), with a sidecar that has ``frame_rate``
  (frames per second) and ``exit_line: {axis: x or y, position: P,
  direction: +1 or -1}``.  A particle's exit time is when it first crosses
  the line in that direction, interpolated linearly between frames.

Bad input gets a ``DataError`` naming the file and the problem.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from . import yamlio
from .errors import ConfigError, DataError

TIME_UNITS = ("s", "second", "seconds")
TRACK_COLUMNS = ("frame", "particle", "x", "y")


@dataclass
class Experiment:
    id: str
    exit_times: np.ndarray  # seconds (or simulation time units for our runs)
    phi: float = math.nan
    source: str = "experiment"
    time_units: str = "s"
    meta: dict = field(default_factory=dict)
    flowing: np.ndarray | None = None  # a run's exit intervals where some are not flowing (fixed g, clogs)
    run_flux: float | None = None  # a run's own flux (observables: steady, or while flowing at fixed g)

    @property
    def intervals(self) -> np.ndarray:
        """The exit intervals to analyse: a run's own (observables.exit_intervals), else between the exits."""
        return self.flowing if self.flowing is not None else np.diff(self.exit_times)

    @property
    def flux(self) -> float:
        """Exits per unit time: a run's own flux, else (n - 1)/(t_last - t_first) of the exits."""
        if self.run_flux is not None:
            return self.run_flux
        t = self.exit_times
        return (t.size - 1) / (t[-1] - t[0]) if t.size > 1 and t[-1] > t[0] else math.nan


def _check_times(path, t: np.ndarray) -> np.ndarray:
    if t.size == 0:
        raise DataError(f"{path}: no exit times")
    if not np.isfinite(t).all():
        bad = int(np.flatnonzero(~np.isfinite(t))[0])
        raise DataError(f"{path}: exit time {bad + 1} is not a finite number ({t[bad]})")
    if t.size < 2:
        raise DataError(f"{path}: fewer than 2 exits ({t.size}): no interval to analyse")
    d = np.diff(t)
    if (d < 0).any():
        k = int(np.flatnonzero(d < 0)[0])
        raise DataError(f"{path}: exit times are not in increasing order (row {k + 2}: {t[k + 1]} after {t[k]})")
    return t


def _sidecar(path: Path) -> dict:
    side = path.with_suffix(".yaml")
    if not side.exists():
        return {}
    try:
        meta = yamlio.loads(side.read_text(), f"{side} (sidecar of {path.name})") or {}
    except ConfigError as exc:
        raise DataError(str(exc)) from None
    if not isinstance(meta, dict):
        raise DataError(f"{side} (sidecar of {path.name}): must be a mapping of keys (id, phi, ...)")
    units = meta.get("time_units")
    if units is not None and str(units).lower() not in TIME_UNITS:
        raise DataError(f"{side} (sidecar of {path.name}): time_units = {units!r}: exit times must be in seconds "
                        f"(time_units: s)")
    return meta


def _read_table(path: Path) -> tuple[list[str], list[list[str]]]:
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    except FileNotFoundError:
        raise DataError(f"{path}: file does not exist") from None
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a text CSV file") from None
    if not rows:
        raise DataError(f"{path}: empty file")
    return [h.strip() for h in rows[0]], rows[1:]


def _column(path, header, rows, name) -> np.ndarray:
    if name not in header:
        raise DataError(f"{path}: missing column {name!r} (columns: {', '.join(header)})")
    k = header.index(name)
    out = np.empty(len(rows))
    for i, r in enumerate(rows):
        try:
            out[i] = float(r[k])
        except (ValueError, IndexError):
            cell = r[k] if k < len(r) else ""
            raise DataError(f"{path}: row {i + 2}, column {name!r}: {cell!r} is not a number") from None
    return out


def exit_times_from_tracks(path, header, rows, meta) -> np.ndarray:
    """Exit times from trackpy-style trajectories and the sidecar's exit line."""
    for key in ("frame_rate", "exit_line"):
        if key not in meta:
            raise DataError(f"{path}: trajectories need {key!r} in the sidecar {Path(path).with_suffix('.yaml').name}")
    line = meta["exit_line"]
    axis, pos, sign = line.get("axis", "x"), float(line["position"]), float(line.get("direction", 1))
    if axis not in ("x", "y") or sign not in (1.0, -1.0):
        raise DataError(f"{path}: exit_line needs axis x or y and direction +1 or -1 (got {line})")
    rate = float(meta["frame_rate"])
    if not rate > 0:
        raise DataError(f"{path}: frame_rate = {meta['frame_rate']!r} must be > 0 (frames per second)")
    frame = _column(path, header, rows, "frame")
    part = _column(path, header, rows, "particle")
    coord = _column(path, header, rows, axis)
    if not (np.isfinite(frame).all() and np.isfinite(coord).all()):
        raise DataError(f"{path}: non-finite frame or {axis} values")
    order = np.lexsort((frame, part))
    frame, part, s = frame[order], part[order], sign * (coord[order] - pos)
    same = part[1:] == part[:-1]
    cross = same & (s[:-1] < 0) & (s[1:] >= 0)
    first = {}
    for k in np.flatnonzero(cross):
        p = part[k]
        if p in first:
            continue
        f = frame[k] + (frame[k + 1] - frame[k]) * (-s[k]) / (s[k + 1] - s[k])
        first[p] = f / rate
    return np.sort(np.fromiter(first.values(), float, len(first)))


def load_experiment(path) -> Experiment:
    """One experiment from a run file, an exit-time CSV or a trajectory CSV."""
    path = Path(path)
    if not path.exists():
        raise DataError(f"{path}: file does not exist")
    if path.suffix == ".nc":
        return _from_run(path)
    if path.suffix != ".csv":
        raise DataError(f"{path}: unknown kind of file (expected .nc run, or .csv of exit times or trajectories)")
    meta = _sidecar(path)
    header, rows = _read_table(path)
    if not rows:
        raise DataError(f"{path}: header only, no data rows")
    if all(c in header for c in TRACK_COLUMNS):
        t = exit_times_from_tracks(path, header, rows, meta)
        kind = "trajectories"
    else:
        t = _column(path, header, rows, "exit_time")
        kind = "exit times"
    t = _check_times(path, t)
    return Experiment(id=str(meta.get("id", path.stem)), exit_times=t, phi=float(meta.get("phi", math.nan)),
                      source=str(meta.get("source", "experiment")), time_units="s",
                      meta={k: v for k, v in meta.items() if k not in ("id", "phi", "source")} | {"input": kind})


def _from_run(path: Path) -> Experiment:
    from .analysis.observables import (
        compliance_flux,
        exit_intervals,
        fixed_flux,
        is_fixed,
        steady_exit_times,
        steady_phi,
    )
    from .params import load_params
    from .runfile import open_run, run_config

    try:
        ds = open_run(path)
        p = load_params(run_config(ds))
    except (OSError, KeyError, ValueError) as exc:
        raise DataError(f"{path}: not a hopperflow run file ({exc})") from None
    t = _check_times(path, steady_exit_times(ds))
    phi = steady_phi(ds)
    pid = f"w{p.hopper.exit_width:g} r{p.driving.rate:g} s{p.driving.stiffness:g} seed{p.run.seed}"
    return Experiment(id=pid, exit_times=t, phi=phi, source="simulation", time_units="simulation time",
                      flowing=exit_intervals(ds), run_flux=fixed_flux(ds) if is_fixed(ds) else compliance_flux(ds),
                      meta={"rate": p.driving.rate, "stiffness": p.driving.stiffness,
                            "exit_width": p.hopper.exit_width, "seed": p.run.seed, "input": "run"})


def load_directory(directory) -> list[Experiment]:
    """Every experiment in a directory: each .csv (with its sidecar) and each .nc run."""
    d = Path(directory)
    if not d.is_dir():
        raise DataError(f"{d}: not a directory")
    files = sorted(list(d.glob("*.csv")) + list(d.glob("*.nc")))
    if not files:
        raise DataError(f"{d}: no .csv or .nc files")
    return [load_experiment(f) for f in files]


def export_exit_times(run_path, out_csv, experiment_id: str | None = None) -> Path:
    """Write a run's steady exit times as an exit-time CSV with its sidecar (labelled simulation)."""
    ex = _from_run(Path(run_path))
    out = Path(out_csv)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        f.write("# made by hopperflow from a simulation run; times in simulation units, labelled seconds\n")
        w = csv.writer(f)
        w.writerow(["exit_time"])
        w.writerows([[f"{t:.6f}"] for t in ex.exit_times])
    meta = {"id": experiment_id or ex.id, "phi": None if math.isnan(ex.phi) else round(ex.phi, 4),
            "source": "simulation", "time_units": "s", "made_from": Path(run_path).name, **ex.meta}
    meta.pop("input", None)
    out.with_suffix(".yaml").write_text(yaml.safe_dump(meta, sort_keys=False))
    return out


def export_tracks(run_path, out_csv, experiment_id: str | None = None) -> Path:
    """Write a run's snapshots as trackpy-style trajectories (frame, particle, x, y) with a sidecar.

    Frames are the snapshots, one every ``run.transient_snapshot_dt``; the
    exit line is x = 0 crossed in +x.
    """
    from .runfile import open_run

    ds = open_run(run_path)
    if ds.sizes["snapshot"] < 2:
        raise DataError(f"{run_path}: needs snapshots (run.transient_snapshots) to make trajectories")
    st = ds.snapshot_time.values
    dt = float(np.median(np.diff(st)))
    out = Path(out_csv)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        f.write("# made by hopperflow from simulation snapshots; positions in simulation length units\n")
        w = csv.writer(f)
        w.writerow(["frame", "particle", "x", "y"])
        for k in range(st.size):
            ids = ds.snapshot_droplet_id.values[k]
            keep = ids >= 0
            for i, x, y in zip(ids[keep], ds.snapshot_x.values[k][keep], ds.snapshot_y.values[k][keep]):
                w.writerow([k, int(i), f"{x:.4f}", f"{y:.4f}"])
    meta = {"id": experiment_id or out.stem, "source": "simulation", "frame_rate": 1.0 / dt,
            "exit_line": {"axis": "x", "position": 0.0, "direction": 1}, "first_frame_time": float(st[0]),
            "made_from": Path(run_path).name}
    out.with_suffix(".yaml").write_text(yaml.safe_dump(meta, sort_keys=False))
    return out
