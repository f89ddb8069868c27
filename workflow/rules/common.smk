# Config loading and validation, and the helpers that turn config into file lists.
# The logic lives in hopperflow.sweeps; this file only wires it to Snakemake.
import yaml
from snakemake.utils import validate

from hopperflow import __version__ as ENGINE_VERSION
from hopperflow import sweeps
from hopperflow.params import ConfigError


validate(config, schema="../schemas/config.schema.yaml")
try:
    sweeps.validate_points(config)
except ConfigError as exc:
    raise ValueError(f"invalid workflow configuration: {exc}") from None

RESULTS = config["results_dir"]
try:  # a configured data directory must exist and hold data before anything runs
    sweeps.experiment_inputs(config, RESULTS)
except (OSError, ValueError) as exc:
    raise ValueError(f"invalid workflow configuration: {exc}") from None
FIGDIR = config["figures_dir"]
FIGURES = list(sweeps.ALL_FIGURES)
POINTS = {p.name: p for p in sweeps.all_points(config)}
PACKINGS = {sweeps.packing_name(w, s): (w, s) for w, s in sweeps.packings(config)}


wildcard_constraints:
    point="(compliance|fixed)/[A-Za-z0-9_.+-]+",
    packing="w[0-9.]+_seed[0-9]+",
    figure="|".join(sweeps.SIM_FIGURES),


def run_file(p):
    return f"{RESULTS}/runs/{p.name}.nc"


def run_files(figure):
    return [run_file(p) for p in sweeps.scene_points(config, figure)]


def packing_file(name):
    return f"{RESULTS}/packings/{name}.nc"


def figure_files(figures):
    return [f"{FIGDIR}/{f}.pdf" for f in figures] + [f"{FIGDIR}/{f}.png" for f in figures]


def point_config(wildcards):
    return sweeps.engine_config(config, POINTS[wildcards.point])


def accuracy_packing(seed):
    """The packing a speed/accuracy study run starts from (config section accuracy)."""
    return packing_file(sweeps.packing_name(float(config["accuracy"]["exit_width"]), int(seed)))


def packing_config(wildcards):
    w, s = PACKINGS[wildcards.packing]
    return sweeps.packing_config(config, w, s)


def point_packing(wildcards):
    return packing_file(POINTS[wildcards.point].packing)


def experiment_files(wildcards):
    return sweeps.experiment_inputs(config, RESULTS)


def chamber_packing(wildcards):
    return packing_file(sweeps.packing_name(config["scenes"]["chamber"]["exit_width"], config["seeds"][0]))
