"""Checkpoints: the whole state of a run, written atomically beside its output.

A checkpoint holds the engine state (positions, radii, ids, velocities,
step, outflow sums, neighbour-list reference positions, counters, RNG
state), the run's records and rules, the fast-forward control, and the
digest of the parameters and packing it belongs to.  Resuming from it
retraces the uninterrupted run bit for bit.

A write that fails (a full disk) leaves the previous checkpoint as it was.
A checkpoint that cannot be read back (truncated, corrupt, from another
format) is renamed aside with a warning, never overwritten or deleted, and
the run starts afresh.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path

from .output import atomic_file

FORMAT = 4  # 2: the fast-forward control saved as its own state; 3: the hopper speed and removal times;
# 4: the adaptive steps' counters and controller state
# the run's rule state (run.py) that a resumed run needs
RULE_FIELDS = ("transient_end", "transient_end_exit", "last_event", "exits_since_clog", "steady_exits",
               "stop_reason", "wall_seconds", "snap_steps")
BLOB_FIELDS = ("format", "key", "engine", "records", "rules", "fastforward")


def checkpoint_path(output: str | os.PathLike) -> Path:
    output = Path(output)
    return output.with_name(output.name + ".ckpt")


def save(run, path: Path, key: str) -> None:
    blob = {
        "format": FORMAT, "key": key, "engine": run.e.state(), "records": run.rec.__dict__,
        "rules": {k: getattr(run, k) for k in RULE_FIELDS},
        "fastforward": run.ff.state(),
    }
    with atomic_file(path, "checkpoint") as tmp, open(tmp, "wb") as f:
        pickle.dump(blob, f, protocol=pickle.HIGHEST_PROTOCOL)
        f.flush()
        os.fsync(f.fileno())


def set_aside(path: Path) -> Path:
    """Rename an unreadable checkpoint to a free ``<name>.corrupt[-k]`` beside it; returns the new name."""
    k = 0
    while True:
        dest = path.with_name(path.name + (".corrupt" if k == 0 else f".corrupt-{k}"))
        if not dest.exists():
            os.replace(path, dest)
            return dest
        k += 1


def load(path: Path, key: str, warn=None):
    """The saved blob, or None if there is none, it belongs to another run, or it is unreadable.

    ``warn(message)`` is told when an unreadable checkpoint is set aside.
    """
    if not path.exists():
        return None
    try:
        with open(path, "rb") as f:
            blob = pickle.load(f)
        if not isinstance(blob, dict) or not all(k in blob for k in BLOB_FIELDS[:2]):
            raise ValueError("not a hopperflow checkpoint")
    except Exception as exc:  # noqa: BLE001 -- any unreadable file is set aside, whatever broke it
        dest = set_aside(path)
        if warn:
            warn(f"checkpoint {path} cannot be read ({type(exc).__name__}: {exc}); moved to {dest.name}, "
                 "starting the run afresh")
        return None
    if blob.get("format") != FORMAT or blob.get("key") != key:
        return None
    if not all(k in blob for k in BLOB_FIELDS):
        dest = set_aside(path)
        if warn:
            warn(f"checkpoint {path} is incomplete; moved to {dest.name}, starting the run afresh")
        return None
    return blob


def restore(run, blob) -> None:
    run.e.restore(blob["engine"])
    for k, v in blob["records"].items():
        setattr(run.rec, k, v)
    for k, v in blob["rules"].items():
        setattr(run, k, v)
    run.ff.restore(blob["fastforward"])
