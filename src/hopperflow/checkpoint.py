"""Checkpoints: the whole state of a run, written atomically beside its output.

A checkpoint holds the engine state (positions, radii, ids, velocities,
step, outflow sums, neighbour-list reference positions, counters, RNG
state) and the run's records and rules, and the digest of the parameters
and packing it belongs to.  Resuming from it retraces the uninterrupted run
bit for bit.
"""

from __future__ import annotations

import os
import pickle
import tempfile
from pathlib import Path

FORMAT = 2  # 2: the fast-forward control saved as its own state


# the run's rule state (run.py) that a resumed run needs
RULE_FIELDS = ("transient_end", "transient_end_exit", "last_event", "exits_since_clog", "steady_exits",
               "stop_reason", "wall_seconds", "snap_steps")


def checkpoint_path(output: str | os.PathLike) -> Path:
    output = Path(output)
    return output.with_name(output.name + ".ckpt")


def save(run, path: Path, key: str) -> None:
    blob = {
        "format": FORMAT, "key": key, "engine": run.e.state(), "records": run.rec.__dict__,
        "rules": {k: getattr(run, k) for k in RULE_FIELDS},
        "fastforward": run.ff.state(),
    }
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            pickle.dump(blob, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load(path: Path, key: str):
    """The saved blob, or None if there is none or it belongs to another run."""
    if not path.exists():
        return None
    with open(path, "rb") as f:
        blob = pickle.load(f)
    if blob.get("format") != FORMAT or blob.get("key") != key:
        return None
    return blob


def restore(run, blob) -> None:
    run.e.restore(blob["engine"])
    for k, v in blob["records"].items():
        setattr(run.rec, k, v)
    for k, v in blob["rules"].items():
        setattr(run, k, v)
    run.ff.restore(blob["fastforward"])
