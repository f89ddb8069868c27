"""Where numba keeps the compiled kernels: a folder keyed by the package's sources.

Numba's on-disk cache (``cache=True``) checks a cached function against its
own source file only.  A kernel whose file is unchanged but which calls a
function from another file that did change (after a ``git pull``, say)
would be loaded from the old cache: stale machine code, silently.  Measured
here: a packing made with an old cache differed from a fresh build by
1e-13 in positions, enough for a chaotic run to diverge.  So the cache goes
to a folder named after a hash of every source file of the package; any
change to any of them starts a fresh folder.  A NUMBA_CACHE_DIR set by the
user is left alone.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def source_digest(root: Path) -> str:
    """Hash of the names and contents of every .py file under ``root``."""
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def cache_dir(root: Path) -> Path:
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "hopperflow" / "numba" / source_digest(root)


def use_source_keyed_cache(root: Path) -> None:
    """Point numba's cache at ``cache_dir(root)`` unless the user chose one (must run before kernels load)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    d = cache_dir(root)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:  # no writable home: numba's default (next to the sources) stays
        return
    os.environ["NUMBA_CACHE_DIR"] = str(d)  # for child processes
    from numba.core import config

    config.CACHE_DIR = str(d)


def kernels_cached() -> bool:
    """Whether the step kernel is already compiled in the cache in use (else the first run compiles)."""
    d = os.environ.get("NUMBA_CACHE_DIR")
    return bool(d) and any(Path(d).rglob("integrate.advance-*.nbc"))
