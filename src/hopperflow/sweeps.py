"""From the workflow's configuration to simulation points, file names and engine configs.

The workflow config (config/*.yaml) has an ``engine`` section (hopperflow's
own parameter format, shared by every run), ``seeds``, the stop rules of
the ``compliance`` and ``fixed`` runs, and the scenes (figures) it draws, a
subset of them or all.  A scene that reads runs declares them as data: its
``sweeps``, each a driving kind and its axes (``exit_width``, ``rate`` and
``stiffness`` under compliance; ``exit_width`` and ``g`` at fixed g), every
axis one value or a list, combined as a product, or its ``points`` listed
one by one.  Every point (times each seed) becomes one simulation job
writing one NetCDF; a point shared by several scenes (same exit width, r, s
or g, seed) has one file and runs once.  Scenes that must store more than
exits and g samples (``snapshots``) get their own, tagged, points.

A scene may carry its own ``engine`` mapping (merged over the top-level
``engine``, section by section), its own ``seeds`` and its own ``compliance``
/ ``fixed`` stop rules (merged over the top-level ones).  Whether two scenes
share a point is decided by the digest of what the point's run would use
(the merged engine config and stop rules): a point whose settings equal the
top level's keeps its plain name; any other gets the digest in its name
(``..._seed1_v<digest>``).  Likewise a packing is shared while the settings
it depends on (droplets, hopper without the outlet keys, packing) are the
top level's, and gets ``_p<digest>`` otherwise.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import itertools
import json
import re
from collections.abc import Callable
from dataclasses import dataclass

from .params import ConfigError, load_params

# the paper's scenes in the workflow's order (a point read by several scenes is costed to the first); a config's
# other scenes follow in the order it lists them.  Which figures read which scene is in figures/registry.py
PAPER_SCENES = ("chamber", "simpic", "intervala", "gravtime", "simpdf", "gravity", "alpha")
# each driving's axes, in the order a sweep's product runs through them
DRIVING_AXES = {"compliance": ("exit_width", "rate", "stiffness"), "fixed": ("exit_width", "g")}
AXES = ("exit_width", "rate", "stiffness", "g")  # every axis a sweep may have


def scenes(cfg: dict) -> list[str]:
    """The scenes this config defines (one set to null is left out), the paper's first in the workflow's order."""
    mine = [k for k, v in (cfg.get("scenes") or {}).items() if v is not None]
    return [s for s in PAPER_SCENES if s in mine] + [s for s in mine if s not in PAPER_SCENES]


def run_scenes(cfg: dict) -> list[str]:
    """The scenes of this config that read simulation runs (those with ``sweeps``)."""
    return [s for s in scenes(cfg) if cfg["scenes"][s].get("sweeps")]


def experiment_points(cfg: dict) -> list[Point]:
    """Default data of the experimental figures: every compliance run of the sweeps, one experiment each."""
    pts = {p for f in ("gravity", "alpha") if f in run_scenes(cfg) for p in scene_points(cfg, f)
           if p.kind == "compliance"}
    return sorted(pts)


def experiment_inputs(cfg: dict, results_dir: str) -> list[str]:
    """The files the experimental figures analyse: user data if configured, else simulated runs."""
    from pathlib import Path

    d = (cfg.get("experiments") or {}).get("data_dir")
    if d:
        files = sorted(str(p) for p in Path(d).iterdir() if p.suffix in (".csv", ".nc"))
        if not files:
            raise ValueError(f"experiments.data_dir = {d!r}: no .csv or .nc files there")
        return files
    return [run_file(results_dir, p) for p in experiment_points(cfg)]


@dataclass(frozen=True, order=True)
class Point:
    kind: str  # "compliance" or "fixed"
    exit_width: float
    seed: int
    rate: float = 0.0
    stiffness: float = 0.0
    g: float = 0.0
    tag: str = ""  # scene-specific storage ("simpic", "intervala") or ""
    variant: str = ""  # digest of a scene's own engine settings and stop rules, "" for the top level's
    packing_variant: str = ""  # digest of the settings its packing depends on, "" for the top level's

    @property
    def name(self) -> str:
        pre = f"{self.tag}_" if self.tag else ""
        post = f"_v{self.variant}" if self.variant else ""
        if self.kind == "compliance":
            return f"compliance/{pre}w{self.exit_width:g}_r{self.rate:g}_s{self.stiffness:g}_seed{self.seed}{post}"
        return f"fixed/{pre}w{self.exit_width:g}_g{self.g:g}_seed{self.seed}{post}"

    @property
    def packing(self) -> str:
        return packing_name(self.exit_width, self.seed, self.packing_variant)


def packing_name(exit_width: float, seed: int, variant: str = "") -> str:
    return f"w{exit_width:g}_seed{seed}" + (f"_p{variant}" if variant else "")


def run_file(results_dir: str, point: Point) -> str:
    return f"{results_dir}/runs/{point.name}.nc"


def packing_file(results_dir: str, name: str) -> str:
    return f"{results_dir}/packings/{name}.nc"


def merge_config(base: dict, extra: dict) -> dict:
    """base updated section by section with extra, with every key sorted.

    Sorting makes the result independent of the order keys were written in
    the config file, so a reordered (but equal) config reruns nothing:
    Snakemake compares job parameters by their printed form.
    """
    out = copy.deepcopy(base)
    for sec, vals in extra.items():
        out.setdefault(sec, {}).update(vals)
    return {sec: dict(sorted(vals.items())) for sec, vals in sorted(out.items())}


# what a packing depends on: the engine sections it is settled with (the outlet keys do not change it:
# a packing is made with the exit closed)
PACKING_SECTIONS = ("droplets", "hopper", "packing")
OUTLET_KEYS = ("outlet_length", "outlet_walls")


def config_digest(blob) -> str:
    return hashlib.sha256(json.dumps(blob, sort_keys=True).encode()).hexdigest()[:8]


def scene_engine(cfg: dict, scene: str, kind: str | None = None) -> dict:
    """The engine config of a scene: its own ``engine`` mapping merged over the top-level one and, for its
    runs of one driving kind, that kind's ``engine`` (``scenes.gravity.fixed.engine``) over both: a scene
    whose two drivings the fidelity study judged apart runs each with the model chosen for it."""
    sc = cfg["scenes"][scene]
    engine = merge_config(cfg["engine"], sc.get("engine") or {})
    per_kind = (sc.get(kind) or {}).get("engine") if kind else None
    return merge_config(engine, per_kind) if per_kind else engine


def scene_stops(cfg: dict, scene: str, kind: str) -> dict:
    """The stop rules of a scene's runs of this kind (``compliance`` or ``fixed``)."""
    own = {k: v for k, v in (cfg["scenes"][scene].get(kind) or {}).items() if k != "engine"}
    return {**cfg[kind], **own}


def _first_n(own) -> int | None:
    """n where a scene's ``seeds`` is a count (the first n of the config's), else None."""
    return own if isinstance(own, int) and not isinstance(own, bool) else None


def scene_seeds(cfg: dict, scene: str) -> list[int]:
    """A scene's seeds: its own list, the first n of the config's (``seeds: n``), else the config's."""
    own = cfg["scenes"][scene].get("seeds")
    if _first_n(own) is not None:
        return list(cfg["seeds"])[:own]
    return list(own or cfg["seeds"])


@functools.lru_cache(maxsize=256)
def _normal_text(engine_json: str) -> str:
    return json.dumps(load_params(json.loads(engine_json)).as_dict(), sort_keys=True)


def normal_engine(engine: dict) -> dict:
    """Every engine key with its value as the engine reads it (defaults filled in, numbers as numbers),
    so that a key written at its default value, or written differently, changes no digest."""
    return json.loads(_normal_text(json.dumps(engine, sort_keys=True)))


def _packing_part(engine: dict) -> dict:
    norm = normal_engine(engine)
    part = {sec: dict(norm[sec]) for sec in PACKING_SECTIONS}
    for k in OUTLET_KEYS:
        part["hopper"].pop(k, None)
    return part


def engine_packing_variant(cfg: dict, engine: dict) -> str:
    """"" if runs with this engine config start from the top level's packings, else the digest of what
    makes their packings differ."""
    mine = _packing_part(engine)
    return "" if mine == _packing_part(merge_config(cfg["engine"], {})) else config_digest(mine)


def packing_variant(cfg: dict, scene: str, kind: str | None = None) -> str:
    """"" if the scene's packings (for its runs of this kind) are the top level's, else the digest of what
    makes them differ."""
    return engine_packing_variant(cfg, scene_engine(cfg, scene, kind))


def study_model_seeds(cfg: dict, model: str) -> list[int]:
    """A study model's seeds: its own ``seeds`` where it has them (more runs where they pay), else the study's."""
    st = cfg["scenes_study"]
    m = next(m for m in st["models"] if m["name"] == model)
    return list(m.get("seeds") or st["seeds"])


def study_model_engines(cfg: dict) -> dict[str, dict]:
    """The per-scene fidelity study's models (config section ``scenes_study``), each name -> its engine
    config: the full model's override over the top-level engine, a candidate's over the full model's."""
    models = (cfg.get("scenes_study") or {}).get("models") or []
    if not models:
        return {}
    full = merge_config(cfg["engine"], models[0]["engine"])
    return {m["name"]: full if k == 0 else merge_config(full, m["engine"]) for k, m in enumerate(models)}


def run_variant(cfg: dict, scene: str, kind: str) -> str:
    """"" if the scene's runs of this kind use the top level's settings, else their digest."""
    engine, stops = normal_engine(scene_engine(cfg, scene, kind)), scene_stops(cfg, scene, kind)
    if engine == normal_engine(merge_config(cfg["engine"], {})) and stops == cfg[kind]:
        return ""
    return config_digest({"engine": engine, "stops": stops})


def _variants(cfg: dict) -> dict[str, tuple[dict, dict]]:
    """Every run variant in use -> (its engine config, its stop rules); "" for the top level's."""
    out = {kind: {"": (merge_config(cfg["engine"], {}), cfg[kind])} for kind in ("compliance", "fixed")}
    for scene in run_scenes(cfg):
        for kind in out:
            out[kind][run_variant(cfg, scene, kind)] = (scene_engine(cfg, scene, kind),
                                                        scene_stops(cfg, scene, kind))
    return out


def _as_list(v) -> list:
    return list(v) if isinstance(v, (list, tuple)) else [v]


def sweep_combinations(sweep: dict) -> list[dict[str, float]]:
    """A sweep's parameter combinations (axis -> value, without seeds): its ``points`` as listed, else the
    product of its axes in DRIVING_AXES order (the first axis slowest)."""
    axes = DRIVING_AXES[sweep["driving"]]
    if sweep.get("points") is not None:
        return [{a: float(pt[a]) for a in axes} for pt in sweep["points"]]
    return [dict(zip(axes, map(float, combo))) for combo in itertools.product(*(_as_list(sweep[a]) for a in axes))]


def scene_points(cfg: dict, figure: str) -> list[Point]:
    """The simulation points one scene reads, sweep by sweep in the config's order, seeds innermost; none for a
    scene without sweeps (the chamber schematic)."""
    sc = (cfg.get("scenes") or {}).get(figure)
    if sc is None:
        raise KeyError(figure)
    if not sc.get("sweeps"):
        return []
    seeds = scene_seeds(cfg, figure)
    tag = figure if sc.get("snapshots") else ""
    out: dict[Point, None] = {}  # ordered and without repeats: a point two sweeps share runs once
    for sweep in sc["sweeps"].values():
        kind = sweep["driving"]
        v, pv = run_variant(cfg, figure, kind), packing_variant(cfg, figure, kind)
        for c in sweep_combinations(sweep):
            for k in seeds:
                if kind == "compliance":
                    pt = Point(kind, c["exit_width"], int(k), rate=c["rate"], stiffness=c["stiffness"], tag=tag,
                               variant=v, packing_variant=pv)
                else:
                    pt = Point(kind, c["exit_width"], int(k), g=c["g"], tag=tag, variant=v, packing_variant=pv)
                out.setdefault(pt)
    return list(out)


def scene_axis(cfg: dict, scene: str, axis: str, sweep: str | None = None):
    """The values a scene's points (or one sweep's) take on one axis, sorted: one number where they share one,
    else the list (for captions and figure options)."""
    sweeps_ = cfg["scenes"][scene]["sweeps"]
    chosen = [sweeps_[sweep]] if sweep else list(sweeps_.values())
    vals = sorted({c[axis] for sw in chosen for c in sweep_combinations(sw) if axis in c})
    return vals[0] if len(vals) == 1 else vals


def all_points(cfg: dict) -> list[Point]:
    pts = set()
    for scene in run_scenes(cfg):
        pts.update(scene_points(cfg, scene))
    return sorted(pts)


def engine_config(cfg: dict, point: Point) -> dict:
    """The full engine config (nested dict) of one simulation point."""
    try:
        engine, stop = _variants(cfg)[point.kind][point.variant]
    except KeyError:
        raise ConfigError(f"simulation point {point.name}: no scene of this config has its settings") from None
    extra: dict = {
        "hopper": {"exit_width": point.exit_width},
        "run": {"seed": point.seed, "exits": stop["exits"], "transient_exits": stop["transient_exits"],
                "max_time": stop["max_time"]},
    }
    if point.kind == "compliance":
        extra["driving"] = {"mode": "compliance", "rate": point.rate, "stiffness": point.stiffness}
    else:
        extra["driving"] = {"mode": "fixed", "g": point.g}
        extra["run"]["clogs"] = stop["clogs"]
    if point.tag:  # the scene's snapshots of the transient
        snaps = cfg["scenes"][point.tag]["snapshots"]
        extra["run"]["transient_snapshots"] = snaps["count"]
        if snaps.get("dt") is not None:
            extra["run"]["transient_snapshot_dt"] = snaps["dt"]
    return merge_config(engine, extra)


def _packing_engines(cfg: dict) -> dict[str, dict]:
    """Every packing variant in use -> an engine config it is settled with ("" for the top level's)."""
    out = {"": merge_config(cfg["engine"], {})}
    for scene in scenes(cfg):
        for kind in (None, "compliance", "fixed"):
            out.setdefault(packing_variant(cfg, scene, kind), scene_engine(cfg, scene, kind))
    for engine in study_model_engines(cfg).values():
        out.setdefault(engine_packing_variant(cfg, engine), engine)
    return out


def packing_config(cfg: dict, exit_width: float, seed: int, variant: str = "") -> dict:
    """Engine config for settling the packing shared by every run at this width, seed and packing variant."""
    return merge_config(_packing_engines(cfg)[variant], {"hopper": {"exit_width": float(exit_width)},
                                                   "run": {"seed": int(seed)}})


def chamber_packing(cfg: dict) -> str:
    """The packing the chamber schematic draws: its exit width, its first seed, its packing variant."""
    return packing_name(float(cfg["scenes"]["chamber"]["exit_width"]), scene_seeds(cfg, "chamber")[0],
                        packing_variant(cfg, "chamber"))


def packings(cfg: dict) -> dict[str, tuple[float, int, str]]:
    """Every packing the config needs: name -> (exit width, seed, packing variant)."""
    pk = {(p.exit_width, p.seed, p.packing_variant) for p in all_points(cfg)}
    if "chamber" in scenes(cfg):
        pk.add((float(cfg["scenes"]["chamber"]["exit_width"]), scene_seeds(cfg, "chamber")[0],
                packing_variant(cfg, "chamber")))
    acc = cfg.get("accuracy")  # the speed/accuracy study starts from the top level's packings
    if acc:
        pk.update((float(acc["exit_width"]), int(s), "") for s in acc["seeds"])
    study = cfg.get("scenes_study")  # the per-scene fidelity study: each model's packings at its probes' widths
    if study:
        widths = {float(p["exit_width"]) for p in study["probes"]}
        engines = study_model_engines(cfg)
        for name, engine in engines.items():
            v = engine_packing_variant(cfg, engine)
            pk.update((w, int(s), v) for w in widths for s in study_model_seeds(cfg, name))
        for p in study["probes"]:  # a probe's own extra seeds, per model
            for name, seeds in (p.get("seeds") or {}).items():
                if name in engines:
                    v = engine_packing_variant(cfg, engines[name])
                    pk.update((float(p["exit_width"]), int(s), v) for s in seeds)
    return {packing_name(*k): k for k in sorted(pk)}


# keys a scene's points set themselves: an override of them would be overwritten (and fork the runs)
POINT_KEYS = {"hopper": ("exit_width",), "driving": None, "run": ("seed", "exits", "transient_exits", "max_time",
                                                                  "clogs")}


def check_override(override, where: str, point_keys: bool = True) -> None:
    """An engine override is a mapping of sections to mappings, without the keys its points set."""
    if not isinstance(override, dict):
        raise ConfigError(f"{where}: must be a mapping of engine sections (got {override!r})")
    errs = []
    for sec, vals in override.items():
        if not isinstance(vals, dict):
            errs.append(f"{where}.{sec}: must be a mapping of keys (got {vals!r})")
            continue
        if point_keys and sec in POINT_KEYS:
            fixed = POINT_KEYS[sec]
            for k in vals if fixed is None else [k for k in vals if k in fixed]:
                errs.append(f"{where}.{sec}.{k}: set by each point of the scene (its exit widths, rates, g, seeds and "
                            "stop rules), not by an engine override")
    if errs:
        raise ConfigError("\n".join(errs))


SCENE_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")  # a scene's name prefixes its snapshot runs' file names


@dataclass(frozen=True)
class Reads:
    """What a scene's summary needs of its sweeps (declared with the summary, figures.registry): the drivings
    of its runs (each one there; empty: any), one parameter point, one run, and any further check of its own
    (``extra(cfg, scene)`` -> one line per breach)."""

    drivings: frozenset = frozenset()
    one_point: bool = False
    one_run: bool = False
    extra: Callable | None = None

    def breaches(self, cfg: dict, scene: str) -> list[str]:
        sc, where = cfg["scenes"][scene], f"scenes.{scene}"
        drivings = {sw["driving"] for sw in sc["sweeps"].values()}
        errs = []
        if self.drivings and drivings != set(self.drivings):
            errs.append(f"{where}.sweeps: its figure reads {' and '.join(sorted(self.drivings))} runs (got "
                        f"{' and '.join(sorted(drivings))})")
        if self.one_point:
            combos = {tuple(c.values()) for sw in sc["sweeps"].values() for c in sweep_combinations(sw)}
            if len(combos) != 1:
                errs.append(f"{where}.sweeps: its figure draws one point (got {len(combos)})")
        if self.one_run and len(scene_seeds(cfg, scene)) != 1:
            errs.append(f"{where}.seeds: its figure draws one run (give seeds: 1)")
        if self.extra is not None and not errs:
            errs += self.extra(cfg, scene)
        return errs


def _scene_contract(cfg: dict, scene: str, reads: Reads | None) -> list[str]:
    """What a scene needs of its sweeps, one line per breach: its seeds within the config's, and what its summary
    reads (``reads``, None: nothing declared)."""
    sc, where = cfg["scenes"][scene], f"scenes.{scene}"
    errs = []
    own = _first_n(sc.get("seeds"))
    if own is not None and own > len(cfg["seeds"]):
        errs.append(f"{where}.seeds = {own}: the config has only {len(cfg['seeds'])} seeds to take the first of")
    if sc.get("sweeps") and reads is not None:
        errs += reads.breaches(cfg, scene)
    return errs


def check_sweeps(cfg: dict, reads: dict) -> None:
    """Each sweep names its driving's axes and no other: every one of them (a value or a list) or ``points``
    listing them, not both (the schema has checked each value's type); each scene's sweeps are what its summary
    reads (``reads``: scene -> Reads, from figures.registry.scene_reads, required so that no caller skips
    them by omission; a scene absent there has no contract); scene names are file-name safe."""
    errs = [f"scenes.{s}: a scene's name is letters, digits and underscores, from a letter" for s in scenes(cfg)
            if not SCENE_NAME.fullmatch(s)]
    for scene in scenes(cfg):
        for name, sw in (cfg["scenes"][scene].get("sweeps") or {}).items():
            where, axes = f"scenes.{scene}.sweeps.{name}", DRIVING_AXES[sw["driving"]]
            given = [a for a in AXES if a in sw]
            wrong = [a for a in given if a not in axes]
            if wrong:
                errs.append(f"{where}: {', '.join(wrong)} is not an axis of {sw['driving']} runs (they take "
                            f"{', '.join(axes)})")
            if sw.get("points") is not None:
                if given:
                    errs.append(f"{where}: give either its axes ({', '.join(given)}) or its points, not both")
                for i, pt in enumerate(sw["points"]):
                    if sorted(pt) != sorted(axes):
                        errs.append(f"{where}.points[{i}]: each point gives exactly {', '.join(axes)} "
                                    f"(got {', '.join(pt) or 'nothing'})")
            elif missing := [a for a in axes if a not in sw]:
                errs.append(f"{where}: {sw['driving']} runs need {', '.join(missing)} (a value or a list), or "
                            "points")
    if errs:  # the contracts read the sweeps' combinations: only once every sweep is whole
        raise ConfigError("\n".join(errs))
    errs = [e for scene in scenes(cfg) for e in _scene_contract(cfg, scene, reads.get(scene))]
    if errs:
        raise ConfigError("\n".join(errs))


def validate_points(cfg: dict, reads: dict) -> None:
    """Validate each scene's sweeps (check_sweeps, with ``reads``), its engine override and every point's engine
    config now, before any job runs."""
    check_sweeps(cfg, reads)
    for scene in scenes(cfg):
        for kind in (None, "compliance", "fixed"):
            sec = cfg["scenes"][scene] if kind is None else cfg["scenes"][scene].get(kind) or {}
            if sec.get("engine") is None:
                continue
            where = f"scenes.{scene}.engine" if kind is None else f"scenes.{scene}.{kind}.engine"
            check_override(sec["engine"], where)
            try:
                load_params(scene_engine(cfg, scene, kind))
            except ConfigError as exc:
                lines = str(exc).splitlines()
                raise ConfigError("\n".join(f"{where}: {line}" for line in lines)) from None
    for p in all_points(cfg):
        try:
            load_params(engine_config(cfg, p))
        except ConfigError as exc:
            raise ConfigError(f"simulation point {p.name}: {exc}") from None
