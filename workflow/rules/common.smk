# Config loading and validation, and the helpers that turn config into file lists.
# The logic lives in hopperflow.sweeps and hopperflow.figures.registry; this file only wires it to Snakemake.
from snakemake.utils import validate

from hopperflow import __version__ as ENGINE_VERSION
from hopperflow import sweeps
from hopperflow.figures import registry
from hopperflow.params import ConfigError


validate(config, schema="../schemas/config.schema.yaml")
if config.get("accuracy"):  # imported only when configured: the study module loads the engine
    from hopperflow.studies import accuracy as ACCURACY
try:
    sweeps.validate_points(config)
    if config.get("accuracy"):
        ACCURACY.validate(config)
except ConfigError as exc:
    raise ValueError(f"invalid workflow configuration: {exc}") from None

RESULTS = config["results_dir"]
try:  # a configured data directory must exist and hold data before anything runs
    sweeps.experiment_inputs(config, RESULTS)
except (OSError, ValueError) as exc:
    raise ValueError(f"invalid workflow configuration: {exc}") from None
FIGDIR = config["figures_dir"]
POINTS = {p.name: p for p in sweeps.all_points(config)}
PACKINGS = {sweeps.packing_name(w, s): (w, s) for w, s in sweeps.packings(config)}


wildcard_constraints:
    point="(compliance|fixed)/[A-Za-z0-9_.+-]+",
    packing="w[0-9.]+_seed[0-9]+",


def packing_file(name):
    return sweeps.packing_file(RESULTS, name)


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
