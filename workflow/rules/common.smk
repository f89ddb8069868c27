# Config loading and validation, and the helpers that turn config into file lists.
# The logic lives in hopperflow.sweeps and hopperflow.figures.registry; this file only wires it to Snakemake.
import os
import shlex
import sys

from snakemake.utils import validate

from hopperflow import __version__ as ENGINE_VERSION
from hopperflow import sweeps, workflow_checks, workflow_config
from hopperflow.figures import registry
from hopperflow.params import ConfigError


def config_error(exc):
    """A bad config ends snakemake with one line per problem (exit status 2), before any job."""
    for line in str(exc).splitlines():
        print(f"hopperflow: {line}", file=sys.stderr)
    sys.exit(2)


try:  # numbers as users write them (1e-2), no repeated keys, one line per schema problem
    _checked = workflow_config.prepare(config, workflow.overwrite_configfiles or workflow.configfiles,
                                       workflow.source_path("../schemas/config.schema.yaml"))
except ConfigError as exc:
    config_error(exc)
config.clear()
config.update(_checked)
validate(config, schema="../schemas/config.schema.yaml")  # fills the schema's defaults
if config.get("accuracy"):  # imported only when configured: the study module loads the engine
    from hopperflow.studies import accuracy as ACCURACY
if config.get("scenes_study"):
    from hopperflow.studies import scenes as SCENES_STUDY
try:
    sweeps.validate_points(config, registry.scene_reads())
    workflow_checks.check_time_steps(config)
    if config.get("accuracy"):
        ACCURACY.validate(config)
    if config.get("scenes_study"):
        SCENES_STUDY.validate(config)
except ConfigError as exc:
    config_error(exc)
if config.get("calibration"):  # the clogging rows' law cases: their constants and truths, before any job
    from hopperflow.studies import calibration_clogging

    try:
        calibration_clogging.check(config["calibration"])
    except ValueError as exc:
        config_error(exc)

# each config (or stack of them) writes its own folders: results/<name>/, figures/<name>/ (workflow_config)
RESULTS, FIGDIR = workflow_config.output_folders(config, workflow.overwrite_configfiles or workflow.configfiles)
try:  # a configured data directory must exist and hold data before anything runs
    sweeps.experiment_inputs(config, RESULTS)
except (OSError, ValueError) as exc:
    config_error(exc)
# per-job logs and Snakemake benchmark files inside the config's results, beside the runs they record
LOGS, BENCH = os.path.join(RESULTS, "logs"), os.path.join(RESULTS, "benchmarks")
POINTS = {p.name: p for p in sweeps.all_points(config)}
# the paper's claims ledger needs every scene it reads: a config with a subset of them has no claims target
from hopperflow.analysis.claims import SUMMARIES as CLAIM_SUMMARIES

LEDGER = all(registry.SUMMARIES[s].configured(config) for s in CLAIM_SUMMARIES)
CLAIM_SUMMARIES = list(CLAIM_SUMMARIES)
# the family beyond the paper (hopperflow.analysis.claims_beyond), beside the ledger where the config has its scene
BEYOND_SUMMARIES = ["clogging"] if registry.SUMMARIES["clogging"].configured(config) else []
if not LEDGER and ((config.get("calibration") or {}).get("ledger") or {}).get("observed"):
    config_error(ConfigError("calibration.ledger.observed: the surrogate ledger at the observed skewness reads the "
                             f"claims ledger, which needs the {', '.join(CLAIM_SUMMARIES)} scenes"))
PACKINGS = sweeps.packings(config)  # name -> (exit width, seed, packing variant)


wildcard_constraints:
    point="(compliance|fixed)/[A-Za-z0-9_.+-]+",
    packing="w[0-9.]+_seed[0-9]+(_p[0-9a-f]{8})?",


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
    return sweeps.packing_config(config, *PACKINGS[wildcards.packing])


def point_packing(wildcards):
    return packing_file(POINTS[wildcards.point].packing)


def _invocation(target):
    """The snakemake command line this run was started with, as typed (what the ledger's files say made
    them); where the workflow was not started from that command line, the target and its config files."""
    exe = os.path.basename(sys.argv[0]) if sys.argv else ""
    if exe == "snakemake" or sys.argv[0].endswith(os.path.join("snakemake", "__main__.py")):
        return shlex.join(["snakemake", *sys.argv[1:]])
    files = workflow.overwrite_configfiles or workflow.configfiles
    return f"snakemake {target} --configfile " + " ".join(os.path.relpath(f) for f in files)
