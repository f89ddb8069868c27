"""What a long command shows on stderr: kernel compilation, settling, the run's progress.

Progress bars (tqdm) redraw at most once a second and end on the final
state, not on the last redraw.  ``--quiet`` (or HOPPERFLOW_NO_PROGRESS=1,
which the tests and the workflow's logs use) turns the bars off; warnings
are printed either way.
"""

from __future__ import annotations

import math
import os
import sys
import time

REDRAW_S = 1.0  # seconds between redraws


def warn(message: str) -> None:
    """One warning line on stderr."""
    print(f"hopperflow: warning: {message}", file=sys.stderr, flush=True)


def note(message: str) -> None:
    print(f"hopperflow: {message}", file=sys.stderr, flush=True)


def bars_enabled(quiet: bool) -> bool:
    return not quiet and sys.stderr is not None and os.environ.get("HOPPERFLOW_NO_PROGRESS") != "1"


def announce_compilation(quiet: bool) -> None:
    """Say so before the first kernel call compiles (a minute or so) rather than sit silent."""
    from .kernel_cache import kernels_cached

    if not quiet and not kernels_cached():
        note("compiling the simulation kernels (the first run after an install or an update; about a minute)")


class _Bar:
    """A tqdm bar redrawn at most every REDRAW_S seconds, or nothing when disabled."""

    def __init__(self, enabled: bool, **kw):
        self.bar = None
        self.last = 0.0
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(file=sys.stderr, dynamic_ncols=True, mininterval=REDRAW_S, **kw)

    def show(self, n, postfix: str, force: bool = False):
        if self.bar is None:
            return
        now = time.monotonic()
        if not force and now - self.last < REDRAW_S:
            return
        self.last = now
        self.bar.n = n
        self.bar.set_postfix_str(postfix, refresh=False)
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


class PackingProgress:
    """Settling: simulated time out of packing.max_time, and the largest speed against v_settle."""

    def __init__(self, p, quiet: bool):
        self.p = p
        self.total = round(p.packing.max_time)
        self.bar = _Bar(bars_enabled(quiet), total=self.total, unit="t", desc="settling")

    def __call__(self, eng, force: bool = False):
        self.bar.show(min(round(eng.time), self.total),
                      f"max speed {eng.max_speed():.2g} (settled below {self.p.packing.v_settle:g})", force)

    def close(self, eng=None):
        if eng is not None:
            self(eng, force=True)
        self.bar.close()


class RunProgress:
    """The run: exits towards the exit target (or counted), simulated time and g."""

    def __init__(self, p, quiet: bool):
        self.target = p.run.exits if math.isfinite(p.run.exits) else None
        self.bar = _Bar(bars_enabled(quiet), total=self.target, unit="exit", desc="running")

    def __call__(self, run, force: bool = False):
        done = run.steady_exits if self.target else len(run.rec.exit_time)
        g = run.rec.sample_g[-1] if run.rec.sample_g else float("nan")
        self.bar.show(min(done, self.target) if self.target else done,
                      f"t={run.e.time:.4g} exits={len(run.rec.exit_time)} g={g:.3g}", force)

    def close(self, run=None):
        if run is not None:
            self(run, force=True)
        self.bar.close()
