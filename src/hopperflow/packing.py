"""Settled starting packings: N droplets at rest on the closed exit.

``make_packing`` draws the radii (radii.py), rains the droplets in from the
back (placement.py), and lets them settle under a small fixed g with the
exit blocked until the largest speed is below ``packing.v_settle`` (or
``packing.max_time`` has passed).  The packing is then shifted back so no
droplet reaches past the exit line: when the exit opens nothing has left
yet, A_out(0) = 0 and g(0) = 0 as the paper starts.  (Shifting back never
increases a wall overlap: the funnel widens going back.)

A packing is stored as NetCDF and can be shared by many runs; it remembers
the parameters it depends on and refuses runs whose parameters differ.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .engine import Engine
from .hopper import Hopper
from .params import ConfigError, fixed_steps, load_params
from .placement import deposit
from .radii import initial_radii
from .runfile import run_config

# parameters a packing depends on; a run using it must agree on all of them
PACKING_KEYS = (
    "droplets.n", "droplets.radius_mean", "droplets.polydispersity",
    "hopper.exit_width", "hopper.angle_deg", "hopper.channel_width", "hopper.wall_force",
)
SETTLE_CHUNK = 200  # steps between speed checks while settling


def settle_params(p):
    """The parameters of the settling run: fixed packing g, exit blocked, no replacement."""
    # fixed steps, whatever the run's: a packing is shared by runs that differ only in their steps
    return fixed_steps(p).replace({
        "driving.mode": "fixed", "driving.g": p.packing.g, "hopper.exit_blocked": True,
        "run.replace": False, "run.clogs": float("inf"), "run.max_time": p.packing.max_time,
    })


def make_packing(p, on_chunk=None) -> dict:
    """Settle a packing for ``p``; ``on_chunk(engine)`` is called between chunks (progress, stop requests).

    The result says whether it settled (largest speed below packing.v_settle
    before packing.max_time).
    """
    rng = np.random.default_rng([p.run.seed, 0])
    hop = Hopper.from_params(p, blocked=True)
    rad = initial_radii(rng, p.droplets.n, p.droplets.radius_mean, p.droplets.polydispersity)
    pos = deposit(rng, rad, hop)
    ps = settle_params(p)
    eng = Engine(ps, pos, rad, np.arange(p.droplets.n), rng, blocked=True)
    max_steps = int(p.packing.max_time / p.integrator.dt)
    while eng.step < max_steps:
        eng.advance(min(SETTLE_CHUNK, max_steps - eng.step))
        if on_chunk is not None:
            on_chunk(eng)
        if eng.max_speed() < p.packing.v_settle:
            break
    n = eng.n
    pos = eng.pos[:n].copy()
    protrusion = float((pos[:, 0] + eng.rad[:n]).max())
    if protrusion > 0:
        pos[:, 0] -= protrusion
    return {
        "pos": pos, "rad": eng.rad[:n].copy(), "ids": eng.ids[:n].copy(),
        "settle_time": eng.time, "settle_speed": eng.max_speed(), "shift": max(protrusion, 0.0),
        "settled": eng.max_speed() < p.packing.v_settle,
    }


def packing_dataset(p, pk: dict) -> xr.Dataset:
    """The packing file: positions and radii (dimensionless: units "1", scale in long_name), int32 ids,
    CF global attributes, and the parameters it was made for (``packing_*``, read by load_packing)."""
    from .output import L_SCALE, cf_dataset, int32, scaled
    from .provenance import file_attrs, provenance

    def length(values, long_name):
        return ("droplet", values, {"units": "1", "long_name": scaled(long_name, L_SCALE)})

    ds = xr.Dataset(
        {
            "x": length(pk["pos"][:, 0], "droplet centre, flow direction (exit at x = 0)"),
            "y": length(pk["pos"][:, 1], "droplet centre, transverse"),
            "radius": length(pk["rad"], "droplet radius"),
            "droplet_id": ("droplet", int32(pk["ids"], "droplet_id"),
                           {"units": "1", "long_name": "droplet identifier"}),
        },
        attrs={
            **file_attrs("hopperflow settled packing"), "config": p.to_yaml(), "seed": p.run.seed,
            "settle_time": pk["settle_time"], "settle_max_speed": pk["settle_speed"],
            "settled": np.int8(pk["settled"]),
            "shift_back": pk["shift"], **provenance(),
            **{f"packing_{k}": v for k, v in _packing_key_values(p).items()},
        },
    )
    return cf_dataset(ds)


def _packing_key_values(p) -> dict:
    d = p.as_dict()
    return {k.replace(".", "_"): d[k.split(".")[0]][k.split(".")[1]] for k in PACKING_KEYS}


def load_packing(path, p) -> dict:
    """Read a packing and check it was made for these parameters."""
    try:
        ds = xr.load_dataset(path, engine="netcdf4")
    except FileNotFoundError:
        raise ConfigError(f"packing file {path} does not exist") from None
    made = load_params(run_config(ds))
    want, have = _packing_key_values(p), _packing_key_values(made)
    bad = [f"{k.replace('_', '.', 1)}: packing has {have[k]!r}, run wants {want[k]!r}"
           for k in want if want[k] != have[k]]
    if bad:
        raise ConfigError(f"packing {path} was made for other parameters:\n  " + "\n  ".join(bad))
    return {"pos": np.stack([ds.x.values, ds.y.values], 1), "rad": ds.radius.values,
            "ids": ds.droplet_id.values.astype(np.int64), "settled": bool(ds.attrs.get("settled", 1))}
