"""The run's parameters: one typed, validated, immutable object.

Every key, its type, default and allowed range is declared once in ``SPEC``.
``load_params`` refuses unknown keys, wrong types and out-of-range values
before any work starts, and reports *all* problems in one message, each line
naming the key, the value and what is allowed.

Units: lengths of the geometry (``exit_width``, ``channel_width``) are in
units of the mean droplet diameter d = 2 ``radius_mean``; every other length
and time is in simulation units (F0 = b_droplet = b_plate = 1, length unit
set by ``radius_mean``).
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import yaml

from . import yamlio
from .errors import ConfigError

__all__ = ["SPEC", "ConfigError", "Params", "fixed_steps", "load_params", "parse_override"]

INF = math.inf


@dataclass(frozen=True)
class Key:
    kind: str  # "int", "float", "count" (int or .inf), "bool", "str", "floats"
    default: Any
    check: Callable[[Any], bool] | None = None
    allowed: str = ""
    choices: tuple[str, ...] = ()
    inf_ok: bool = False  # a float that means something at .inf (a stop rule); every other float is finite


def _gt(v: float) -> Callable[[Any], bool]:
    return lambda x: x > v


def _ge(v: float) -> Callable[[Any], bool]:
    return lambda x: x >= v


def _between(lo: float, hi: float, lo_open=False, hi_open=False):
    def check(x):
        ok_lo = x > lo if lo_open else x >= lo
        ok_hi = x < hi if hi_open else x <= hi
        return ok_lo and ok_hi

    return check


# section -> key -> Key.  The defaults are those of docs/model.md.
SPEC: dict[str, dict[str, Key]] = {
    "droplets": {
        "n": Key("int", 500, _ge(1), ">= 1"),
        "radius_mean": Key("float", 1.0, _between(1e-3, 1e3), "in [1e-3, 1e3] (simulation length units; the model "
                           "is not scale-free: 1 is the convention, 0.5 the paper's literal reading)"),
        "polydispersity": Key("float", 0.1, _between(0, 0.3), "in [0, 0.3] (std/mean of radii)"),
    },
    "hopper": {
        "exit_width": Key("float", 1.4, _gt(0), "> 0 (units of mean diameter d)"),
        "angle_deg": Key("float", 56.0, _between(0, 90, True, True), "in (0, 90) degrees from the flow axis"),
        "channel_width": Key("float", 20.0, _between(0, 1e6, True), "in (0, 1e6] (units of d; a million diameters, "
                             "wider than any packing a machine holds) and > exit_width"),
        "wall_force": Key("str", "linear", choices=("linear", "inverse")),
        "exit_blocked": Key("bool", False),
        # the outlet beyond the exit (docs/model.md, "Geometry"); a packing is made with the exit closed,
        # so these stay out of the packing's keys
        "outlet_length": Key("float", 0.0, _between(0, 1e3), "in [0, 1e3] (units of d: droplets wholly past the "
                             "exit line are removed once their centre passes x = outlet_length d; 0 = at once)"),
        "outlet_walls": Key("bool", False),
    },
    "driving": {
        "mode": Key("str", "compliance", choices=("compliance", "fixed")),
        "rate": Key("float", 1.0e-3, _between(0, 1, True), "> 0 and <= 1 (droplets per unit time; faster "
                    "pumping drives g past any stable dt within steps)"),
        "stiffness": Key("float", 1.0e-4, _gt(0), "> 0 (per unit area) and s a0 <= 10"),
        "g": Key("float", 0.01, _ge(0), ">= 0 (driving force per R^2)"),
        "g_start": Key("float", 0.0, _between(0, 1), "in [0, 1] (compliance: g at t = 0, a warm start)"),
    },
    "integrator": {
        "method": Key("str", "rk4", choices=("rk4", "rk2", "euler")),
        "dt": Key("float", 0.1, _gt(0), "> 0 (simulation time units)"),
        "viscous": Key("str", "exact", choices=("exact", "lagged")),
        "tol": Key("float", 1.0e-8, _between(1e-14, 1e-2), "in [1e-14, 1e-2] (relative residual; below 1e-14, "
                   "about 100 times the rounding of a double, a solve may never meet it)"),
        "max_iter": Key("int", 1000, _between(100, 10**6), "in [100, 1e6] (a solve from rest takes 20 to 50 "
                        "iterations at 50 to 200 droplets, so a smaller cap stops good runs)"),
        "skin": Key("float", 0.3, _between(1e-3, 5), "in [1e-3, 5] (units of radius_mean; a skin the step outruns "
                    "is doubled at most 30 times)"),
        "allow_unstable_dt": Key("bool", False),
        # adaptive steps (integrate.advance_adaptive): dt is then the first step only
        "step": Key("str", "fixed", choices=("fixed", "adaptive")),
        "error_tol": Key("float", 1.0e-3, _between(1e-9, 1), "in [1e-9, 1] (units of radius_mean: the largest "
                         "position error of a step pair, estimated by step doubling; adaptive steps only)"),
        "dt_max": Key("float", INF, _gt(0), "> 0 or .inf (adaptive steps: the longest step; .inf = 0.9 of the "
                      "stability limit of the smallest droplet)", inf_ok=True),
    },
    "clog": {
        "quiet_time": Key("float", 100.0, _gt(0), "> 0 (simulation time units)"),
        "v_max": Key("float", 1.0e-5, _gt(0), "> 0 (simulation speed units)"),
    },
    # implicit steps through slow stretches (implicit.py): compliance clogs and ramps;
    # at fixed g the creep between a clog's last exit and its detection by the clog rule
    "fastforward": {
        "enabled": Key("bool", False),
        "v_enter": Key("float", 1.0e-2, _gt(0), "> 0 (largest speed at which implicit steps are tried)"),
        "v_enter_g": Key("float", 0.5, _between(0, 1, True),
                         "in (0, 1] (fixed g: implicit steps also need every speed below this fraction of g)"),
        "quiet_time": Key("float", 20.0, _gt(0), "> 0 (simulation time below v_enter, no exit, before trying)"),
        "dg": Key("float", 1.0e-4, _between(0, 1e-2, True), "in (0, 1e-2] (largest rise of g per implicit step)"),
        "max_jump": Key("float", 1.0e4, _gt(0), "> 0 (simulation time units)"),
        "min_jump": Key("float", 10.0, _gt(0), "> 0 (simulation time units; shorter jumps hand back to the dynamics)"),
        "xtol": Key("float", 1.0e-2, _between(0, 1, True), "in (0, 1] (units of radius_mean: local error per step)"),
        "max_newton": Key("int", 8, _ge(1), ">= 1 (Newton iterations per implicit step)"),
        "max_cg": Key("int", 200, _ge(1), ">= 1 (conjugate-gradient iterations per Newton iteration)"),
        # CG's preconditioner (implicit.py): block Jacobi, or an incomplete block factorization over the contacts
        "preconditioner": Key("str", "jacobi", choices=("jacobi", "ilu")),
        # keep the implicit steps' neighbour list from try to try while it holds (else built for each try)
        "reuse_list": Key("bool", False),
    },
    "packing": {
        "g": Key("float", 1.0e-2, _gt(0), "> 0 (driving force per R^2 while settling)"),
        "v_settle": Key("float", 1.0e-4, _gt(0), "> 0 (largest speed of a settled packing)"),
        "max_time": Key("float", 2.0e5, _gt(0), "> 0 (simulation time units)"),
    },
    "run": {
        "seed": Key("int", 1, _between(0, 2**63 - 1), "in [0, 2^63 - 1] (stored as a 64-bit integer)"),
        "exits": Key("count", 1000, _ge(1), ">= 1 or .inf"),
        "transient_exits": Key("int", 100, _ge(0), ">= 0"),
        "transient_window": Key("int", 50, _ge(2), ">= 2 (exits in the rate window)"),
        "transient_tol": Key("float", 0.1, _between(0, 1, True), "in (0, 1] (relative rate mismatch)"),
        "clogs": Key("count", INF, _ge(1), ">= 1 or .inf"),
        "max_time": Key("float", INF, _gt(0), "> 0 or .inf", inf_ok=True),
        "replace": Key("bool", True),
        "sample_dt": Key("float", 10.0, _gt(0), "> 0 (simulation time units)"),
        "phi_depth": Key("float", 2.0, _gt(0), "> 0 (units of d: depth of the region behind the exit for phi_exit)"),
        "snapshot_times": Key("floats", (), _ge(0), "a list of times >= 0"),
        "transient_snapshots": Key("int", 0, _between(0, 10**5), "in [0, 1e5] (snapshots taken from the end of the "
                                   "transient on; the run looks through the schedule at every stop)"),
        "transient_snapshot_dt": Key("float", 10.0, _gt(0), "> 0 (simulation time between those snapshots)"),
        "checkpoint_every_s": Key("float", 60.0, _ge(0), ">= 0 (wall-clock seconds)"),
    },
}


class Section(SimpleNamespace):
    """Attribute access to one section's validated values (``params.driving.rate``)."""


@dataclass(frozen=True)
class Params:
    """The validated parameter set: ``params.driving.rate``, ``params.a0``, ...

    ``data`` is the canonical JSON of the full nested dict (infinities as the
    string "inf"); it defines equality, hashing and the digest.
    """

    data: str

    def __post_init__(self):
        for sec, vals in self.as_dict().items():
            object.__setattr__(self, sec, Section(**vals))

    def as_dict(self) -> dict:
        """The full nested parameter dict, with real infinities."""
        return _with_inf(json.loads(self.data))

    # ---- derived quantities -------------------------------------------------
    @property
    def diameter(self) -> float:
        return 2.0 * self.droplets.radius_mean

    @property
    def a0(self) -> float:
        """Mean droplet area pi <R^2> of the radius distribution (see radii.py)."""
        from .radii import mean_square_radius

        return math.pi * mean_square_radius(self.droplets.radius_mean, self.droplets.polydispersity)

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.as_dict(), sort_keys=True)

    def digest(self, exclude: tuple[str, ...] = ()) -> str:
        d = json.loads(self.data)
        for dotted in exclude:
            sec, key = dotted.split(".")
            d[sec].pop(key, None)
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]

    def replace(self, overrides: dict[str, Any]) -> Params:
        """A copy with dotted-key overrides (``{"driving.g": 0.02}``), validated."""
        return load_params(self.as_dict(), overrides)


def _with_inf(d: dict) -> dict:
    return {sec: {k: (INF if v == "inf" else v) for k, v in vals.items()} for sec, vals in d.items()}


def _coerce(dotted: str, key: Key, value: Any, errors: list[str]):
    """Type-check one value; return the normalised value or None on error."""

    def bad(msg):
        errors.append(f"{dotted} = {value!r}: {msg}")
        return None

    k = key.kind
    if k == "bool":
        if not isinstance(value, bool):
            return bad("must be true or false")
        return value
    if k == "str":
        if not isinstance(value, str) or value not in key.choices:
            return bad(f"must be one of {', '.join(key.choices)}")
        return value
    if k == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                return bad(f"must be an integer {key.allowed}")
    elif k == "count":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return bad(f"must be an integer {key.allowed}")
        if isinstance(value, float) and not (value == INF or value.is_integer()):
            return bad(f"must be an integer {key.allowed}")
        value = INF if value == INF else int(value)
    elif k == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return bad(f"must be a number {key.allowed}")
        value = float(value)
        if math.isnan(value):
            return bad(f"must be a number {key.allowed}")
        if math.isinf(value) and not key.inf_ok:
            return bad(f"must be finite: allowed {key.allowed}")
    elif k == "floats":
        if not isinstance(value, (list, tuple)) or any(
            isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v) or math.isinf(v)
            for v in value
        ):
            return bad(f"must be {key.allowed}")
        value = sorted(float(v) for v in value)
        if key.check and not all(key.check(v) for v in value):
            return bad(f"must be {key.allowed}")
        return value
    if key.check and not key.check(value):
        return bad(f"out of range: allowed {key.allowed}")
    return value


def load_params(source: dict | str | Path | None = None, overrides: dict | None = None) -> Params:
    """Validate a nested dict (or a YAML file) against ``SPEC`` and fill defaults.

    ``overrides`` maps dotted keys (``"driving.rate"``) to values and is
    applied before validation.  Raises ``ConfigError`` listing every problem.
    """
    if source is None:
        raw: dict = {}
    elif isinstance(source, (str, Path)):
        raw = yamlio.load_file(source)
    else:
        raw = copy.deepcopy(source)
    if not isinstance(raw, dict):
        raise ConfigError("config must be a mapping of sections (droplets, hopper, driving, ...)")
    if "engine" in raw and "engine" not in SPEC:
        raise ConfigError(f"{source if isinstance(source, (str, Path)) else 'config'} is a workflow config (it has an "
                          "engine: section); this command takes an engine config: one point's, as the workflow "
                          "writes them to results/<config>/configs/, or the engine: section alone")
    raw = copy.deepcopy(raw)
    for dotted, value in (overrides or {}).items():
        if "." not in dotted:
            raise ConfigError(f"override {dotted!r} must be section.key=value")
        sec, key = dotted.split(".", 1)
        raw.setdefault(sec, {})
        if isinstance(raw[sec], dict):
            raw[sec][key] = value

    errors: list[str] = []
    out: dict[str, dict] = {}
    for sec, value in raw.items():
        if sec not in SPEC:
            errors.append(f"{sec}: unknown section (allowed: {', '.join(SPEC)})")
        elif not isinstance(value, dict):
            errors.append(f"{sec} = {value!r}: must be a mapping of keys")
    for sec, keys in SPEC.items():
        given = raw.get(sec) or {}
        if not isinstance(given, dict):
            continue
        for k in given:
            if k not in keys:
                errors.append(f"{sec}.{k}: unknown key (allowed in {sec}: {', '.join(keys)})")
        vals = {}
        for k, key in keys.items():
            v = given.get(k, key.default)
            if k not in given:
                v = copy.deepcopy(key.default)
                if key.kind == "floats":
                    v = list(v)
                vals[k] = v
                continue
            c = _coerce(f"{sec}.{k}", key, v, errors)
            vals[k] = c
        out[sec] = vals

    if not errors:
        errors.extend(_cross_checks(out))
    if errors:
        raise ConfigError("\n".join(errors))  # one line per problem
    # store inf as string for JSON canonical form
    canon = {s: {k: ("inf" if v == INF else v) for k, v in d.items()} for s, d in out.items()}
    p = Params(json.dumps(canon, sort_keys=True))
    return p


def _cross_checks(p: dict) -> list[str]:
    errs = []
    h, r, d, integ = p["hopper"], p["run"], p["droplets"], p["integrator"]
    if h["channel_width"] <= h["exit_width"]:
        errs.append(
            f"hopper.channel_width = {h['channel_width']!r}: must be > hopper.exit_width ({h['exit_width']})"
        )
    # the channel must be wide enough to hold a droplet of the largest radius
    if h["channel_width"] < 1.0 + 3 * d["polydispersity"]:
        errs.append(f"hopper.channel_width = {h['channel_width']!r}: too narrow for the largest droplet")
    if h["outlet_walls"] and h["outlet_length"] <= 0:
        errs.append("hopper.outlet_walls = true: needs hopper.outlet_length > 0 (the walls run from the exit "
                    "corners to the outlet's end)")
    if r["exits"] == INF and r["clogs"] == INF and r["max_time"] == INF and r["replace"]:
        errs.append("run: exits, clogs and max_time are all .inf: the run would never stop (set one finite)")
    if p["driving"]["mode"] == "compliance" and r["clogs"] != INF:
        errs.append(f"run.clogs = {r['clogs']!r}: clog counting applies to driving.mode fixed only (use .inf)")
    ff = p["fastforward"]
    if ff["min_jump"] > ff["max_jump"]:
        errs.append(f"fastforward.min_jump = {ff['min_jump']!r}: must be <= fastforward.max_jump ({ff['max_jump']})")
    if r["sample_dt"] < integ["dt"]:
        errs.append(f"run.sample_dt = {r['sample_dt']!r}: must be >= integrator.dt ({integ['dt']})")
    errs += _adaptive(integ)
    return errs + _step_counts(p) + _free_motion(p) + _compliance(p)


def _adaptive(integ: dict) -> list[str]:
    """The adaptive steps' keys mean nothing with fixed steps: setting one there is a mistake worth naming."""
    if integ["step"] == "fixed":
        return [f"integrator.{k} = {integ[k]!r}: read only with integrator.step: adaptive (the step is fixed)"
                for k in ("error_tol", "dt_max") if integ[k] != SPEC["integrator"][k].default]
    if integ["dt_max"] < integ["dt"]:
        return [f"integrator.dt_max = {integ['dt_max']!r}: must be >= integrator.dt ({integ['dt']}), the first step"]
    return []


MAX_S_A0 = 10.0  # g = ln(1 + s a0 k) after k droplets of excess area: at s a0 = 10 one droplet gives g = 2.4


def _compliance(p: dict) -> list[str]:
    """A chamber so stiff that a fraction of a droplet's area moves g by more than the contact force scale: the
    first droplet that leaves unpumped makes 1 + s A_excess <= 0 and stops the run (s is per unit area, so the
    bound is on s a0, a0 the mean droplet area)."""
    from .radii import mean_square_radius

    d, s = p["droplets"], p["driving"]["stiffness"]
    a0 = math.pi * mean_square_radius(d["radius_mean"], d["polydispersity"])
    if p["driving"]["mode"] != "compliance" or s * a0 <= MAX_S_A0:
        return []
    return [f"driving.stiffness = {s!r}: s a0 = {s * a0:.3g} (a0 = {a0:.3g}, the mean droplet area) is above "
            f"{MAX_S_A0:g}: one droplet of excess area would drive g to {math.log1p(s * a0):.3g}, and the first "
            f"droplet out unpumped makes 1 + s A_excess <= 0; use s <= {MAX_S_A0 / a0:.3g}"]


def _free_motion(p: dict) -> list[str]:
    """A droplet without contacts moves g dt per step; the step check stops a run (runaway) at a step that carries
    a droplet by its radius or more, so a g that does so from the start, while settling or at the run's first g,
    is refused (like a dt above the stability limit, and unless integrator.allow_unstable_dt)."""
    from .radii import smallest_radius

    integ, d, drv = p["integrator"], p["droplets"], p["driving"]
    if integ["allow_unstable_dt"]:
        return []
    rmin = smallest_radius(d["radius_mean"], d["polydispersity"])
    g = {"packing.g": p["packing"]["g"]} | (
        {"driving.g": drv["g"]} if drv["mode"] == "fixed" else {"driving.g_start": drv["g_start"]})
    return [f"{k} = {v!r}: a free droplet moves g dt = {v * integ['dt']:.3g} per step of integrator.dt = "
            f"{integ['dt']!r}, not less than the smallest radius {rmin:.3g}: the run would stop at once (runaway); "
            "use a smaller dt or g (or integrator.allow_unstable_dt: true)" for k, v in g.items()
            if not v * integ["dt"] < rmin]


MAX_STEPS = 1e15  # time steps a time may span: far beyond any run (1e15 steps of 1 us each: 30 years)


def _step_counts(p: dict) -> list[str]:
    """Times the run counts in steps of dt (stop, samples, snapshots, jumps) must be whole numbers of steps
    it can count: at most MAX_STEPS (beyond it, or at t / dt = inf, there is no step count)."""
    from .state import TICKS_PER_DT

    dt, r = p["integrator"]["dt"], p["run"]
    tick = dt / TICKS_PER_DT if p["integrator"]["step"] == "adaptive" else dt
    times = {"run.sample_dt": r["sample_dt"], "packing.max_time": p["packing"]["max_time"]}
    if r["transient_snapshots"]:
        times["run.transient_snapshot_dt"] = r["transient_snapshot_dt"]
    if p["fastforward"]["enabled"]:
        times["fastforward.max_jump"] = p["fastforward"]["max_jump"]
    if r["max_time"] != INF:
        times["run.max_time"] = r["max_time"]
    if r["snapshot_times"]:
        times["run.snapshot_times"] = max(r["snapshot_times"])
    unit = "steps of integrator.dt" if tick == dt else f"clock ticks (integrator.dt / {TICKS_PER_DT}) of integrator.dt"
    return [f"{k} = {t!r}: {t / tick:.3g} {unit} = {dt!r}, more than {MAX_STEPS:g} (a shorter time "
            "or a longer dt)" for k, t in times.items() if not t / tick <= MAX_STEPS]


def fixed_steps(p: Params) -> Params:
    """The same parameters with fixed steps, the adaptive steps' keys at their defaults (a packing is settled
    so; a cost is looked up so)."""
    ig = SPEC["integrator"]
    return p.replace({"integrator.step": "fixed", "integrator.error_tol": ig["error_tol"].default,
                      "integrator.dt_max": ig["dt_max"].default})


def parse_override(text: str) -> tuple[str, Any]:
    """``"driving.rate=1e-2"`` -> ``("driving.rate", 0.01)`` (value parsed as YAML)."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} must look like section.key=value")
    k, v = text.split("=", 1)
    return k.strip(), yamlio.loads(v, f"override {text!r}")
