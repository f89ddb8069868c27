"""Speed versus accuracy: integrator settings against a tight reference.

The reference scene is the workflow's hopper (its engine section: N, exit
width ``accuracy.exit_width``) driven three ways: compliance at two rates
(``accuracy.rates``, stiffness ``accuracy.stiffness``) and a fixed g near
where P_clog changes fastest (``accuracy.g``).  Candidates are the grid
method x dt x viscous (x tol for exact), cut at the stability bound of the
smallest radius the radius distribution can draw, plus fast-forward
variants of some of them.

Two kinds of error:
- deterministic: from one flowing state (a warm-up with the reference
  settings), every candidate runs ``window`` time units; the error is the
  RMS distance of the droplets to where the reference put them (common
  droplet ids, units of radius_mean) and the largest |g - g_ref| over the
  window relative to the mean g.  Cost: process time per simulated time
  unit, measured in the same process one candidate after another;
- statistical: full runs (``accuracy.exits`` exits, every seed) of the
  candidates in ``accuracy.statistical``: mean g, mean flux and the tail
  exponent alpha of the exit intervals (compliance), P_clog and the flowing
  flux (fixed g).  Each is estimated as the figures publish it
  (analysis.observables.point_estimate: alpha pooled, P_clog the censored
  ratio, the others means over seeds) with its standard error; a
  candidate is "within noise" of the reference when the difference is at
  most twice the combined standard error.  The distributions of the exit
  intervals and of g where clogs break are compared too, by a two-sample
  test that permutes whole runs (two_sample_p).  Cost: CPU seconds of the
  runs from their Snakemake benchmark files.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
import time
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis import observables as obs
from ..analysis.comparison import OBSERVABLES, two_sample_p, within_noise
from ..analysis.ensemble import keyed_rng
from ..driving import chamber_g
from ..engine import Engine, SimulationError
from ..output import cf_dataset
from ..params import ConfigError, load_params
from ..provenance import file_attrs, provenance
from ..radii import CUT_SIGMAS
from ..runfile import bench_cpu, open_run
from ..stability import dt_limit
from ..sweeps import Point, engine_config, merge_config

DIVERGENCE_SAMPLE = 1.0  # g is compared at multiples of this (the shortest common to every dt)


# ---- candidates -------------------------------------------------------------
def candidate_name(c: dict) -> str:
    if c.get("step") == "adaptive":
        name = f"{c['method']}_adaptive{c['error_tol']:g}_{c['viscous']}"
    else:
        name = f"{c['method']}_dt{c['dt']:g}_{c['viscous']}"
    if c["viscous"] == "exact":
        name += f"_tol{c['tol']:g}"
    return name + ("_ff" if c.get("fastforward") else "")


def smallest_radius(engine: dict) -> float:
    p = load_params(engine)
    return p.droplets.radius_mean * (1.0 - CUT_SIGMAS * p.droplets.polydispersity)


def candidates(cfg: dict) -> list[dict]:
    """The reference first, then the grid (stable dts only), then the fast-forward variants."""
    acc = cfg["accuracy"]
    law = load_params(cfg["engine"]).hopper.wall_force
    rmin = smallest_radius(cfg["engine"])
    ref = {**acc["reference"], "fastforward": False}
    out = [ref]
    for m, dt, v in itertools.product(acc["methods"], acc["dts"], acc["viscous"]):
        if dt > dt_limit(m, rmin, law):
            continue
        for tol in (acc["tols"] if v == "exact" else [None]):
            c = {"method": m, "dt": float(dt), "viscous": v, "tol": tol, "fastforward": False}
            if candidate_name(c) != candidate_name(ref):
                out.append(c)
    # adaptive steps (integrator.step: adaptive): each {method, viscous, error_tol, tol, fastforward}, first step
    # the reference grid's dt = 0.1
    for a in acc.get("adaptive", []):
        c = {"method": a.get("method", "rk4"), "dt": float(a.get("dt", 0.1)), "viscous": a["viscous"],
             "tol": a.get("tol", acc["tols"][-1]) if a["viscous"] == "exact" else None, "step": "adaptive",
             "error_tol": float(a["error_tol"]), "fastforward": bool(a.get("fastforward", False))}
        out.append(c)
    for name in acc.get("fastforward", []):
        base = next(c for c in out if candidate_name(c) == name)
        out.append({**base, "fastforward": True})
    return out


def by_name(cfg: dict) -> dict[str, dict]:
    return {candidate_name(c): c for c in candidates(cfg)}


def overrides(c: dict) -> dict:
    o = {"integrator": {"method": c["method"], "dt": c["dt"], "viscous": c["viscous"]},
         "fastforward": {"enabled": bool(c.get("fastforward"))}}
    if c.get("step") == "adaptive":
        o["integrator"].update(step="adaptive", error_tol=c["error_tol"])
    if c["viscous"] == "exact":
        o["integrator"]["tol"] = c["tol"]
    return o


# ---- scenes -----------------------------------------------------------------
def scenes(cfg: dict) -> list[str]:
    acc = cfg["accuracy"]
    return [f"r{r:g}" for r in acc["rates"]] + [f"g{acc['g']:g}"]


def scene_point(cfg: dict, scene: str, seed: int) -> Point:
    acc = cfg["accuracy"]
    w = float(acc["exit_width"])
    if scene.startswith("r"):
        return Point("compliance", w, int(seed), rate=float(scene[1:]), stiffness=float(acc["stiffness"]))
    return Point("fixed", w, int(seed), g=float(scene[1:]))


def run_config(cfg: dict, scene: str, name: str, seed: int) -> dict:
    """Engine config of one statistical run: the scene's point, the study's stop rules, the candidate."""
    acc = cfg["accuracy"]
    pt = scene_point(cfg, scene, seed)
    base = engine_config(cfg, pt)
    stop = {"exits": acc["exits"], "transient_exits": acc["transient_exits"], "max_time": acc["max_time"]}
    if pt.kind == "fixed":
        stop["clogs"] = acc["clogs"]
    return merge_config(base, {**overrides(by_name(cfg)[name]), "run": stop})



def validate(cfg: dict) -> None:
    """Refuse a config whose accuracy section names unknown candidates or gives a candidate a bad engine config."""
    try:
        names = by_name(cfg)
    except StopIteration:
        raise ConfigError("accuracy.fastforward: names a candidate that is not in the grid") from None
    for name in cfg["accuracy"]["statistical"]:
        if name not in names:
            raise ConfigError(f"accuracy.statistical: {name!r} is not a candidate (known: {', '.join(names)})")
    for scene in scenes(cfg):
        for name in names:
            try:
                load_params(run_config(cfg, scene, name, cfg["accuracy"]["seeds"][0]))
            except ConfigError as exc:
                raise ConfigError(f"accuracy candidate {name} ({scene}): {exc}") from None

# ---- deterministic divergence -------------------------------------------------
def _warm_state(cfg, scene, seed, packing):
    """A flowing state: the packing run with the reference settings for ``warmup`` time units.

    Compliance scenes start warm (driving.g_start = accuracy.g_start), so the
    hopper flows from the first step instead of spending the ramp clogged.
    """
    from ..packing import load_packing

    acc = cfg["accuracy"]
    eng = merge_config(engine_config(cfg, scene_point(cfg, scene, seed)), overrides(candidates(cfg)[0]))
    if scene.startswith("r"):
        eng = merge_config(eng, {"driving": {"g_start": float(acc["g_start"])}})
    p = load_params(eng)
    pk = load_packing(packing, p)
    e = Engine(p, pk["pos"], pk["rad"], pk["ids"], np.random.default_rng([seed, 1]))
    e.advance(e.grid_ticks(acc["warmup"]))
    g, a_exc, _ = e.driving()
    return eng, e, g, a_exc


def sample_spacing(cands) -> float:
    """The shortest multiple of DIVERGENCE_SAMPLE that is a whole number of steps of every candidate."""
    k = 1
    while k < 1000:
        t = k * DIVERGENCE_SAMPLE
        if all(abs(t / c["dt"] - round(t / c["dt"])) < 1e-9 for c in cands):
            return t
        k += 1
    raise ValueError("accuracy.dts: no common sampling interval for the window (use dts like 0.025 x 2^k)")


def _window(eng: dict, state, c: dict, window: float, spacing: float):
    """Run one candidate over the window from ``state``; (positions by id, g samples, seconds)."""
    pos, rad, ids, a_removed, g0, a_exc0, next_id = state
    base = load_params(eng)
    drive = {"g_start": chamber_g(a_exc0, base.driving.stiffness)} if base.driving.mode == "compliance" else {}
    p = load_params(merge_config(eng, {**overrides(c), "driving": drive}))
    e = Engine(p, pos, rad, ids, np.random.default_rng(0))
    e.a_removed = a_removed
    e.next_id = next_id
    every = e.grid_ticks(spacing)
    g = [e.driving()[0]]
    t0 = time.process_time()
    for _ in range(int(round(window / spacing))):
        e.advance(every)
        g.append(e.driving()[0])
    cost = time.process_time() - t0
    return dict(zip(e.ids[: e.n].tolist(), e.pos[: e.n].copy())), np.array(g), cost


def divergence(cfg: dict, scene: str, seed: int, packing) -> xr.Dataset:
    """Deterministic errors of every candidate over the window, from one flowing state."""
    acc = cfg["accuracy"]
    eng, e, g0, a_exc0 = _warm_state(cfg, scene, seed, packing)
    state = (e.pos[: e.n].copy(), e.rad[: e.n].copy(), e.ids[: e.n].copy(), e.a_removed, g0, a_exc0, e.next_id)
    cands = candidates(cfg)
    spacing = sample_spacing(cands)
    window = spacing * max(1, round(acc["window"] / spacing))  # a whole number of samples
    ref_pos, ref_g, _ = _window(eng, state, cands[0], window, spacing)
    r_mean = load_params(eng).droplets.radius_mean
    rows = []
    for c in cands:
        try:
            pos, g, cost = _window(eng, state, c, window, spacing)
        except SimulationError:
            rows.append((math.inf, math.inf, math.nan, 0))
            continue
        common = sorted(set(pos) & set(ref_pos))
        d2 = [float(np.sum((pos[i] - ref_pos[i]) ** 2)) for i in common]
        pos_err = math.sqrt(np.mean(d2)) / r_mean if d2 else math.inf
        g_err = float(np.max(np.abs(g - ref_g)) / np.mean(np.abs(ref_g)))
        rows.append((pos_err, g_err, cost / window, 1))
    pos_err, g_err, cost, ok = (np.array(v) for v in zip(*rows))
    return cf_dataset(xr.Dataset(
        {
            **_candidate_vars(cands),
            "position_error": ("candidate", pos_err, {"units": "1", "long_name": "RMS distance to the reference "
                                                      "after the window (units of droplets.radius_mean)"}),
            "g_error": ("candidate", g_err, {"units": "1", "long_name": "max |g - g_ref| over the window / mean g"}),
            "cost": ("candidate", cost, {"units": "s", "long_name": "process time (core seconds) per simulated "
                                          "time unit (b_droplet <R> / F0)"}),
            "stable": ("candidate", ok.astype(np.int8), {"long_name": "ran the window without a blow-up",
                                                         "flag_values": np.array([0, 1], np.int8),
                                                         "flag_meanings": "blew_up stable"}),
        },
        coords={"candidate": [candidate_name(c) for c in cands]},
        attrs={**file_attrs("hopperflow speed/accuracy window"), "scene": scene, "seed": seed, "window": window,
               "sample_spacing": spacing, "warmup": acc["warmup"], "g_start": g0, **provenance()},
    ))


def _candidate_vars(cands):
    return {
        "method": ("candidate", [c["method"] for c in cands], {"long_name": "integration method"}),
        "dt": ("candidate", np.array([c["dt"] for c in cands], float),
               {"units": "1", "long_name": "time step (units of b_droplet <R> / F0)"}),
        "viscous": ("candidate", [c["viscous"] for c in cands], {"long_name": "viscous scheme"}),
        "tol": ("candidate", np.array([c["tol"] if c["tol"] is not None else np.nan for c in cands], float),
                {"units": "1", "long_name": "viscous solver tolerance (NaN: none)"}),
        "step": ("candidate", [c.get("step", "fixed") for c in cands], {"long_name": "time steps: fixed or adaptive"}),
        "error_tol": ("candidate", np.array([c.get("error_tol", np.nan) for c in cands], float),
                      {"units": "1", "long_name": "adaptive steps' error tolerance (units of radius_mean; NaN: "
                       "fixed steps)"}),
        "fastforward": ("candidate", np.array([int(bool(c.get("fastforward"))) for c in cands], np.int8),
                        {"units": "1", "long_name": "fast-forward on (1) or off (0)",
                         "flag_values": np.array([0, 1], np.int8), "flag_meanings": "off on"}),
    }


# ---- statistical errors -------------------------------------------------------
# (each run's observables and samples, and their estimates over runs, are analysis.observables')


def statistical_table(cfg: dict, results_dir: str, bench_dir: str) -> xr.Dataset:
    """Per scene and statistical candidate: each observable's mean, standard error, error and noise."""
    acc = cfg["accuracy"]
    ref = candidate_name(candidates(cfg)[0])
    names = [ref] + [n for n in acc["statistical"] if n != ref]
    sc = scenes(cfg)
    shape = (len(sc), len(names))
    mean = {o: np.full(shape, np.nan) for o in OBSERVABLES}
    sem = {o: np.full(shape, np.nan) for o in OBSERVABLES}
    cost = np.full(shape, np.nan)
    tests = {k: np.full(shape, np.nan) for k in ("ks_intervals_p", "ks_g_break_p", "ks_intervals_p_base",
                                                    "ks_g_break_p_base", "n_intervals", "n_g_break")}
    by = by_name(cfg)
    for a, s in enumerate(sc):
        runs = {name: [open_run(f"{results_dir}/{stat_stem(s, name, k)}.nc") for k in acc["seeds"]]
                for name in names}
        per_run = {}
        for name in names:
            smp = [obs.run_samples(ds) for ds in runs[name]]
            per_run[name] = {q: [x[q] for x in smp] for q in ("intervals", "g_break")}
        for b, name in enumerate(names):
            base = candidate_name({**by[name], "fastforward": False}) if by[name].get("fastforward") else None
            for q in ("intervals", "g_break"):
                tests[f"n_{q}"][a, b] = sum(x.size for x in per_run[name][q])
                tests[f"ks_{q}_p"][a, b] = two_sample_p(per_run[name][q], per_run[names[0]][q])
                if base in per_run:
                    tests[f"ks_{q}_p_base"][a, b] = two_sample_p(per_run[name][q], per_run[base][q])
        for b, name in enumerate(names):
            cpu = [bench_cpu(f"{bench_dir}/{stat_stem(s, name, k)}.tsv") for k in acc["seeds"]]
            cost[a, b] = float(np.mean(cpu))
            for o in obs.kind_observables(runs[name][0]):
                if o not in mean:
                    continue
                e = obs.point_estimate(o, runs[name], rng=keyed_rng("accuracy", s, name, o))
                mean[o][a, b], sem[o][a, b] = e.estimate, e.se
    data = {"cost": (("scene", "candidate"), cost, {"units": "s", "long_name": "mean CPU time of a run, core-s"})}
    for o in OBSERVABLES:
        err = np.abs(mean[o] - mean[o][:, :1])
        noise = np.sqrt(sem[o] ** 2 + sem[o][:, :1] ** 2)
        data[o] = (("scene", "candidate"), mean[o], {"long_name": f"{o} over seeds, as published (observables)"})
        data[f"{o}_sem"] = (("scene", "candidate"), sem[o], {"long_name": f"{o}, standard error from the seeds"})
        data[f"{o}_error"] = (("scene", "candidate"), err, {"long_name": f"|{o} - reference|"})
        data[f"{o}_noise"] = (("scene", "candidate"), noise, {"long_name": "combined standard error"})
    data["ks_intervals_p"] = (("scene", "candidate"), tests["ks_intervals_p"],
                              {"long_name": "p, steady exit intervals vs reference (KS distance, runs permuted)"})
    data["ks_g_break_p"] = (("scene", "candidate"), tests["ks_g_break_p"],
                            {"long_name": "p, g where a clog breaks vs reference (KS distance, runs permuted)"})
    data["ks_intervals_p_base"] = (("scene", "candidate"), tests["ks_intervals_p_base"],
                                   {"long_name": "fast-forward candidates: KS p of the intervals vs the same "
                                                 "settings without fast-forward"})
    data["ks_g_break_p_base"] = (("scene", "candidate"), tests["ks_g_break_p_base"],
                                 {"long_name": "fast-forward candidates: KS p of g at clog breaks vs without"})
    data["n_intervals"] = (("scene", "candidate"), tests["n_intervals"], {"long_name": "intervals pooled"})
    data["n_g_break"] = (("scene", "candidate"), tests["n_g_break"], {"long_name": "clog breaks pooled"})
    return xr.Dataset({**data, **_candidate_vars([by[n] for n in names])},
                      coords={"scene": sc, "candidate": names}, attrs={"seeds": len(acc["seeds"])})


def stat_stem(scene: str, name: str, seed: int) -> str:
    return f"studies/accuracy/runs/{scene}/{name}_seed{seed}"


# ---- the table ------------------------------------------------------------------
def combine(div: list[xr.Dataset], stat: xr.Dataset) -> xr.Dataset:
    """One dataset: deterministic errors by scene (dims scene x candidate) and the statistical table."""
    d = xr.concat([x.expand_dims(scene=[x.attrs["scene"]]) for x in div], dim="scene")
    keep = ("position_error", "g_error", "cost", "stable")
    out = xr.Dataset({f"window_{k}": d[k] for k in keep})
    for k in ("method", "dt", "viscous", "tol", "fastforward"):
        out[k] = div[0][k]
    stat = stat.rename({"candidate": "stat_candidate"})
    for k in stat.data_vars:
        out[f"stat_{k}" if k in ("method", "dt", "viscous", "tol", "fastforward") else k] = stat[k]
    out.attrs.update({"window": div[0].attrs["window"], "seeds": stat.attrs["seeds"]})
    return out


def to_csv(ds: xr.Dataset) -> str:
    """Two blocks: the deterministic table (one row per scene and candidate), then the statistical one."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["kind", "scene", "candidate", "method", "dt", "viscous", "tol", "fastforward", "cost_core_s",
                "position_error", "g_error", "mean_g", "mean_g_sem", "flux", "flux_sem", "alpha", "alpha_sem",
                "p_clog", "p_clog_sem", "within_noise", "ks_intervals_p", "ks_g_break_p", "ks_intervals_p_base",
                "ks_g_break_p_base", "n_intervals", "n_g_break"])
    for s in ds.scene.values:
        for c in ds.candidate.values:
            x = ds.sel(scene=s, candidate=c)
            w.writerow(["window", s, c, str(x.method.values), float(x.dt), str(x.viscous.values), float(x.tol),
                        int(x.fastforward), f"{float(x.window_cost):.4g}", f"{float(x.window_position_error):.4g}",
                        f"{float(x.window_g_error):.4g}"] + [""] * 15)
        for c in ds.stat_candidate.values:
            x = ds.sel(scene=s, stat_candidate=c)
            vals = []
            for o in OBSERVABLES:
                vals += [f"{float(x[o]):.5g}", f"{float(x[o + '_sem']):.3g}"]
            tests = [f"{float(x[k]):.3g}" for k in ("ks_intervals_p", "ks_g_break_p", "ks_intervals_p_base",
                                                    "ks_g_break_p_base")]
            tests += [int(x.n_intervals), int(x.n_g_break)]
            w.writerow(["runs", s, c, str(x.stat_method.values), float(x.stat_dt), str(x.stat_viscous.values),
                        float(x.stat_tol), int(x.stat_fastforward), f"{float(x.cost):.4g}", "", "", *vals,
                        int(within_noise(ds, str(s), str(c))), *tests])
    return buf.getvalue()


def write_outputs(ds: xr.Dataset, nc, csv_path) -> None:
    from ..output import write_atomic

    ds.attrs.update({**file_attrs("hopperflow speed/accuracy study"), **provenance()})
    write_atomic(cf_dataset(ds), nc)
    Path(csv_path).write_text(to_csv(ds))
