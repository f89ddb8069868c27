"""Shared helpers: engines in free space, small hoppers, settled and jammed packings, kernel calls on an
engine's neighbour list, the bounded runs of the parameter-extreme and dt-limit tests."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hopperflow.driving import cap_area
from hopperflow.engine import Engine
from hopperflow.forces import contact_and_driving_forces, contact_pairs
from hopperflow.neighbours import build_neighbours
from hopperflow.params import load_params
from hopperflow.run import make_run
from hopperflow.state import C_SKIN, M_WALL

# A hopper so wide that droplets placed at FREE_X are hundreds of radii from any wall
FREE = {"hopper": {"channel_width": 400.0}, "driving": {"mode": "fixed", "g": 0.0}}
FREE_X = -1000.0


def stacked_config(*configfiles: str) -> dict:
    """Shipped configs as the workflow reads them, stacked over the default config in order: merged mapping by
    mapping (Snakemake's update), numbers as written, null scenes and sections dropped."""
    import yaml

    from hopperflow.workflow_config import drop_nulls, numbers_as_written

    def update(a, b):
        for k, v in b.items():
            a[k] = update(a.get(k) or {}, v) if isinstance(v, dict) and isinstance(a.get(k), dict) else v
        return a

    cfg = yaml.safe_load(open("config/config.yaml"))
    for f in configfiles:
        cfg = update(cfg, yaml.safe_load(open(f)))
    return drop_nulls(numbers_as_written(cfg))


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


# the compliance scene of the run tests on the 60-droplet packing
COMPLIANCE = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-2, "stiffness": 1e-3},
              "run": {"exits": 40, "transient_exits": 10, "sample_dt": 10.0}}

# a low-rate compliance run on the 60-droplet packing: long stretches with no exit
SLOW = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-3, "stiffness": 1e-4},
        "run": {"exits": 15, "transient_exits": 5, "sample_dt": 10.0, "max_time": 4.0e4}}


def _build(e):
    nb = e.nb
    m, nw = build_neighbours(e.pos, e.rad, e.n, e.ctrl[C_SKIN], e.geom, nb.start, nb.idx, nb.inv, nb.ref, nb.wall)
    assert m >= 0
    return m, nw


def _contacts(e, g=0.0, nw=None, lag=False, v_prev=None):
    """Forces and contacts with the engine's current neighbour list: (m, width)."""
    nb, b = e.nb, e.work
    nw = nb.meta[M_WALL] if nw is None else nw
    v_prev = e.vel if v_prev is None else v_prev
    return contact_and_driving_forces(e.pos, e.rad, e.n, g, nb.start, nb.idx, nb.inv, nb.wall, nw,
                                      e.geom, b.F, b.nc, b.ell, lag, v_prev, b.S)


def _forces(e, g=0.0):
    """Forces and contacts of an engine's droplets with a fresh neighbour list: (m, width)."""
    _, nw = _build(e)
    return _contacts(e, g, nw)


def _pairs(e):
    return set(contact_pairs(e.n, e.work.nc, e.work.ell))


def _jammed():
    from hopperflow.packing import make_packing

    p = params({"droplets": {"n": 200}, "hopper": {"channel_width": 10.0, "exit_blocked": True},
                "driving": {"mode": "fixed", "g": 0.01}, "packing": {"max_time": 2000.0}})
    pk = make_packing(p)
    return p, pk


@pytest.fixture(scope="session")
def jammed():
    """A 200-droplet packing settled on the closed exit, shared by the viscous and integrate tests: (p, packing)."""
    return _jammed()


# the bounded runs of the parameter-extreme and dt-limit tests
BASE = {
    "droplets": {"n": 30},
    "hopper": {"exit_width": 1.4, "channel_width": 5.0},
    "integrator": {"viscous": "lagged"},
    "packing": {"max_time": 300.0},
    "run": {"max_time": 300.0, "exits": 1000, "transient_exits": 0, "sample_dt": 10.0},
}
MAX_OVERLAP = 0.5  # of R_i + R_j: no centre inside another droplet, even under the strongest driving here
STOPS = {"exits", "clogs", "max_time", "empty", "clogged", "stalled"}


def _sane(run):
    """Sane output: finite g, A_excess and A_out; A_out equal to the removed area plus the straddling
    segments; no pair overlapping by more than MAX_OVERLAP of their radii sum; a documented stop reason."""
    e, r = run.e, run.rec
    assert run.stop_reason in STOPS
    for name in ("sample_g", "sample_excess", "sample_out"):
        assert np.isfinite(getattr(r, name)).all(), name
    # A_out bookkeeping at the end: removed areas + segments
    _g, _a_exc, a_out = e.driving()
    segs = math.fsum(cap_area(x, R) for x, R in zip(e.pos[: e.n, 0], e.rad[: e.n]))
    removed = e.a_removed[0] + e.a_removed[1]
    if not e.hopper.blocked:
        assert a_out == pytest.approx(removed + segs, rel=1e-12, abs=1e-12)
    n = e.n
    if n > 1:
        d = np.hypot(*(e.pos[:n, None, :] - e.pos[None, :n, :]).transpose(2, 0, 1))
        s = e.rad[:n, None] + e.rad[None, :n]
        iu = np.triu_indices(n, 1)
        assert ((s - d)[iu] / s[iu]).max() < MAX_OVERLAP
    assert np.isfinite(e.pos[:n]).all()
    return run


def _run(**dotted):
    """A run of the BASE scene with dotted overrides, executed and checked by ``_sane``."""
    return _sane(make_run(params(BASE, **dotted)).execute())


ROOT = Path(__file__).resolve().parents[1]


def copy_workflow(dest: Path) -> Path:
    """A copy of the workflow (Snakefile, workflow/, profiles/, config/, examples/) to run in isolation."""
    for name in ("Snakefile", "workflow", "profiles", "config", "examples"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / name)
    return dest


def snakemake(cwd, *args, check=True):
    """``python -m snakemake ARGS`` in ``cwd``; AssertionError with the output's end if it fails and ``check``."""
    cmd = [sys.executable, "-m", "snakemake", *args]
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=900)
    if check and out.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{out.stdout[-4000:]}\n{out.stderr[-4000:]}")
    return out


def hold_outputs(d: Path, *args) -> dict[str, list[int]]:
    """Stand-ins for every output a config's ``snakemake ARGS`` would make, in the workflow copy ``d``: each
    file created empty, then ``snakemake --touch`` (up to date, as if run); their (size, mtime) by path."""
    out = snakemake(d, "--summary", "--cores", "1", *args)
    files = [ln.split("\t")[0] for ln in out.stdout.splitlines()[1:] if ln.strip()]
    for f in files:
        (d / f).parent.mkdir(parents=True, exist_ok=True)
        (d / f).touch()
    snakemake(d, "--touch", "--cores", "1", *args)
    return {f: [(d / f).stat().st_size, (d / f).stat().st_mtime_ns] for f in files}


@pytest.fixture(scope="session")
def smoke_dir(tmp_path_factory):
    """A copy of the workflow after a complete smoke run (shared by the workflow and claims tests), made in a
    copy that already held the default config's outputs (stand-ins, listed in held_default.json)."""
    d = copy_workflow(tmp_path_factory.mktemp("wf"))
    (d / "held_default.json").write_text(json.dumps(hold_outputs(d)))
    snakemake(d, "--cores", "2", "--configfile", "config/smoke.yaml")
    return d


def assert_same_data(a, b):
    """Two NetCDF files (or datasets) with bit-identical data variables and coordinates."""
    a = xr.load_dataset(a) if not isinstance(a, xr.Dataset) else a
    b = xr.load_dataset(b) if not isinstance(b, xr.Dataset) else b
    assert set(a.data_vars) == set(b.data_vars)
    for k in list(a.data_vars) + list(a.coords):
        assert np.array_equal(a[k].values, b[k].values, equal_nan=True), k
