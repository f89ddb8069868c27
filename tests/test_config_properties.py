"""Property: whatever engine config is given, ``hopperflow simulate`` ends cleanly.

Hypothesis draws configs key by key from params.SPEC: for each of a random
subset of keys a valid value from its range or an invalid one (a wrong type,
out of range, .inf, .nan, a numeric string: written plain, as YAML writes
``1e-2``, the loader reads it as a number).  Each config is written as YAML
and run in-process with at most 50 droplets and a few steps: run.max_time
and packing.max_time are 5 to 30 integrator.dt, run.sample_dt a multiple of
dt (each where the drawn value is a valid one).  The run must either

- be accepted: exit 0, and every data variable of its output finite where
  it is not padding (snapshots are NaN-padded);
- or be refused: exit 2, one ``hopperflow`` line per problem, no output;
- or, only with integrator.allow_unstable_dt, fail: exit 1 "simulation
  failed", no output.

No traceback, no temporary file left, ever.
"""

import contextlib
import io
import math
import tempfile
import warnings
from pathlib import Path

import numpy as np
import xarray as xr
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hopperflow import cli, preflight, yamlio
from hopperflow.params import SPEC, _coerce

KEYS = {f"{sec}.{name}": key for sec, keys in SPEC.items() for name, key in keys.items()}
MAX_N = 50
BIG_INT = 2**70

# ---- values -----------------------------------------------------------------------------------
SPECIAL = st.sampled_from([math.inf, -math.inf, math.nan])
NUMERIC_STRINGS = st.one_of(
    st.builds(lambda m, e: f"{m}e{e}", st.integers(-9, 9), st.integers(-8, 8)),  # plain YAML: read as a number
    st.floats(-1e4, 1e4).map(lambda x: f"{x:g}"),  # "0.5" is quoted (YAML 1.1 reads it as a number), "1e+04" not
)
WRONG_TYPES = st.one_of(st.none(), st.text(max_size=4), st.lists(st.integers(-3, 3), min_size=1, max_size=2),
                        st.dictionaries(st.sampled_from("ab"), st.integers(0, 3), min_size=1, max_size=1))
INTS = st.one_of(st.integers(-3, 100), st.integers(0, 10**6), st.integers(0, BIG_INT))


def bounds(key) -> tuple[float, float]:
    """The range a number of ``key`` must lie in, read from its check (params._gt, _ge, _between)."""
    cells = dict(zip(key.check.__code__.co_freevars, (c.cell_contents for c in key.check.__closure__ or ())))
    return (float(cells["lo"]), float(cells["hi"])) if "lo" in cells else (float(cells["v"]), math.inf)


def numbers(key):
    """Numbers from the range of ``key``: anywhere in it, near its ends, and across every scale."""
    lo, hi = bounds(key)
    if math.isfinite(hi):
        return st.one_of(st.floats(lo, hi), st.sampled_from([lo, hi]), st.floats(-300, 0).map(
            lambda e: lo + (hi - lo) * 10.0**e)).filter(key.check)
    return st.one_of(st.floats(lo, lo + 1), st.floats(-300, 300).map(lambda e: lo + 10.0**e),
                     st.floats(lo, allow_infinity=False), INTS.map(lambda i: lo + i)).filter(key.check)


def valid(key):
    """A value ``key`` allows."""
    if key.kind == "bool":
        return st.booleans()
    if key.kind == "str":
        return st.sampled_from(key.choices)
    if key.kind == "floats":
        return st.lists(numbers(key), max_size=4)
    if key.kind in ("int", "count"):
        ints = st.one_of(numbers(key).map(math.floor), INTS).filter(key.check)
        return st.one_of(ints, st.just(math.inf)) if key.kind == "count" else ints
    return st.one_of(numbers(key), st.just(math.inf)) if key.inf_ok else numbers(key)


def invalid(key):
    """A value ``key`` refuses (or, a numeric string or .inf that turns out to be allowed, one it allows)."""
    anything = st.one_of(WRONG_TYPES, SPECIAL, NUMERIC_STRINGS)
    if key.kind == "bool":
        return st.one_of(anything, st.integers(-2, 2), st.sampled_from(["yes", "no", "on"]))
    if key.kind == "str":
        return st.one_of(anything, st.integers(0, 9), st.booleans(), st.text(max_size=6).filter(
            lambda s: s not in key.choices))
    if key.kind == "floats":
        return st.one_of(anything, st.floats(-10, 10), st.lists(st.one_of(SPECIAL, st.floats(-1e3, -1e-9),
                                                                           st.text(max_size=2)), min_size=1))
    out = st.one_of(st.floats(-1e6, 1e6), st.integers(-10**6, 10**6)).filter(lambda x: not key.check(x))
    if key.kind in ("int", "count"):
        return st.one_of(anything, out, st.booleans(), st.floats(-100, 100).filter(lambda x: not x.is_integer()))
    return st.one_of(anything, out, st.booleans())


@st.composite
def configs(draw):
    """The YAML text of a config: a random subset of keys, each valid or not, and a few steps (``bounded``)."""
    chosen = draw(st.lists(st.sampled_from(sorted(KEYS)), unique=True, max_size=6))
    raw: dict = {}
    for dotted in chosen:
        key = KEYS[dotted]
        value = draw(invalid(key) if draw(st.integers(0, 4)) == 0 else valid(key))
        sec, name = dotted.split(".")
        raw.setdefault(sec, {})[name] = value
    loaded = yamlio.loads(yaml.safe_dump(raw))  # what the command will read: numeric strings become numbers
    bounded(loaded, draw(st.integers(1, MAX_N)), draw(st.integers(5, 30)), draw(st.integers(5, 30)),
            draw(st.integers(1, 10)))
    return yaml.safe_dump(loaded)


def _valid(dotted, value) -> bool:
    if value is None:
        return False
    errors: list[str] = []
    _coerce(dotted, KEYS[dotted], value, errors)
    return not errors


def bounded(cfg: dict, n: int, run_steps: int, pack_steps: int, sample_steps: int) -> None:
    """At most MAX_N droplets (unless the n drawn is refused), and a few steps (where the times drawn are valid)."""
    def get(dotted):
        sec, name = dotted.split(".")
        return cfg.get(sec, {}).get(name)

    def put(dotted, value):
        sec, name = dotted.split(".")
        cfg.setdefault(sec, {})[name] = value

    dt = float(get("integrator.dt") if _valid("integrator.dt", get("integrator.dt")) else KEYS["integrator.dt"].default)
    drawn = get("droplets.n")
    if drawn is None:
        put("droplets.n", n)
    elif _valid("droplets.n", drawn) and int(drawn) * preflight.BYTES_PER_DROPLET <= (
            preflight.MEMORY_FRACTION * preflight.machine_memory()):  # else refused by size: kept
        put("droplets.n", 1 + (int(drawn) - 1) % MAX_N)
    for dotted, steps in (("run.max_time", run_steps), ("packing.max_time", pack_steps),
                          ("run.sample_dt", sample_steps)):
        if get(dotted) is None or _valid(dotted, get(dotted)):
            put(dotted, steps * dt)


# ---- the property -----------------------------------------------------------------------------
def _allow_unstable(text: str) -> bool:
    try:
        cfg = yamlio.loads(text)
        return cfg.get("integrator", {}).get("allow_unstable_dt") is True
    except (AttributeError, ValueError):
        return False


def _finite_output(path: Path) -> list[str]:
    """The data variables of a run file with non-finite values outside the snapshots' padding."""
    ds = xr.load_dataset(path, engine="netcdf4")
    padding = ds.snapshot_droplet_id.values < 0
    bad = []
    for name, var in ds.data_vars.items():
        values = np.asarray(var.values, float)
        if name.startswith("snapshot_") and values.shape == padding.shape:
            values = values[~padding]
        if not np.isfinite(values).all():
            bad.append(name)
    return bad


def check(text: str) -> int:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "c.yaml").write_text(text)
        err, out = io.StringIO(), io.StringIO()
        with contextlib.chdir(folder), contextlib.redirect_stderr(err), contextlib.redirect_stdout(out), \
                warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            code = cli.main(["simulate", "c.yaml", "-o", "out.nc", "--quiet"])
        event(f"exit {code}")
        lines = err.getvalue().splitlines()
        left = sorted(p.name for p in folder.iterdir())
        assert "Traceback" not in err.getvalue() and all(line.startswith("hopperflow: ") for line in lines), lines
        numeric = [f"{w.filename}:{w.lineno}: {w.message}" for w in caught
                   if issubclass(w.category, RuntimeWarning) and "hopperflow" in w.filename]
        if code == 0:
            assert left == ["c.yaml", "out.nc"], left
            assert _finite_output(folder / "out.nc") == [] and numeric == [], (numeric, text)
            assert all(line.startswith("hopperflow: warning: ") for line in lines), lines
        elif code == 2:
            assert left == ["c.yaml"] and numeric == [], (left, numeric)
            assert any(not line.startswith("hopperflow: warning: ") for line in lines), lines
        else:
            assert code == 1 and _allow_unstable(text), (code, lines, text)
            assert any("simulation failed" in line for line in lines) and left == ["c.yaml"], (left, lines)
        return code


@settings(max_examples=1000, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large])
@given(configs())
def test_any_engine_config_is_run_refused_or_failed_cleanly(text):
    check(text)
