"""Checks made before any work starts, so that a run is never lost at its end.

- ``output_path``: where a result will be written must be a file name in a
  folder that exists (or is created now) and is writable; the check writes
  and removes a probe file there, which also catches read-only and virtual
  file systems that permission bits do not describe.
- ``input_file``: a file given as input exists, is a file, and is the kind
  the command needs (a hopperflow packing, run, or summary: each carries a
  ``title`` attribute saying which).
- ``size_check``: the memory a run of N droplets needs against this
  machine's, and a warning when depositing and settling alone would take
  hours.

Each check raises ``ConfigError`` with one line naming the file or key.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import ConfigError

# the ``title`` attribute of each kind of file the package writes
TITLES = {
    "packing": "hopperflow settled packing",
    "run": "hopperflow simulation run",
    "summary": "hopperflow figure summary",
}
# memory per droplet (bytes): the kernel containers (state.py: about 2.3 kB with the implicit
# step's), neighbour-grid temporaries and the per-droplet records, rounded up
BYTES_PER_DROPLET = 4096
BYTES_PER_SNAPSHOT_SLOT = 32  # x, y, radius, id
MEMORY_FRACTION = 0.8  # of this machine's memory a run may plan to use
# cost model of the start, measured on the 2-core development machine:
DEPOSIT_SECONDS_PER_PAIR = 1e-8  # the rain is O(N^2), each arrival scans those present (6000 droplets: 0.24 s)
STEP_SECONDS_PER_DROPLET = 1e-7  # one lagged RK4 step per droplet (python -m hopperflow.bench: 50 us at N = 500)
WARN_SECONDS = 3600.0  # warn when the packing alone may take longer than this


def output_path(path, what: str = "output") -> Path:
    """The output file ``path``, checked writable (its folder created if missing)."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{what} {path} is a directory: give a file name (e.g. {path / 'run.nc'})")
    parent = path.parent
    for anc in (parent, *parent.parents):
        if anc.exists():
            if not anc.is_dir():
                raise ConfigError(f"{what} {path}: {anc} is a file, not a folder")
            break
    try:
        parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise ConfigError(f"{what} {path}: cannot write in {parent} ({reason})") from None
    return path


def existing_file(path, what: str) -> Path:
    """``path`` if it is an existing file."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{what} file {path} does not exist")
    if not path.is_file():
        raise ConfigError(f"{what} file {path} is not a file")
    return path


def input_file(path, kind: str, what: str | None = None) -> Path:
    """``path`` if it exists and is a hopperflow file of this ``kind`` (see TITLES)."""
    what = what or kind
    path = existing_file(path, what)
    title = netcdf_title(path)
    if title is None:
        raise ConfigError(f"{what} file {path} is not a NetCDF file (expected a {TITLES[kind]} .nc file)")
    if title != TITLES[kind]:
        found = next((k for k, t in TITLES.items() if t == title), None)
        desc = f"a {found} file" if found else f"not a hopperflow file (title {title!r})"
        raise ConfigError(f"{what} file {path} is {desc}, not a {kind} file")
    return path


def netcdf_title(path: Path) -> str | None:
    """The ``title`` attribute of a NetCDF file ('' if it has none), or None if it is not NetCDF."""
    import netCDF4

    try:
        with netCDF4.Dataset(path) as ds:
            return str(getattr(ds, "title", ""))
    except OSError:
        return None


def machine_memory() -> int:
    """Bytes of physical memory here."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def size_check(p, memory: int | None = None) -> list[str]:
    """Refuse a run this machine cannot hold; return warnings for one that would take hours to start."""
    n = p.droplets.n
    snaps = len(p.run.snapshot_times) + p.run.transient_snapshots
    need = n * BYTES_PER_DROPLET + snaps * n * BYTES_PER_SNAPSHOT_SLOT
    have = machine_memory() if memory is None else memory
    if need > MEMORY_FRACTION * have:
        raise ConfigError(f"droplets.n = {n}: needs about {need / 2**30:.3g} GiB, more than this machine can hold "
                          f"({have / 2**30:.3g} GiB); use fewer droplets or a larger machine")
    steps = p.packing.max_time / p.integrator.dt
    start = DEPOSIT_SECONDS_PER_PAIR * n * n / 2 + STEP_SECONDS_PER_DROPLET * n * steps
    if start > WARN_SECONDS:
        return [f"droplets.n = {n}: depositing and settling the packing may take up to about "
                f"{start / 3600:.2g} hours here (packing.max_time {p.packing.max_time:g}) before the run starts"]
    return []
