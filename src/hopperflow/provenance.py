"""Where a result came from: package, numpy, numba and Python versions and the git commit; and the
global attributes every NetCDF the package writes carries (CF ``Conventions``, ``history``, ``references``)."""

from __future__ import annotations

import datetime
import functools
import platform
import shlex
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import numpy as np

from . import __version__

CONVENTIONS = "CF-1.8"
REFERENCES = ("Hong, Desmond, Chen & Weeks, \"Clogging and avalanches in quasi-2D emulsion hopper flow\" "
              "(the paper this package reproduces)")


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """Commit of the source tree the package runs from ('+dirty' if modified)."""
    here = Path(__file__).resolve().parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10)
        if sha.returncode != 0:
            return "unknown"
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", "."],
            cwd=here, capture_output=True, text=True, timeout=10,
        )
        return sha.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


@functools.lru_cache(maxsize=1)
def _numba_version() -> str:
    try:  # from the installed metadata: importing numba here would slow every reader down
        return metadata.version("numba")
    except metadata.PackageNotFoundError:
        return "not installed"


def provenance() -> dict[str, str]:
    return {"hopperflow_version": __version__, "git_commit": git_commit(), "numpy_version": np.__version__,
            "numba_version": _numba_version(), "python_version": platform.python_version()}


def module_command(module: str, argv=None, drop: str = "--markdown") -> str:
    """The command line a ``python -m`` table writer ran with, as typed, without the file it wrote to (``drop``
    and its value): what a generated table states as the command that reproduces it."""
    args, kept = list(sys.argv[1:] if argv is None else argv), []
    skip = False
    for a in args:
        if skip:
            skip = False
        elif a == drop:
            skip = True
        elif not a.startswith(drop + "="):
            kept.append(a)
    return shlex.join(["python", "-m", module, *kept])


def history() -> str:
    """CF ``history``: when (ISO 8601, UTC) and by which command line the file was made."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    return f"{now}: {shlex.join(sys.argv) if sys.argv else 'python'}"


def file_attrs(title: str) -> dict[str, str]:
    """The global attributes of a NetCDF file with this ``title``: CF conventions, history, references."""
    return {"title": title, "Conventions": CONVENTIONS, "history": history(), "references": REFERENCES}
