"""Per-scene fidelity, chosen by measurement: each scene's observables under the full model and cheaper ones.

A scene is a figure's parameter points and the observables the figure reads
from them (``OBSERVABLES``).  The full model is too costly at every sweep
point, so the study compares models at probe points that span each scene
(config section ``scenes_study``: ``seeds``; ``models``, a list whose first
entry is the full model, each a ``name`` and an ``engine`` override (the
full model's over the top-level engine, a candidate's over the full
model's); ``probes``, a list of points each naming its ``scene`` and,
where a deciding interval is wider than its margin, ``seeds`` (model ->
the seeds it runs there besides its own); and ``margins`` per observable).  Lists, because Snakemake merges the mappings
of config files given one after another: a list in an overlay replaces the
whole list.

"Within noise" is an equivalence test, not a failure to reject: for every
observable at every probe, the difference candidate - full and its 90%
confidence interval (two one-sided tests at the 5% level; standard errors
over runs, Welch's degrees of freedom) must lie inside the observable's
margin, stated before running (relative to the full model's value, or
absolute for alpha).  A noisier model has a wider interval, so it passes
less easily.  Where the full model's own noise puts the margin out of reach
of the study's runs (a candidate exactly as noisy, with no difference at
all, would still fail) the row is not resolvable: there a candidate passes
when no difference is detected, a weaker statement the table names.  Fewer
than two runs on either side never pass.  Per scene the cheapest candidate
(CPU over the scene's probe runs) that passes everything is the one chosen;
with none, the full model.  A scene probed under both drivings is judged
per driving (``judged_units``).

Run with ``snakemake --cores all study_scenes``; the table is
``results/<config>/studies/scenes.{nc,csv}`` and ``fig_scenes`` plots cost against
the worst normalised error per scene.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np
import xarray as xr
import yaml
from scipy import stats

from ..analysis import ensemble
from ..analysis import observables as obs
from ..output import atomic_file, cf_dataset, csv_text, write_atomic
from ..params import ConfigError, load_params
from ..provenance import file_attrs, provenance
from ..runfile import bench_cpu, open_run
from ..sweeps import (
    check_override,
    config_digest,
    engine_packing_variant,
    merge_config,
    normal_engine,
    packing_name,
    scene_stops,
    scenes,
    study_model_engines,
    study_model_seeds,
)

TITLE = "hopperflow per-scene fidelity study"
CONFIDENCE = 0.90  # two one-sided 5% tests

# what each scene's figure reads, by kind of run
OBSERVABLES = {
    "gravity": {"compliance": ("mean_g", "g_p10", "g_p90"), "fixed": ("flux", "p_clog")},
    "alpha": {"compliance": ("alpha",)},
    "simpdf": {"compliance": ("alpha",)},
    "gravtime": {"compliance": ("mean_g", "g_p10", "g_p90", "g_max", "n_cycles")},
    "simpic": {"compliance": ("alpha", "flux")},
    # beyond the paper: <s> = 1/P_clog (droplets over clogs) and the laws read P_clog; its arch figure the mean
    # arch size
    "clogging": {"fixed": ("p_clog", "arch_size")},
}
# margins in the observable's own units (alpha; clog cycles per run, which may be 0 at steady rates); the
# others relative to the full model's value
ABSOLUTE = {"alpha", "n_cycles"}


def probe_label(probe: dict) -> str:
    w = float(probe["exit_width"])
    if "g" in probe:
        return f"g{float(probe['g']):g}_w{w:g}"
    return f"r{float(probe['rate']):g}_s{float(probe['stiffness']):g}_w{w:g}"


def models(cfg: dict) -> list[str]:
    """The models' names, the full model first."""
    return [m["name"] for m in cfg["scenes_study"]["models"]]


def study_scenes(cfg: dict) -> list[str]:
    return list(dict.fromkeys(p["scene"] for p in cfg["scenes_study"]["probes"]))


def probes(cfg: dict, scene: str) -> dict[str, dict]:
    return {probe_label(p): p for p in cfg["scenes_study"]["probes"] if p["scene"] == scene}


def _kind(probe: dict) -> str:
    return "fixed" if "g" in probe else "compliance"


def judged_units(cfg: dict) -> list[tuple[str, str, str | None]]:
    """What gets a model of its own: (name, scene, kind).  A scene whose probes are of one driving kind is one
    unit (kind None: its ``scenes.<scene>.engine``); a scene probed under both (gravity: the chamber's sweep and
    the fixed-g sweep) is judged per driving, since its figure reads different observables of each and one
    failing row of one driving says nothing of the other.  Its compliance runs take the scene's engine, its
    fixed-g runs ``scenes.<scene>.fixed.engine`` over that (unit ``<scene>.fixed``)."""
    out = []
    for scene in study_scenes(cfg):
        kinds = list(dict.fromkeys(_kind(p) for p in probes(cfg, scene).values()))
        if len(kinds) == 1:
            out.append((scene, scene, None))
        else:
            out += [(scene if k == "compliance" else f"{scene}.{k}", scene, k) for k in kinds]
    return out


def unit_probes(cfg: dict, scene: str, kind: str | None) -> dict[str, dict]:
    return {label: p for label, p in probes(cfg, scene).items() if kind is None or _kind(p) == kind}


def study_stops(cfg: dict, scene: str, kind: str) -> dict:
    """A scene's stop rules in the study: the scene's own, then the study's ``compliance`` / ``fixed``
    overrides (shorter runs than the figures', the same for every model)."""
    return {**scene_stops(cfg, scene, kind), **(cfg["scenes_study"].get(kind) or {})}


def run_label(cfg: dict, scene: str, label: str) -> str:
    """The run a scene's probe reads: scenes that probe the same point with the same stop rules share it;
    stop rules other than the study's defaults for that kind of run get their digest in the name."""
    kind = _kind(probes(cfg, scene)[label])
    stops = study_stops(cfg, scene, kind)
    default = {**cfg[kind], **(cfg["scenes_study"].get(kind) or {})}
    return label if stops == default else f"{label}_x{config_digest(stops)}"


def study_runs(cfg: dict) -> dict[str, tuple[dict, dict]]:
    """Every distinct run of the study (per model and seed): run label -> (probe, stop rules)."""
    out = {}
    for scene in study_scenes(cfg):
        for label, p in probes(cfg, scene).items():
            out.setdefault(run_label(cfg, scene, label), (p, study_stops(cfg, scene, _kind(p))))
    return out


def run_seeds(cfg: dict, model: str, label: str) -> list[int]:
    """The seeds a model runs at one run label: its own, and those a probe reading that run asks of it
    (``probes[k].seeds``, model -> seeds: more runs where a deciding interval is wider than its margin)."""
    extra = [int(k) for scene in study_scenes(cfg) for lab, p in probes(cfg, scene).items()
             if run_label(cfg, scene, lab) == label for k in (p.get("seeds") or {}).get(model, [])]
    return sorted({*study_model_seeds(cfg, model), *extra})


def run_stems(cfg: dict) -> list[str]:
    """<model>/<run label>_seed<k> of every run of the study."""
    return [f"{m}/{label}_seed{k}" for m in models(cfg) for label in study_runs(cfg)
            for k in run_seeds(cfg, m, label)]


def run_config(cfg: dict, model: str, label: str, seed: int) -> dict:
    """The engine config of one run: engine, then the full model, then the candidate, then the point."""
    engine = study_model_engines(cfg)[model]
    probe, stop = study_runs(cfg)[label]
    kind = _kind(probe)
    run = {"seed": int(seed), "exits": stop["exits"], "transient_exits": stop["transient_exits"],
           "max_time": stop["max_time"]}
    if kind == "fixed":
        run["clogs"] = stop["clogs"]
        driving = {"mode": "fixed", "g": float(probe["g"])}
    else:
        driving = {"mode": "compliance", "rate": float(probe["rate"]), "stiffness": float(probe["stiffness"])}
    return merge_config(engine, {"hopper": {"exit_width": float(probe["exit_width"])}, "driving": driving, "run": run})


def run_packing(cfg: dict, model: str, label: str, seed: int) -> str:
    """The packing a run starts from: the top level's, or its model's own where droplets or hopper differ."""
    probe = study_runs(cfg)[label][0]
    variant = engine_packing_variant(cfg, study_model_engines(cfg)[model])
    return packing_name(float(probe["exit_width"]), int(seed), variant)


def validate(cfg: dict) -> None:
    """Every probe, model and margin before any job runs; one line per problem."""
    st = cfg["scenes_study"]
    errs = []
    for k, p in enumerate(st["probes"]):
        scene = p["scene"]
        if scene not in scenes(cfg):
            errs.append(f"scenes_study.probes[{k}].scene = {scene!r}: not a scene of this config (it has "
                        f"{', '.join(scenes(cfg)) or 'none'})")
            continue
        if scene not in OBSERVABLES:
            errs.append(f"scenes_study.probes[{k}].scene = {scene!r}: not a scene with observables (one of "
                        f"{', '.join(OBSERVABLES)})")
            continue
        kind = _kind(p)
        if kind not in OBSERVABLES[scene]:
            errs.append(f"scenes_study.probes[{k}]: {probe_label(p)}: the {scene} figure reads no {kind} runs")
        for name in (p.get("seeds") or {}):
            if name not in models(cfg):
                errs.append(f"scenes_study.probes[{k}].seeds.{name}: not a model of the study (one of "
                            f"{', '.join(models(cfg))})")
    for k, m in enumerate(st["models"]):
        try:
            check_override(m["engine"], f"scenes_study.models[{k}].engine")
        except ConfigError as exc:
            errs.append(str(exc))
    names = models(cfg)
    if len(set(names)) != len(names):
        errs.append(f"scenes_study.models: names repeat ({', '.join(names)})")
    needed = {o for scene in study_scenes(cfg) if scene in OBSERVABLES for names in OBSERVABLES[scene].values()
              for o in names}
    errs += [f"scenes_study.margins: no margin for {o} (stated before running)" for o in sorted(needed - set(
        st["margins"]))]
    # a pooled observable's standard error is a bootstrap over runs, which needs MIN_RUNS_BOOTSTRAP of them
    least = ensemble.MIN_RUNS_BOOTSTRAP if needed & obs.POOLED else ensemble.MIN_RUNS_SE
    why = (f"{', '.join(sorted(needed & obs.POOLED))} are pooled over runs, and their standard error is a bootstrap "
           "over runs" if least > 2 else "the standard errors need them")
    if len(st["seeds"]) < least:
        errs.append(f"scenes_study.seeds: at least {least} ({why})")
    errs += [f"scenes_study.models[{k}].seeds: at least {least} ({why})"
             for k, m in enumerate(st["models"]) if "seeds" in m and len(m["seeds"]) < least]
    if errs:
        raise ConfigError("\n".join(errs))
    for stem in run_stems(cfg):
        model, rest = stem.split("/")
        label, seed = rest.rsplit("_seed", 1)
        try:
            load_params(run_config(cfg, model, label, int(seed)))
        except ConfigError as exc:
            raise ConfigError(f"scenes_study model {model} at {label}: {exc}") from None


@dataclass(frozen=True)
class Side:
    """One model's estimate of one observable at one probe: the estimate, its variance, the runs behind it
    (``n``, of ``runs`` given), whether every run gave a value (``complete``) and whether any did (``any``)."""

    estimate: float
    var: float
    n: int
    complete: bool
    any: bool
    runs: int

    @classmethod
    def of(cls, x) -> Side:
        """From an Ensemble (observables.point_estimate: a mean over runs or a pooled fit) or from an array of
        per-run values (their mean)."""
        if isinstance(x, ensemble.Ensemble):
            per = np.asarray(x.per_run, float)
            if math.isfinite(x.t_dof):  # a mean over runs (or a ratio of sums over runs)
                return cls(x.estimate, x.se**2, x.n, bool(per.size and np.isfinite(per).all()),
                           bool(np.isfinite(per).any()), per.size)
            ok = math.isfinite(x.estimate)  # a pooled fit: its variance from the bootstrap over runs
            return cls(x.estimate, x.se**2, x.n, ok and math.isfinite(x.se), ok, per.size)
        v = np.asarray(x, float)
        f = v[np.isfinite(v)]
        var = float(f.var(ddof=1) / f.size) if f.size > 1 else math.nan
        return cls(float(f.mean()) if f.size else math.nan, var, int(f.size), bool(v.size and f.size == v.size),
                   bool(f.size), v.size)


def equivalence(full, cand, margin: float) -> dict:
    """Difference of the estimates, its CONFIDENCE interval, the two one-sided tests' p, and the verdict.

    ``full`` and ``cand``: each an Ensemble from observables.point_estimate (so a study compares the very
    estimate a figure publishes: a pooled alpha with its bootstrap standard error, a mean with s/sqrt(n)), or
    an array of per-run values (their mean).  Degrees of freedom by Welch-Satterthwaite at n - 1 per side.
    ``equivalent``: the interval lies inside (-margin, margin).  ``different``: it excludes 0.
    ``resolvable``: the full model's own noise would let a candidate as noisy as it show equivalence
    (its interval for a zero difference, t sqrt(2) SE_full, narrower than the margin); this depends on
    the full model's runs only, so a noisier candidate cannot make a row unresolvable.  ``passes``:
    equivalent where resolvable; where not, no difference detected (a weaker statement, which the
    table names).  A run whose observable is undefined (a fit that failed) counts against the model: any
    such run on either side fails, unless it is undefined in every run of both (``undefined``: nothing to
    compare, the figure draws neither). P_clog with no clog in any run of either side is 0 on both, with
    no standard error: no difference detected, so it passes (not resolvable).
    """
    f, c = Side.of(full), Side.of(cand)
    out = {"diff": math.nan, "ci_low": math.nan, "ci_high": math.nan, "p_equivalence": math.nan,
           "resolvable": False, "equivalent": False, "different": False, "undefined": False, "passes": False}
    if f.runs and c.runs and not f.any and not c.any:
        # undefined in every run of both (no clog seen at a high g): the figure draws no point for either
        return {**out, "undefined": True, "passes": True}
    defined = f.complete and c.complete
    d = float(c.estimate - f.estimate)
    if (defined and min(f.n, c.n) >= 2 and f.estimate == 0.0 == c.estimate
            and not (math.isfinite(f.var) or math.isfinite(c.var))):
        # P_clog with no clog seen in any run of either (a high g): both estimates 0, each with an exact upper
        # bound only; two Poisson counts of 0 differ by nothing a test can detect
        return {**out, "diff": 0.0, "passes": True}
    if f.n < 2 or c.n < 2 or not math.isfinite(margin) or not (math.isfinite(f.var) and math.isfinite(c.var)):
        return {**out, "diff": d}  # no standard error (a pooled fit needs ensemble.MIN_RUNS_BOOTSTRAP runs)
    se = math.sqrt(f.var + c.var)
    if se == 0.0:
        lo = hi = d
        p = 0.0 if abs(d) < margin else 1.0
    else:
        df = (f.var + c.var) ** 2 / (f.var**2 / (f.n - 1) + c.var**2 / (c.n - 1))
        q = stats.t.ppf(0.5 + CONFIDENCE / 2, df)
        lo, hi = d - q * se, d + q * se
        # two one-sided tests: H0 d <= -margin and H0 d >= margin; p is the larger of the two
        p = float(max(stats.t.sf((d + margin) / se, df), stats.t.cdf((d - margin) / se, df)))
    resolvable = bool(stats.t.ppf(0.5 + CONFIDENCE / 2, 2 * f.n - 2) * math.sqrt(2 * f.var) < margin)
    equivalent, different = bool(defined and -margin < lo and hi < margin), bool(lo > 0 or hi < 0)
    return {"diff": d, "ci_low": lo, "ci_high": hi, "p_equivalence": p, "resolvable": resolvable,
            "equivalent": equivalent, "different": different, "undefined": False,
            "passes": bool(equivalent if resolvable else defined and not different)}


def _margin(cfg, obs: str, full_mean: float) -> float:
    m = float(cfg["scenes_study"]["margins"][obs])
    return m if obs in ABSOLUTE else m * abs(full_mean)


def scene_override(cfg: dict, model: str, over: str | None = None) -> dict:
    """The ``scenes.<scene>.engine`` mapping that runs a scene with this model: every engine key whose value
    (as the engine reads it) differs from the top level's; with ``over`` (a model), the keys that differ from
    that model's, the ``scenes.<scene>.fixed.engine`` merged over a scene whose engine runs ``over``."""
    base = study_model_engines(cfg)[over] if over else merge_config(cfg["engine"], {})
    top, mine = normal_engine(base), normal_engine(study_model_engines(cfg)[model])
    out = {sec: {k: v for k, v in keys.items() if top.get(sec, {}).get(k) != v} for sec, keys in mine.items()}
    return {sec: keys for sec, keys in out.items() if keys and sec not in ("driving", "run")}


def table(cfg: dict, results_dir: str, bench_dir: str) -> xr.Dataset:
    """One row per scene, probe, observable and candidate; the chosen model per scene in the attributes."""
    base = os.path.join(results_dir, "studies", "scenes", "runs")
    runs: dict = {}
    run_cpu: dict = {}
    for stem in run_stems(cfg):
        model, rest = stem.split("/")
        label = rest.rsplit("_seed", 1)[0]
        runs.setdefault((model, label), []).append(open_run(os.path.join(base, stem + ".nc")))
        tsv = os.path.join(bench_dir, "studies", "scenes", "runs", stem + ".tsv")
        run_cpu.setdefault((model, label), []).append(bench_cpu(tsv) if os.path.exists(tsv) else math.nan)
    estimates: dict = {}

    def estimate(model, run, o):  # each observable as the figures publish it (observables.point_estimate)
        if (model, run, o) not in estimates:
            estimates[model, run, o] = obs.point_estimate(o, runs[(model, run)],
                                                          rng=ensemble.keyed_rng("scenes", model, run, o))
        return estimates[model, run, o]

    units = judged_units(cfg)
    # a unit's cost: the mean CPU of one run (models may have different seed counts) summed over its
    # probes, as if it ran alone (a run two scenes share counts for each)
    cpu = {(unit, model): sum(float(np.mean(run_cpu[(model, run_label(cfg, scene, label))]))
                              for label in unit_probes(cfg, scene, kind))
           for unit, scene, kind in units for model in models(cfg)}
    rows = []
    chosen = {}
    full = models(cfg)[0]
    for unit, scene, kind in units:
        passing = []
        for model in models(cfg)[1:]:
            ok = True
            for label, p in unit_probes(cfg, scene, kind).items():
                run = run_label(cfg, scene, label)
                for o in OBSERVABLES[scene][_kind(p)]:
                    f, c = estimate(full, run, o), estimate(model, run, o)
                    fs, cs = Side.of(f), Side.of(c)
                    margin = _margin(cfg, o, fs.estimate)
                    eq = equivalence(f, c, margin)
                    ok &= eq["passes"]
                    rows.append({"scene": unit, "probe": label, "observable": o, "model": model,
                                 "full_mean": fs.estimate, "full_se": math.sqrt(fs.var), "model_mean": cs.estimate,
                                 "model_se": math.sqrt(cs.var), "margin": margin, "n_full": fs.n,
                                 "n_model": cs.n, "cost_ratio": cpu[(unit, model)] / cpu[(unit, full)], **eq})
            # chosen only if measurably cheaper than the full model (a run without a benchmark file has no cost)
            if ok and cpu[(unit, model)] < cpu[(unit, full)]:
                passing.append((cpu[(unit, model)], model))
        chosen[unit] = min(passing)[1] if passing else full
    overrides = {}
    for unit, scene, kind in units:  # a per-driving unit's engine is stated over its scene's chosen model
        over = chosen[scene] if unit != scene else None
        overrides[unit] = yaml.safe_dump(scene_override(cfg, chosen[unit], over), default_flow_style=None,
                                         sort_keys=True).strip()
    return _dataset(rows, chosen, cpu, overrides)


FLAGS = {"passes": "equivalent where resolvable, else no difference detected",
         "equivalent": "difference's 90% interval inside the margin",
         "different": "difference's 90% interval excludes 0",
         "resolvable": "the full model's own noise lets a candidate as noisy show equivalence",
         "undefined": "undefined in every run of both models"}


def _dataset(rows: list[dict], chosen: dict, cpu: dict, overrides: dict | None = None) -> xr.Dataset:
    n = len(rows)
    col = {k: [r[k] for r in rows] for k in (rows[0] if rows else {})}
    units = {"diff": "1", "ci_low": "1", "ci_high": "1", "full_mean": "1", "full_se": "1", "model_mean": "1",
             "model_se": "1", "margin": "1", "cost_ratio": "1", "p_equivalence": "1"}
    data = {}
    for k, v in col.items():
        if k in FLAGS:
            data[k] = ("row", np.array(v, np.int8), {"long_name": FLAGS[k], "flag_values": np.array([0, 1], np.int8),
                                                      "flag_meanings": "no yes"})
        elif k in ("n_full", "n_model"):
            data[k] = ("row", np.array(v, np.int32), {"long_name": f"runs of the {k[2:]} model", "units": "1"})
        elif k in units:
            data[k] = ("row", np.array(v, float), {"long_name": k.replace("_", " "), "units": units[k]})
        else:
            data[k] = ("row", np.array(v, str), {"long_name": k})
    attrs = {**file_attrs(TITLE), **provenance(), "confidence": CONFIDENCE,
             **{f"chosen_{s}": m for s, m in chosen.items()},
             **{f"engine_{s}": o for s, o in (overrides or {}).items()},
             **{f"cpu_s_{s}_{m}": c for (s, m), c in cpu.items()}}
    return cf_dataset(xr.Dataset(data, coords={"row": ("row", np.arange(n, dtype=np.int32), {"long_name": "row"})},
                                 attrs=attrs))


def to_csv(ds: xr.Dataset) -> str:
    cols = list(ds.data_vars)
    return csv_text(cols, ([str(ds[c].values[i]) for c in cols] for i in range(ds.sizes["row"])))


def write_outputs(ds: xr.Dataset, nc, csv_path) -> None:
    write_atomic(ds, nc)
    with atomic_file(csv_path) as tmp, open(tmp, "w") as f:
        f.write(to_csv(ds))


def main(argv=None) -> int:
    """``python -m hopperflow.studies.scenes --config C --results R --benchmarks B -o scenes.nc --csv scenes.csv``"""
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m hopperflow.studies.scenes", description=table.__doc__)
    ap.add_argument("--config", required=True, help="the study's config (results/<config>/studies/scenes/config.yaml)")
    ap.add_argument("--results", required=True, help="the results directory")
    ap.add_argument("--benchmarks", required=True, help="the benchmark directory")
    ap.add_argument("-o", "--output", required=True, help="the table (NetCDF)")
    ap.add_argument("--csv", required=True, help="the table (CSV)")
    args = ap.parse_args(argv)
    with open(args.config) as f:
        cfg = yaml.safe_load(f)
    try:
        validate(cfg)
    except ConfigError as exc:
        print(f"hopperflow: {exc}", file=sys.stderr)
        return 2
    ds = table(cfg, args.results, args.benchmarks)
    write_outputs(ds, args.output, args.csv)
    for k, v in ds.attrs.items():
        if k.startswith("chosen_"):
            print(f"{k[7:]}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
