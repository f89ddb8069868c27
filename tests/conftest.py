"""Shared helpers: engines in free space, small hoppers, settled packings."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hopperflow.params import load_params
from hopperflow.engine import Engine

# A hopper so wide that droplets placed at FREE_X are hundreds of radii from any wall
FREE = {"hopper": {"channel_width": 400.0}, "driving": {"mode": "fixed", "g": 0.0}}
FREE_X = -1000.0


def params(base: dict | None = None, **dotted):
    """load_params from a nested dict plus dotted overrides written as a__b=value."""
    over = {k.replace("__", "."): v for k, v in dotted.items()}
    return load_params(base or {}, over)


def free_engine(pos, rad, **dotted):
    """An Engine whose droplets feel no wall: positions are offsets from (FREE_X, 0)."""
    p = params(FREE, **dotted)
    pos = np.asarray(pos, float) + np.array([FREE_X, 0.0])
    rad = np.asarray(rad, float)
    return Engine(p, pos, rad, np.arange(len(rad)), np.random.default_rng(0))


def random_dense(rng, n, phi=0.95, r_mean=1.0, poly=0.1):
    """n overlapping disks at area fraction phi in a square (free space)."""
    rad = np.clip(rng.normal(r_mean, poly * r_mean, n), 0.7 * r_mean, 1.3 * r_mean)
    side = np.sqrt(np.pi * (rad**2).sum() / phi)
    pos = rng.uniform(-side / 2, side / 2, (n, 2))
    return pos, rad


SMALL = {
    "droplets": {"n": 60},
    "hopper": {"exit_width": 1.4, "channel_width": 6.0},
    "integrator": {"viscous": "lagged"},
    "packing": {"max_time": 3000.0},
}


@pytest.fixture(scope="session")
def small_packing(tmp_path_factory):
    """A settled 60-droplet packing shared by the run tests (file path)."""
    from hopperflow.output import write_atomic
    from hopperflow.packing import make_packing, packing_dataset

    p = load_params(SMALL)
    path = tmp_path_factory.mktemp("packing") / "packing.nc"
    write_atomic(packing_dataset(p, make_packing(p)), path)
    return path


ROOT = Path(__file__).resolve().parents[1]


def copy_workflow(dest: Path) -> Path:
    """A copy of the workflow (Snakefile, workflow/, config/, examples/) to run in isolation."""
    for name in ("Snakefile", "workflow", "config", "examples"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / name)
    return dest


def assert_same_data(a, b):
    """Two NetCDF files (or datasets) with bit-identical data variables and coordinates."""
    a = xr.load_dataset(a) if not isinstance(a, xr.Dataset) else a
    b = xr.load_dataset(b) if not isinstance(b, xr.Dataset) else b
    assert set(a.data_vars) == set(b.data_vars)
    for k in list(a.data_vars) + list(a.coords):
        assert np.array_equal(a[k].values, b[k].values, equal_nan=True), k
