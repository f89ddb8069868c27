"""From the workflow's configuration to simulation points, file names and engine configs.

The workflow config (config/*.yaml) has an ``engine`` section (hopperflow's
own parameter format, shared by every run), ``seeds``, the stop rules of
the ``compliance`` and ``fixed`` runs, and one entry per scene (figure)
naming the parameter points it needs.  Every point becomes one simulation
job writing one NetCDF; a point shared by several scenes (same exit width,
r, s or g, seed) has one file and runs once.  Scenes that must store more
than exits and g samples (snapshots) get their own, tagged, points.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

from .params import ConfigError, load_params

# the scenes whose figures read simulation runs (scene_points); which figures read them is in figures/registry.py
RUN_SCENES = ("simpic", "intervala", "gravtime", "simpdf", "gravity", "alpha")


def experiment_points(cfg: dict) -> list[Point]:
    """Default data of the experimental figures: every compliance run of the sweeps, one experiment each."""
    pts = {p for f in ("gravity", "alpha") for p in scene_points(cfg, f) if p.kind == "compliance"}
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

    @property
    def name(self) -> str:
        pre = f"{self.tag}_" if self.tag else ""
        if self.kind == "compliance":
            return f"compliance/{pre}w{self.exit_width:g}_r{self.rate:g}_s{self.stiffness:g}_seed{self.seed}"
        return f"fixed/{pre}w{self.exit_width:g}_g{self.g:g}_seed{self.seed}"

    @property
    def packing(self) -> str:
        return packing_name(self.exit_width, self.seed)


def packing_name(exit_width: float, seed: int) -> str:
    return f"w{exit_width:g}_seed{seed}"


def run_file(results_dir: str, point: Point) -> str:
    return f"{results_dir}/runs/{point.name}.nc"


def packing_file(results_dir: str, name: str) -> str:
    return f"{results_dir}/packings/{name}.nc"


def _merge(base: dict, extra: dict) -> dict:
    """base updated section by section with extra, with every key sorted.

    Sorting makes the result independent of the order keys were written in
    the config file, so a reordered (but equal) config reruns nothing:
    Snakemake compares job parameters by their printed form.
    """
    out = copy.deepcopy(base)
    for sec, vals in extra.items():
        out.setdefault(sec, {}).update(vals)
    return {sec: dict(sorted(vals.items())) for sec, vals in sorted(out.items())}


def _compliance(w, r, s, seeds, tag=""):
    return [Point("compliance", float(w), int(k), rate=float(r), stiffness=float(s), tag=tag) for k in seeds]


def _fixed(w, g, seeds):
    return [Point("fixed", float(w), int(k), g=float(g)) for k in seeds]


def scene_points(cfg: dict, figure: str) -> list[Point]:
    """The simulation points one figure reads (none for the chamber schematic)."""
    sc = cfg["scenes"][figure]
    seeds = cfg["seeds"]
    if figure == "simpic" or figure == "intervala":
        return _compliance(sc["exit_width"], sc["rate"], sc["stiffness"], seeds[:1], tag=figure)
    if figure in ("gravtime", "simpdf"):
        pts = []
        for r in sc["rates"]:
            pts += _compliance(sc["exit_width"], r, sc["stiffness"], seeds[:1] if figure == "gravtime" else seeds)
        return pts
    if figure == "gravity":
        pts = []
        for w in sc["exit_widths"]:
            for r in sc["rates"]:
                pts += _compliance(w, r, sc["stiffness"], seeds)
            for g in sc["g"]:
                pts += _fixed(w, g, seeds)
        return pts
    if figure == "alpha":
        pts = []
        for w in sc["exit_widths"]:
            for r in sc["rates"]:
                pts += _compliance(w, r, sc["stiffness"], seeds)
            for s in sc["stiffnesses"]:
                pts += _compliance(w, sc["rate"], s, seeds)
        return sorted(set(pts))
    if figure == "chamber":
        return []
    raise KeyError(figure)


def all_points(cfg: dict) -> list[Point]:
    pts = set()
    for scene in RUN_SCENES:
        pts.update(scene_points(cfg, scene))
    return sorted(pts)


def engine_config(cfg: dict, point: Point) -> dict:
    """The full engine config (nested dict) of one simulation point."""
    stop = cfg[point.kind]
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
    if point.tag == "simpic":
        extra["run"]["transient_snapshots"] = 1
    elif point.tag == "intervala":
        sc = cfg["scenes"]["intervala"]
        extra["run"]["transient_snapshots"] = sc["snapshots"]
        extra["run"]["transient_snapshot_dt"] = sc["snapshot_dt"]
    return _merge(cfg["engine"], extra)


def packing_config(cfg: dict, exit_width: float, seed: int) -> dict:
    """Engine config for settling the packing shared by every run at this width and seed."""
    return _merge(cfg["engine"], {"hopper": {"exit_width": float(exit_width)}, "run": {"seed": int(seed)}})


def packings(cfg: dict) -> list[tuple[float, int]]:
    pk = {(p.exit_width, p.seed) for p in all_points(cfg)}
    pk.add((float(cfg["scenes"]["chamber"]["exit_width"]), int(cfg["seeds"][0])))
    acc = cfg.get("accuracy")  # the speed/accuracy study starts from the same packings
    if acc:
        pk.update((float(acc["exit_width"]), int(s)) for s in acc["seeds"])
    return sorted(pk)


def validate_points(cfg: dict) -> None:
    """Validate every point's engine config now, before any job runs."""
    for p in all_points(cfg):
        try:
            load_params(engine_config(cfg, p))
        except ConfigError as exc:
            raise ConfigError(f"simulation point {p.name}: {exc}") from None
