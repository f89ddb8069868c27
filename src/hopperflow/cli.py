"""The hopperflow command line.

    hopperflow simulate CONFIG.yaml -o run.nc [--packing packing.nc] [--set key=value ...] [--quiet]
    hopperflow pack CONFIG.yaml -o packing.nc [--set key=value ...]
    hopperflow validate CONFIG.yaml [--set key=value ...]    # print the full, validated config
    hopperflow summarize SUMMARY INPUT.nc ... -o summary.nc [--rate R --stiffness S] [--bootstrap N]
    hopperflow figure FIGURE summary.nc -o figure.pdf         # writes figure.png beside it
    hopperflow estimate-cost WORKFLOW_CONFIG.yaml [--benchmarks benchmarks/simulate --runs results/runs]
    hopperflow fit FILE [--bootstrap N] [--gof N]   # run .nc, exit-time CSV or trajectory CSV -> JSON
    hopperflow export RUN.nc -o OUT.csv [--tracks]  # a run as experiment data (exit times or trajectories)
    hopperflow study stability -o stability.nc [--csv stability.csv]   # measured dt limits
    hopperflow table STUDY STUDY.nc -o TABLE.md [--config CONFIG.yaml]  # a study's table as Markdown

Each command's own --help lists its options.
"""

from __future__ import annotations

import argparse
import functools
import sys

from .figures.registry import FIGURES, STUDIES, SUMMARIES, summary_options
from .params import ConfigError, load_params, parse_override

EXACT_OVER_LAGGED = 3.7  # python -m hopperflow.bench, N = 500: 185.7 / 50.8 µs (README)


def _command(sub, name: str, help: str, description: str = ""):
    """A subcommand whose --help starts with its one-line help, then the longer description."""
    return sub.add_parser(name, help=help, description=f"{help[0].upper()}{help[1:]}. {description}".strip())


def _fail(message: str, code: int = 2) -> int:
    print(f"hopperflow: {message}", file=sys.stderr)
    return code


def _config_errors(run):
    """A bad config is reported in one line (exit status 2), not as a traceback."""
    @functools.wraps(run)
    def wrapped(args) -> int:
        try:
            return run(args)
        except ConfigError as exc:
            return _fail(str(exc))
    return wrapped


def _engine_config_args(s):
    s.add_argument("config", help="YAML configuration (sections droplets, hopper, driving, ...)")
    s.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one key, e.g. driving.rate=1e-2")


def _params(args):
    overrides = dict(parse_override(s) for s in args.set or [])
    return load_params(args.config, overrides)


# ---- simulate, pack, validate: one engine config -------------------------------------
def _add_simulate(sub):
    s = _command(sub, "simulate", "run one simulation and write its NetCDF",
                 "Without --packing it first settles a packing with the exit blocked.")
    _engine_config_args(s)
    s.add_argument("-o", "--output", required=True, help="the run's NetCDF")
    s.add_argument("--packing", help="settled packing from 'hopperflow pack' (default: settle one now)")
    s.add_argument("--quiet", action="store_true", help="no progress bar")


@_config_errors
def _run_simulate(args) -> int:
    from .run import SimulationError, simulate

    p = _params(args)
    try:
        ds = simulate(p, args.output, packing=args.packing, quiet=args.quiet)
    except SimulationError as exc:
        return _fail(f"simulation failed: {exc}", 1)
    if not args.quiet:
        print(f"{args.output}: {ds.sizes['exit']} exits, stopped by {ds.attrs['stop_reason']} "
              f"at t = {float(ds.final_time):.6g}", file=sys.stderr)
    return 0


def _add_pack(sub):
    s = _command(sub, "pack", "settle N droplets with the exit blocked and write the packing")
    _engine_config_args(s)
    s.add_argument("-o", "--output", required=True, help="the packing's NetCDF")


@_config_errors
def _run_pack(args) -> int:
    from .output import write_atomic
    from .packing import make_packing, packing_dataset

    p = _params(args)
    write_atomic(packing_dataset(p, make_packing(p)), args.output)
    return 0


def _add_validate(sub):
    _engine_config_args(_command(sub, "validate", "validate a config and print it in full",
                                 "Every key is printed, defaults included."))


@_config_errors
def _run_validate(args) -> int:
    sys.stdout.write(_params(args).to_yaml())
    return 0


# ---- summarize, figure: the registry's summaries and figures --------------------------
def _add_summarize(sub):
    s = _command(sub, "summarize", "reduce runs (or a packing, or experiment data) to one summary NetCDF",
                 "Figures read these summaries; which figure reads which is in hopperflow.figures.registry.")
    s.add_argument("summary", choices=list(SUMMARIES), help="which summary")
    s.add_argument("inputs", nargs="+", help="run, packing or experiment files")
    s.add_argument("-o", "--output", required=True, help="the summary's NetCDF")
    for o in summary_options():
        users = ", ".join(name for name, x in SUMMARIES.items() if o in x.options)
        s.add_argument(f"--{o.name}", type=o.type, default=o.default, help=f"{users}: {o.help}")


def _run_summarize(args) -> int:
    from .output import write_atomic

    s = SUMMARIES[args.summary]
    if s.one_input and len(args.inputs) != 1:
        return _fail(f"{s.name} takes exactly one input file")
    options = {o.name: getattr(args, o.name) for o in s.options}
    if any(v is None for v in options.values()):
        return _fail(f"{s.name} needs " + " and ".join(f"--{o.name}" for o in s.options if o.required))
    write_atomic(s.summarize(args.inputs, **options), args.output)
    return 0


def _add_figure(sub):
    s = _command(sub, "figure", "draw one figure (PDF and PNG) from its summary",
                 "The PNG is written beside the PDF.")
    s.add_argument("figure", choices=list(FIGURES), help="which figure")
    s.add_argument("summary", help="its summary or study output (NetCDF)")
    s.add_argument("-o", "--output", required=True, help="the PDF")


def _run_figure(args) -> int:
    import xarray as xr

    from .figures import draw
    from .figures.common import save

    save(draw(args.figure, xr.load_dataset(args.summary, engine="netcdf4")), args.output)
    return 0


# ---- estimate-cost ----------------------------------------------------------------------
def _add_estimate_cost(sub):
    s = _command(sub, "estimate-cost", "core-hours of a workflow config, from measured benchmark files")
    s.add_argument("workflow_config", help="a workflow config (config/*.yaml)")
    s.add_argument("--benchmarks", default="benchmarks/simulate", help="Snakemake benchmark files of runs")
    s.add_argument("--runs", default="results/runs", help="the runs those benchmarks measured")
    s.add_argument("--viscous-factor", type=float, default=None,
                   help="cost ratio of the config's viscous scheme to the measured one (default: 1, or the "
                        "benchmark's exact/lagged ratio 3.7 when they differ)")


def _run_estimate_cost(args) -> int:
    import yaml

    from .cost import (
        estimate,
        measured_cost_by_point,
        measured_cost_per_droplet_exit,
        measured_cost_per_droplet_step,
        measured_runs,
    )

    with open(args.workflow_config) as f:
        cfg = yaml.safe_load(f)
    runs = measured_runs(args.benchmarks, args.runs)
    c, n, scheme = measured_cost_per_droplet_step(args.benchmarks, args.runs, runs)
    want = cfg.get("engine", {}).get("integrator", {}).get("viscous", "exact")
    factor = args.viscous_factor
    if factor is None:
        factor = 1.0 if want == scheme else (EXACT_OVER_LAGGED if want == "exact" else 1 / EXACT_OVER_LAGGED)
    per_exit = measured_cost_per_droplet_exit(runs)
    est = estimate(cfg, c, factor, per_exit, measured_cost_by_point(runs))
    print(f"measured: {c * 1e6:.3f} core-microseconds per droplet-step (median of {n} runs, viscous {scheme})")
    if per_exit:
        print("measured, fast-forward compliance runs: core-microseconds per droplet-exit "
              + ", ".join(f"{e * 1e6:.0f} at r = {r:g}" for r, e in per_exit.items()))
    print(f"{args.workflow_config}: {est['runs']} runs, about {est['core_hours']:.3g} core-hours "
          f"(viscous {want}, factor {factor:g}); largest runs:")
    for name, s in est["largest"]:
        print(f"  {name}: {s / 3600:.3g} core-hours")
    if est["measured_points"]:
        print(f"  {est['measured_points']} of {est['runs']} runs costed at the measured CPU of the same point "
              "(any seed)")
    if est["measured_points"] < est["runs"] and cfg.get("engine", {}).get("fastforward", {}).get("enabled"):
        print("  fastforward.enabled: compliance runs costed per exit" if per_exit else
              "  fastforward.enabled: no measured fast-forward compliance runs, so compliance runs are costed at "
              "fixed step, an upper bound")
        print("  fixed-g runs are costed at fixed step up to max_time, an upper bound")
    return 0


# ---- fit, export: experiment data ----------------------------------------------------------
def _add_fit(sub):
    s = _command(sub, "fit", "fit the exit intervals of one experiment; print JSON")
    s.add_argument("file", help="hopperflow run (.nc), CSV with column exit_time (s), or trackpy trajectories")
    s.add_argument("--bootstrap", type=int, default=100, help="resamples for the uncertainty of alpha (0: none)")
    s.add_argument("--gof", type=int, default=100, help="synthetic sets for the goodness-of-fit p-value (0: none)")
    s.add_argument("--max-candidates", type=int, default=1000, help="x_min candidates scanned")
    s.add_argument("--seed", type=int, default=0, help="seed of the resampling")


def _jsonable(v):
    import math

    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if hasattr(v, "item"):
        return _jsonable(v.item())
    return v


def _run_fit(args) -> int:
    import json

    import numpy as np

    from .analysis import fit_intervals, intervals
    from .experiments import DataError, load_experiment

    try:
        ex = load_experiment(args.file)
    except DataError as exc:
        return _fail(str(exc))
    res = fit_intervals(intervals(ex.exit_times), rng=np.random.default_rng(args.seed), bootstrap=args.bootstrap,
                        gof=args.gof, max_candidates=args.max_candidates)
    out = {"file": str(args.file), "id": ex.id, "source": ex.source, "n_exits": int(ex.exit_times.size),
           "flux": ex.flux, "phi": ex.phi, **res}
    print(json.dumps(_jsonable(out), indent=2))
    return 0


def _add_export(sub):
    s = _command(sub, "export", "write a run as experiment data: exit-time CSV or trajectories, with sidecar")
    s.add_argument("run", help="a hopperflow run (.nc)")
    s.add_argument("-o", "--output", required=True, help="the CSV")
    s.add_argument("--tracks", action="store_true", help="trajectories from the run's snapshots")
    s.add_argument("--id", help="experiment id for the sidecar")


def _run_export(args) -> int:
    from .experiments import DataError, export_exit_times, export_tracks

    try:
        (export_tracks if args.tracks else export_exit_times)(args.run, args.output, args.id)
    except DataError as exc:
        return _fail(str(exc))
    return 0


# ---- study, table: the numerical studies ------------------------------------------------------
def _add_study(sub):
    s = _command(sub, "study", "numerical studies: stability (largest stable dt, measured); accuracy "
                               "(speed versus accuracy: accuracy-window, accuracy-config, accuracy-table)")
    s.add_argument("name", choices=["stability", "accuracy-window", "accuracy-config", "accuracy-table"])
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--csv", help="also write the table as CSV")
    s.add_argument("--config", help="accuracy: the workflow config (YAML)")
    s.add_argument("--scene", help="accuracy: r<rate> or g<g>")
    s.add_argument("--seed", type=int)
    s.add_argument("--candidate", help="accuracy-config: candidate name")
    s.add_argument("--packing", help="accuracy-window: the packing to start from")
    s.add_argument("--windows", nargs="*", default=[], help="accuracy-table: the window files")
    s.add_argument("--results", help="accuracy-table: the results directory")
    s.add_argument("--benchmarks", help="accuracy-table: the benchmark directory")


def _run_study(args) -> int:
    from pathlib import Path

    import yaml

    from .output import write_atomic

    if args.name == "stability":
        from .studies import stability

        ds = stability.run_study()
        write_atomic(ds, args.output)
        if args.csv:
            Path(args.csv).write_text(stability.to_table(ds))
        return 0
    from .studies import accuracy

    cfg = yaml.safe_load(Path(args.config).read_text())
    if args.name == "accuracy-window":
        write_atomic(accuracy.divergence(cfg, args.scene, args.seed, args.packing), args.output)
    elif args.name == "accuracy-config":
        out = accuracy.run_config(cfg, args.scene, args.candidate, args.seed)
        Path(args.output).write_text(yaml.safe_dump(out, sort_keys=True))
    else:
        import xarray as xr

        div = [xr.load_dataset(f, engine="netcdf4") for f in args.windows]
        stat = accuracy.statistical_table(cfg, args.results, args.benchmarks)
        accuracy.write_outputs(accuracy.combine(div, stat), args.output, args.csv or args.output + ".csv")
    return 0


def _add_table(sub):
    s = _command(sub, "table", "write a study's results as Markdown tables (snakemake docs: docs/generated/)",
                 "The file states the command and the config that produced it.")
    s.add_argument("study", choices=list(STUDIES), help="which study")
    s.add_argument("input", help="the study's output (results/studies/<study>.nc)")
    s.add_argument("-o", "--output", required=True, help="the Markdown file")
    s.add_argument("--config", help="the config the study ran with (YAML), quoted in the file")
    s.add_argument("--command", default="hopperflow table", help="the command that made the file, quoted in it")


def _run_table(args) -> int:
    from . import tables

    tables.write(args.study, args.input, args.output, args.config, args.command)
    return 0


# subcommand -> (add its parser, run it), in the order --help lists them
COMMANDS = {
    "simulate": (_add_simulate, _run_simulate),
    "pack": (_add_pack, _run_pack),
    "validate": (_add_validate, _run_validate),
    "summarize": (_add_summarize, _run_summarize),
    "figure": (_add_figure, _run_figure),
    "estimate-cost": (_add_estimate_cost, _run_estimate_cost),
    "fit": (_add_fit, _run_fit),
    "export": (_add_export, _run_export),
    "study": (_add_study, _run_study),
    "table": (_add_table, _run_table),
}


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="hopperflow", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    for add, _ in COMMANDS.values():
        add(sub)
    return ap


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    return COMMANDS[args.cmd][1](args)


if __name__ == "__main__":
    sys.exit(main())
