"""Cut finished runs to smaller stop rules: what would the figures and the ledger say with fewer exits?

    python -m hopperflow.studies.cut SOURCE DEST --exits 300 --clogs 20 [--fixed-exits 300]

SOURCE is a workflow results folder (``results_dir``); DEST gets copies of
its point and packing configs and packings, and every run file under
``runs/`` cut to the smaller stop rules: a compliance run ends at its
``--exits``-th steady exit, a fixed-g run at its ``--fixed-exits``-th
steady exit or at the end of its ``--clogs``-th clog, whichever comes first
(the engine's own rules, run.Run._check_stop).  Nothing in a run depends on
its stop counts, so a cut run is the prefix of the run those rules would
have made from the same seed: the same exits, samples, clogs and snapshots,
ending at the first sample (or snapshot) at or after the exit or unclog
that stops it, where the run checks its stop rules; a run whose checks
fall between its samples is refused (tests/test_cut.py compares the two).  Runs that never reached the smaller
counts are copied whole.  The single-run illustrations (``simpic_``,
``intervala_`` files) are copied whole: their scenes size their own runs.

Each cut file records what was done (``cut`` attribute, a ``history`` line)
and its ``config`` attribute carries the smaller stop rules; removal times
after the cut become NaN (still present); its step counters, droplets left,
fast-forward counts and ``wall_seconds`` remain the whole run's (WHOLE_RUN,
named in the ``cut`` attribute).  Summaries and the
claims ledger are then rebuilt from DEST by Snakemake, which must not rerun
the runs for their changed code or parameters (docs/performance.md):

    snakemake --cores all --rerun-triggers mtime --configfile ... --config results_dir=DEST -- claims
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from ..output import write_atomic
from ..params import load_params
from ..provenance import history
from ..run import CHUNK_STEPS_MAX, sample_steps
from ..runfile import run_config

ILLUSTRATIONS = ("simpic_", "intervala_")
ENCODING_KEYS = ("chunksizes", "contiguous", "original_shape", "preferred_chunks")  # of the source's layout
# what a cut leaves as the whole run had it: its counters, the droplets at its end and its own cost
WHOLE_RUN = ("n_steps", "n_neighbour_rebuilds", "n_step_redos", "n_error_estimates", "n_rejected_pairs",
             "n_floored_pairs", "mean_solver_iterations", "n_droplets_left", "the fastforward_* attributes",
             "wall_seconds")


def stop_time(ds: xr.Dataset, exits: int, clogs: int | None = None) -> tuple[float, str] | None:
    """(time, reason) where a run with these stop counts would have stopped, or None if it never got there."""
    steady = ds.exit_time.values[ds.steady.values.astype(bool)]
    ends = []
    if len(steady) >= exits:
        ends.append((float(steady[exits - 1]), "exits"))
    if clogs is not None and ds.sizes.get("clog", 0) >= clogs:
        ends.append((float(ds.unclog_time.values[clogs - 1]), "clogs"))
    if not ends:
        return None
    t, reason = min(ends)
    # the run checks its stop rules at its grid's boundaries (run.Run._next_boundary): samples and snapshots
    # where a chunk is a sample interval (check_grid), so it ends at the first of them at or after the event
    grid = np.concatenate([ds.sample_time.values, ds.snapshot_time.values if "snapshot_time" in ds else []])
    later = np.sort(grid[grid >= t])
    if not len(later) or later[0] >= float(ds.final_time):
        return None
    return float(later[0]), reason


def check_grid(ds: xr.Dataset, where: str) -> None:
    """Refuse a run whose stop checks fall between its samples (a chunk shorter than its sample interval):
    its cut could not be placed where the shorter run would have stopped."""
    every = sample_steps(load_params(run_config(ds)))
    if every > CHUNK_STEPS_MAX:
        raise SystemExit(f"{where}: run.sample_dt / integrator.dt = {every} steps is above the {CHUNK_STEPS_MAX} "
                         "steps between the run's stop checks, which are then not all stored: it cannot be cut")


def cut_run(ds: xr.Dataset, exits: int, clogs: int | None = None) -> xr.Dataset | None:
    """The run cut at its stop time (stop_time), or None if these counts stop it no earlier than it ended."""
    end = stop_time(ds, exits, clogs)
    if end is None:
        return None
    t, reason = end
    out = ds.isel(exit=np.flatnonzero(ds.exit_time.values <= t),
                  sample_time=np.flatnonzero(ds.sample_time.values <= t),
                  clog=np.flatnonzero(ds.unclog_time.values <= t))
    if ds.sizes.get("snapshot", 0):
        out = out.isel(snapshot=np.flatnonzero(ds.snapshot_time.values <= t))
    out["final_time"] = xr.DataArray(t, attrs=ds.final_time.attrs)
    out["removal_time"] = out.removal_time.where(out.removal_time <= t)  # NaN: still present at the cut
    cfg = run_config(ds)
    before = {"exits": cfg["run"]["exits"], "clogs": cfg["run"].get("clogs")}
    cfg["run"]["exits"] = exits
    if clogs is not None:
        cfg["run"]["clogs"] = clogs
    out.attrs = dict(ds.attrs)
    out.attrs["config"] = yaml.safe_dump(cfg, sort_keys=True)
    out.attrs["stop_reason"] = reason
    out.attrs["cut"] = (f"cut at t = {t:.17g} ({reason}) to run.exits = {exits}"
                        + (f", run.clogs = {clogs}" if clogs is not None else "")
                        + f" from run.exits = {before['exits']}"
                        + (f", run.clogs = {before['clogs']}" if clogs is not None else "")
                        + f"; {', '.join(WHOLE_RUN)} are the whole run's")
    out.attrs["history"] = f"{ds.attrs.get('history', '')}\n{history()}".strip()
    for v in out.variables.values():
        for key in ENCODING_KEYS:
            v.encoding.pop(key, None)
    return out


def cut_folder(source: Path, dest: Path, exits: int, fixed_exits: int, clogs: int) -> dict[str, int]:
    """Copy SOURCE's configs and packings to DEST, then its runs cut; returns counts of cut and whole runs."""
    runs = sorted((source / "runs").glob("*/*.nc"))
    if not runs:
        raise SystemExit(f"{source / 'runs'}: no run files (*/*.nc) to cut")
    if (dest / "runs").exists():
        raise SystemExit(f"{dest / 'runs'} exists: give an empty or new DEST")
    for path in runs:  # every run to cut checked before any is written
        if path.name.startswith(ILLUSTRATIONS):
            continue
        with xr.open_dataset(path) as ds:
            check_grid(ds, str(path))
    # copies keep their times (copy2), so the cut runs are newer than their configs and packings
    for sub in ("configs", "packings"):
        if (source / sub).is_dir():
            shutil.copytree(source / sub, dest / sub, dirs_exist_ok=True)
    counts = {"cut": 0, "whole": 0}
    for path in runs:
        out = dest / path.relative_to(source)
        out.parent.mkdir(parents=True, exist_ok=True)
        cut = None
        if not path.name.startswith(ILLUSTRATIONS):  # an illustration is copied unread
            with xr.open_dataset(path) as ds:
                ds.load()
                cut = cut_run(ds, fixed_exits, clogs) if path.parent.name == "fixed" else cut_run(ds, exits)
        if cut is None:
            shutil.copy2(path, out)
        else:
            write_atomic(cut, out)
        counts["whole" if cut is None else "cut"] += 1
    return counts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.studies.cut", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source", type=Path)
    ap.add_argument("dest", type=Path)
    ap.add_argument("--exits", type=int, required=True, help="steady exits of a compliance run")
    ap.add_argument("--fixed-exits", type=int, help="steady exits of a fixed-g run (default: --exits)")
    ap.add_argument("--clogs", type=int, required=True, help="clogs of a fixed-g run")
    a = ap.parse_args(argv)
    for name in ("exits", "fixed_exits", "clogs"):
        v = getattr(a, name)
        if v is not None and v < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1 (got {v})")
    counts = cut_folder(a.source, a.dest, a.exits, a.fixed_exits or a.exits, a.clogs)
    print(f"{counts['cut']} runs cut, {counts['whole']} copied whole, into {a.dest}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
