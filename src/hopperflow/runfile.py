"""Reading run files: the one place that knows their names, old and new.

Run files written before the CF metadata (see output.py) named the samples'
dimension and coordinate ``time``; they are now ``sample_time`` (a
variable named ``time`` is taken by CF checkers for a calendar time, which
the model's dimensionless time is not).  ``open_run`` gives either kind
with today's names, so every reader (summaries, experiments, cost, the
accuracy study) reads both.
"""

from __future__ import annotations

import xarray as xr
import yaml

SAMPLE_TIME = "sample_time"
# names in run files written before this version -> today's
LEGACY_NAMES = {"time": SAMPLE_TIME}


def current_names(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with the legacy names of a run file renamed (a current file is returned as it is)."""
    old = {k: v for k, v in LEGACY_NAMES.items() if (k in ds.variables or k in ds.dims) and v not in ds.variables}
    if not old:
        return ds
    out = ds.rename(old)
    out.set_close(ds.close)
    return out


def open_run(path, lazy: bool = False) -> xr.Dataset:
    """A run file as a Dataset with today's names, read into memory (the file closed again).

    ``lazy=True`` opens it instead (values read on use): close it, or use it
    in a ``with`` block.
    """
    if lazy:
        return current_names(xr.open_dataset(path, engine="netcdf4"))
    return current_names(xr.load_dataset(path, engine="netcdf4"))


def run_config(ds) -> dict:
    """The config a run (or packing) file was made with, as the mapping it was given (its ``config`` attribute)."""
    return yaml.safe_load(ds.attrs["config"])


def bench_cpu(tsv) -> float:
    """CPU seconds of one job from its Snakemake benchmark file (wall seconds if it has no CPU column): what a run
    cost, read by the cost model and the studies."""
    import csv

    with open(tsv) as f:
        row = next(csv.DictReader(f, delimiter="\t"))
    return float(row.get("cpu_time") or 0.0) or float(row["s"])
