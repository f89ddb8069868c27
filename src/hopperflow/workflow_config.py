"""The workflow config as Snakemake hands it over: numbers as users write them, strict files, one-line errors.

Snakemake reads ``--configfile`` files with PyYAML's YAML 1.1 rules, so
``rate: 1e-2`` arrives as the string "1e-2", and a key written twice
silently keeps the last value.  ``prepare`` (called by
workflow/rules/common.smk before anything is scheduled) re-reads every
config file with the package's own loader (yamlio.py), which refuses
repeated keys and empty files, turns the strings that YAML 1.2 reads as
numbers into numbers, and checks the result against the workflow's JSON
Schema, reporting each problem in one line that names its key (Snakemake's
own ``validate`` prints the whole schema).
"""

from __future__ import annotations

from . import yamlio
from .errors import ConfigError


def numbers_as_written(value):
    """``value`` with every string that YAML 1.2 reads as a float turned into that float (recursively)."""
    if isinstance(value, dict):
        return {k: numbers_as_written(v) for k, v in value.items()}
    if isinstance(value, list):
        return [numbers_as_written(v) for v in value]
    if isinstance(value, str) and yamlio.is_float_text(value.strip()):
        return float(yamlio.loads(value.strip()))
    return value


def check_files(paths) -> None:
    """Each config file parses strictly: YAML, not empty, no key written twice."""
    for path in paths:
        data = yamlio.load_file(path, "workflow config")
        if not isinstance(data, dict):
            raise ConfigError(f"workflow config {path}: must be a mapping of keys (engine, seeds, scenes, ...)")


def _where(error) -> str:
    return ".".join(str(k) if not isinstance(k, int) else f"[{k}]" for k in error.absolute_path).replace(".[", "[")


def schema_errors(config: dict, schema_path) -> list[str]:
    """One line per violation of the workflow's JSON Schema, each naming its key."""
    import jsonschema

    schema = yamlio.load_file(schema_path, "schema")
    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for e in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        where = _where(e) or "(top level)"
        msg = e.message if len(e.message) <= 200 else e.message[:200] + "..."
        lines.append(f"{where}: {msg}")
    return lines


def drop_nulls(config: dict) -> dict:
    """The config without the scenes and the top-level sections set to null: Snakemake merges every config file
    over the default one, mapping by mapping, so a config leaves a scene or a study out by naming it with no
    value (``scenes: {alpha: null}``, ``accuracy: null``)."""
    out = {k: v for k, v in config.items() if v is not None}
    scenes = out.get("scenes")
    if isinstance(scenes, dict):
        out["scenes"] = {k: v for k, v in scenes.items() if v is not None}
    return out


def prepare(config: dict, files, schema_path) -> dict:
    """The config with numbers as written and null scenes and sections dropped, checked; ``ConfigError`` (one line per
    problem) if it is not valid."""
    check_files(files)
    out = drop_nulls(numbers_as_written(config))
    errors = schema_errors(out, schema_path)
    if errors:
        raise ConfigError("\n".join(f"workflow config: {e}" for e in errors))
    return out


def config_name(files) -> str:
    """The name of a stack of config files: each file's name without ``.yaml``, joined by ``+`` in the order
    given (``config/paper.yaml config/studies/outlet5.yaml`` is ``paper+outlet5``)."""
    import re
    from pathlib import Path

    names = [Path(f).name.removesuffix(".yaml").removesuffix(".yml") for f in files]
    if not names:
        raise ConfigError("workflow config: no config file given (--configfile FILE)")
    for f, n in zip(files, names):  # the name is a folder in every job's paths and shell commands
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", n):
            raise ConfigError(f"workflow config {f}: its name {n!r} names the results folder, so it may hold only "
                              "letters, digits, '_', '.' and '-' (rename the file, or set results_dir and "
                              "figures_dir)")
    return "+".join(names)


def output_folders(config: dict, files) -> tuple[str, str]:
    """Where a config's results and figures go: ``results_dir`` and ``figures_dir`` where the config names
    them, else ``results/<name>`` and ``figures/<name>`` with the name of its stack of files (``config_name``),
    so that two configs, or a config and an overlay of it, never write the same file. A ``results_dir``
    given alone takes its figures to ``figures/<its last part>`` (and a ``figures_dir`` alone its results to
    ``results/<its last part>``), never the stack's own folders."""
    import os

    res, fig = config.get("results_dir"), config.get("figures_dir")
    if res and not fig:
        fig = f"figures/{os.path.basename(os.path.normpath(res))}"
    elif fig and not res:
        res = f"results/{os.path.basename(os.path.normpath(fig))}"
    elif not res:
        name = config_name(files)
        res, fig = f"results/{name}", f"figures/{name}"
    return os.path.normpath(res), os.path.normpath(fig)


def unsettled_warnings(folder) -> list[str]:
    """One warning line per packing file under ``folder`` that did not settle (its ``settled`` attribute 0),
    with its largest speed: what the workflow prints when it ends, so that it is not only in a job's log."""
    from pathlib import Path

    import xarray as xr

    from .params import load_params
    from .runfile import run_config

    out = []
    for f in sorted(Path(folder).rglob("*.nc")):
        try:
            ds = xr.open_dataset(f, engine="netcdf4")
        except (OSError, ValueError) as exc:  # the end of a run names the file rather than ending in a traceback
            out.append(f"hopperflow: warning: the packing {f} cannot be read ({type(exc).__name__}: {exc})")
            continue
        with ds:
            if int(ds.attrs.get("settled", 1)) == 0:
                p = load_params(run_config(ds))
                out.append(f"hopperflow: warning: the packing {f} did not settle: largest speed "
                           f"{float(ds.attrs.get('settle_max_speed', float('nan'))):.3g} above packing.v_settle = "
                           f"{p.packing.v_settle:g} at packing.max_time = {p.packing.max_time:g}")
    return out
