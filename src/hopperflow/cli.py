"""The hopperflow command line.

    hopperflow simulate CONFIG.yaml -o run.nc [--packing packing.nc] [--set key=value ...] [--quiet]
    hopperflow pack CONFIG.yaml -o packing.nc [--set key=value ...]
    hopperflow validate CONFIG.yaml [--set key=value ...]    # print the full, validated config
    hopperflow summarize SUMMARY INPUT.nc ... -o summary.nc [--rate R --stiffness S] [--bootstrap N]
    hopperflow figure FIGURE summary.nc -o figure.pdf         # writes figure.png beside it
    hopperflow show RUN.nc [-o run.pdf] [--snapshot K]       # one run on one page (and the PNG)
    hopperflow estimate-cost WORKFLOW_CONFIG.yaml [--results results/config]
    hopperflow fit FILE [--bootstrap N] [--gof N]   # run .nc, exit-time CSV or trajectory CSV -> JSON
    hopperflow export RUN.nc -o OUT.csv [--tracks]  # a run as experiment data (exit times or trajectories)
    hopperflow study stability -o stability.nc [--csv stability.csv]   # measured dt limits
    hopperflow table STUDY STUDY.nc -o TABLE.md [--config CONFIG.yaml]  # a study's table as Markdown
    hopperflow claims SUMMARY.nc ... -o claims.csv [--markdown claims.md] [--figure claims.pdf]  # the paper's claims
    hopperflow observables [--p-clog gravity.nc] [-o page.md]  # every observable's definition; P_clog old vs new

Each command's own --help lists its options.  Exit status: 0 done, 2 bad
input (one line per problem, before any work), 1 a failed run or write,
130 interrupted by Ctrl-C, 143 by SIGTERM (a checkpoint is written first:
the same command resumes).  --debug shows the traceback of an unexpected
error.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import __version__, preflight
from .errors import ConfigError, DataError, Interrupted, OutputError
from .figures.registry import FIGURES, STUDIES, SUMMARIES, Summary, summary_options
from .params import load_params, parse_override

EXIT_BAD_INPUT, EXIT_FAILED, EXIT_SIGNAL_BASE = 2, 1, 128


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors in one line (exit status 2)."""

    def error(self, message):
        print(f"{self.prog}: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


def _command(sub, name: str, help: str, description: str = ""):
    """A subcommand whose --help starts with its one-line help, then the longer description."""
    return sub.add_parser(name, help=help, description=f"{help[0].upper()}{help[1:]}. {description}".strip())


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> int:
    for line in str(message).splitlines() or [""]:
        print(f"hopperflow: {line}", file=sys.stderr)
    return code


def _warn_all(warnings):
    from .progress import warn

    for w in warnings:
        warn(w)


def _engine_config_args(s):
    s.add_argument("config", help="YAML configuration (sections droplets, hopper, driving, ...)")
    s.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one key, e.g. driving.rate=1e-2")


def _params(args):
    """The engine config of validate, pack and simulate, checked whole before any work: its keys, and its time
    step against the stability limit of the smallest droplet it can draw (the packing's own radii are checked
    again when the run starts)."""
    from .stability import check_dt

    overrides = dict(parse_override(s) for s in args.set or [])
    p = load_params(args.config, overrides)
    check_dt(p, ())
    return p


# ---- simulate, pack, validate: one engine config -------------------------------------
def _add_simulate(sub):
    s = _command(sub, "simulate", "run one simulation and write its NetCDF",
                 "Without --packing it first settles a packing with the exit blocked.")
    _engine_config_args(s)
    s.add_argument("-o", "--output", required=True, help="the run's NetCDF")
    s.add_argument("--packing", help="settled packing from 'hopperflow pack' (default: settle one now)")
    s.add_argument("--quiet", action="store_true", help="no progress bar")


def _run_simulate(args) -> int:
    from .run import simulate

    p = _params(args)
    _warn_all(preflight.size_check(p))
    ds = simulate(p, args.output, packing=args.packing, quiet=args.quiet)  # checks its paths before any work
    if not args.quiet:
        print(f"{args.output}: {ds.sizes['exit']} exits, stopped by {ds.attrs['stop_reason']} "
              f"at t = {float(ds.final_time):.6g}", file=sys.stderr)
    return 0


def _add_pack(sub):
    s = _command(sub, "pack", "settle N droplets with the exit blocked and write the packing")
    _engine_config_args(s)
    s.add_argument("-o", "--output", required=True, help="the packing's NetCDF")
    s.add_argument("--quiet", action="store_true", help="no progress bar")


def _run_pack(args) -> int:
    from .interrupts import StopRequests
    from .output import write_atomic
    from .packing import make_packing, packing_dataset
    from .progress import PackingProgress, announce_compilation, warn

    p = _params(args)
    preflight.output_path(args.output)
    _warn_all(preflight.size_check(p))
    announce_compilation(args.quiet)
    shown = PackingProgress(p, args.quiet)
    with StopRequests() as stop:
        def on_chunk(eng):
            shown(eng)
            stop.check("stopped while settling: no packing written")

        try:
            pk = make_packing(p, on_chunk)
        finally:
            shown.close()
    write_atomic(packing_dataset(p, pk), args.output, "packing")
    if not pk["settled"]:
        warn(f"{args.output}: the packing did NOT settle: largest speed {pk['settle_speed']:.3g} > packing.v_settle "
             f"= {p.packing.v_settle:g} at packing.max_time = {p.packing.max_time:g} (the file says settled = 0; "
             "raise packing.max_time)")
    elif not args.quiet:
        print(f"{args.output}: {p.droplets.n} droplets settled at t = {pk['settle_time']:.6g}", file=sys.stderr)
    return 0


def _add_validate(sub):
    _engine_config_args(_command(sub, "validate", "validate a config and print it in full",
                                 "Every key is printed, defaults included."))


def _run_validate(args) -> int:
    p = _params(args)
    _warn_all(preflight.size_check(p))
    sys.stdout.write(p.to_yaml())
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
        return _fail(f"{s.name} needs " + " and ".join(f"--{o.name}" for o in s.options if options[o.name] is None))
    for f in args.inputs:
        if s.input_kind:
            preflight.input_file(f, s.input_kind, f"{s.name} input")
        elif not os.path.isfile(f):
            return _fail(f"{s.name} input {f} does not exist or is not a file")
    preflight.output_path(args.output)
    write_atomic(s.summarize(args.inputs, **options), args.output, "summary")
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

    fig = FIGURES[args.figure]
    if isinstance(fig.reads, Summary):
        preflight.input_file(args.summary, "summary", f"figure {fig.name}: its summary")
    elif preflight.netcdf_title(preflight.existing_file(args.summary, f"figure {fig.name}: study output")) is None:
        return _fail(f"figure {fig.name}: {args.summary} is not a NetCDF file (expected the study's output)")
    preflight.output_path(args.output)
    ds = xr.load_dataset(args.summary, engine="netcdf4")
    made_from = ds.attrs.get("figure")  # a summary names the summary it is
    if isinstance(fig.reads, Summary) and made_from and made_from != fig.reads.name:
        return _fail(f"figure {fig.name}: {args.summary} is the {made_from} summary; {fig.name} reads the "
                     f"{fig.reads.name} summary ({fig.reads.path}, hopperflow summarize {fig.reads.name} ...)")
    try:
        figure = draw(args.figure, ds)
    except (KeyError, AttributeError, IndexError) as exc:
        made_by = (f"hopperflow summarize {fig.reads.name} ..." if isinstance(fig.reads, Summary)
                   else f"snakemake study_{fig.reads.name}")
        raise DataError(f"figure {fig.name} cannot be drawn from {args.summary} ({type(exc).__name__}: {exc}): "
                        f"it reads {fig.reads.path} ({made_by})") from None
    save(figure, args.output)
    return 0


# ---- show: one run on one page ---------------------------------------------------------
def _add_show(sub):
    s = _command(sub, "show", "one run on one page: g(t) or the exit rate, exits, P(Delta t) with its fit, a snapshot",
                 "Writes a PDF and the PNG beside it (default: RUN.pdf beside the run file).")
    s.add_argument("run", help="a run file (hopperflow simulate's output)")
    s.add_argument("-o", "--output", help="the PDF (default: the run file's name with .pdf)")
    s.add_argument("--snapshot", type=int, default=-1, help="which snapshot to draw (default -1: the last)")


def _run_show(args) -> int:
    from pathlib import Path

    from .figures.common import save
    from .figures.show import draw
    from .quicklook import summarize_run

    preflight.input_file(args.run, "run", "show input")
    out = Path(args.output) if args.output else Path(args.run).with_suffix(".pdf")
    preflight.output_path(out)
    for f in save(draw(summarize_run(args.run, args.snapshot)), out):
        print(f)
    return 0


# ---- estimate-cost ----------------------------------------------------------------------
def _add_estimate_cost(sub):
    s = _command(sub, "estimate-cost", "core-hours of a workflow config, from measured benchmark files")
    s.add_argument("workflow_config", help="a workflow config (config/*.yaml)")
    s.add_argument("--results", action="append",
                   help="a workflow results folder whose finished runs calibrate the estimate (default: the "
                        "default config's, results/config); give it again to pool several")
    s.add_argument("--benchmarks",
                   help="Snakemake benchmark files of runs, instead of a results folder's benchmarks/simulate")
    s.add_argument("--runs", help="the runs those benchmarks measured, instead of a results folder's runs")
    s.add_argument("--by-group", action="store_true",
                   help="the estimate per job group (scene; gravity's fixed-g runs apart)")
    s.add_argument("--measured", metavar="RESULTS",
                   help="with --by-group: beside each group the CPU measured in this results folder's benchmark "
                        "files (the config's own run, finished or under way), the estimate of those same runs, "
                        "and their ratio")
    s.add_argument("--viscous-factor", type=float, default=None,
                   help="exact/lagged cost ratio, for an engine kind measured only with the other viscous scheme "
                        "(default: 3.7, the step benchmark's)")


def _run_estimate_cost(args) -> int:
    from .cost_report import report

    return report(args)  # its refusals are ConfigErrors: one line, exit status 2 (main)


# ---- fit, export: experiment data ----------------------------------------------------------
def _add_fit(sub):
    s = _command(sub, "fit", "fit the exit intervals of one experiment; print JSON")
    s.add_argument("file", help="hopperflow run (.nc), CSV with column exit_time (s), or trackpy trajectories")
    s.add_argument("--bootstrap", type=int, default=100, help="resamples for the uncertainty of alpha (0: none)")
    s.add_argument("--gof", type=int, default=100, help="synthetic sets for the goodness-of-fit p-value (0: none)")
    s.add_argument("--max-candidates", type=int, default=1000, help="x_min candidates scanned")
    s.add_argument("--seed", type=int, default=0, help="seed of the resampling")


def _run_fit(args) -> int:
    import json

    from .analysis import fit_report, progress_bars
    from .experiments import load_experiment

    path = preflight.existing_file(args.file, "fit input")
    if path.suffix == ".nc":
        preflight.input_file(path, "run", "fit input")
    ex = load_experiment(path)
    about = {"file": str(args.file), "id": ex.id, "source": ex.source, "time_units": ex.time_units,
             "flux": ex.flux, "phi": ex.phi}
    with progress_bars(disable=not sys.stderr.isatty()) as progress:
        out = fit_report(ex.exit_times, bootstrap=args.bootstrap, gof=args.gof, max_candidates=args.max_candidates,
                         seed=args.seed, progress=progress, about=about, exit_intervals=ex.intervals)
    print(json.dumps(out, indent=2, allow_nan=False))
    return 0


def _add_export(sub):
    s = _command(sub, "export", "write a run as experiment data: exit-time CSV or trajectories, with sidecar")
    s.add_argument("run", help="a hopperflow run (.nc)")
    s.add_argument("-o", "--output", required=True, help="the CSV")
    s.add_argument("--tracks", action="store_true", help="trajectories from the run's snapshots")
    s.add_argument("--id", help="experiment id for the sidecar")


def _run_export(args) -> int:
    from .experiments import export_exit_times, export_tracks

    preflight.input_file(args.run, "run", "export input")
    preflight.output_path(args.output)
    (export_tracks if args.tracks else export_exit_times)(args.run, args.output, args.id)
    return 0


# ---- study, table: the numerical studies ------------------------------------------------------
def _run_calibration(args) -> int:
    from . import yamlio
    from .output import write_text_atomic
    from .studies import calibration

    if args.config is None:
        return _fail("study calibration needs --config (a workflow config with a calibration: section)")
    cfg = yamlio.load_file(args.config, "workflow config")
    if not isinstance(cfg, dict) or not isinstance(cfg.get("calibration"), dict):
        return _fail(f"{args.config}: no calibration: section (config/paper.yaml has one)")
    from .studies.calibration_clogging import check as check_clogging_rows

    try:
        check_clogging_rows(cfg["calibration"])
    except ValueError as exc:
        return _fail(f"{args.config}: {exc}")
    skews = None
    if args.claims:
        try:
            skews = calibration.claims_skewness(preflight.existing_file(args.claims, "claims CSV").read_text())
        except ValueError as exc:
            return _fail(f"{args.claims}: {exc}")
    elif cfg["calibration"].get("ledger", {}).get("observed"):
        return _fail(f"{args.config}: calibration.ledger.observed needs --claims (the real ledger's CSV, "
                     "results/<config>/claims.csv)")
    rows = calibration.run_study(cfg["calibration"], skews)
    write_text_atomic(calibration.to_csv(rows), args.output)
    if args.markdown:
        write_text_atomic(calibration.to_markdown(rows, args.command), args.markdown)
    return 0


def _add_study(sub):
    s = _command(sub, "study", "numerical studies: stability (largest stable dt, measured); accuracy "
                               "(speed versus accuracy: accuracy-window, accuracy-config, accuracy-table); "
                               "calibration (the interval methods' measured miss rates)")
    s.add_argument("name", choices=["stability", "accuracy-window", "accuracy-config", "accuracy-table",
                                    "calibration"])
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--csv", help="also write the table as CSV")
    s.add_argument("--config", help="accuracy: the workflow config (YAML)")
    s.add_argument("--scene", help="accuracy: r<rate> or g<g>")
    s.add_argument("--seed", type=int)
    s.add_argument("--candidate", help="accuracy-config: candidate name")
    s.add_argument("--claims", help="calibration: the real ledger's CSV, for the surrogate ledger at the observed "
                                    "skewness (calibration.ledger.observed)")
    s.add_argument("--packing", help="accuracy-window: the packing to start from")
    s.add_argument("--windows", nargs="*", default=[], help="accuracy-table: the window files")
    s.add_argument("--results", help="accuracy-table: the results directory")
    s.add_argument("--benchmarks", help="accuracy-table: the benchmark directory")
    s.add_argument("--markdown", help="calibration: also write the table as Markdown")
    s.add_argument("--command", default="hopperflow study calibration", help="calibration: the command to state")


def _run_study(args) -> int:
    from pathlib import Path

    import yaml

    from . import yamlio
    from .output import write_atomic, write_text_atomic

    preflight.output_path(args.output)
    if args.csv:
        preflight.output_path(args.csv)
    if args.name == "stability":
        from .studies import stability

        ds = stability.run_study()
        write_atomic(ds, args.output)
        if args.csv:
            write_text_atomic(stability.to_table(ds), args.csv)
        return 0
    if args.name == "calibration":
        return _run_calibration(args)
    from .studies import accuracy

    need = {"accuracy-window": ("config", "scene", "seed", "packing"), "accuracy-config": ("config", "scene", "seed",
                                                                                        "candidate"),
            "accuracy-table": ("config", "results", "benchmarks")}[args.name]
    missing = [f"--{k}" for k in need if getattr(args, k) is None]
    if missing:
        return _fail(f"study {args.name} needs {', '.join(missing)}")
    cfg = yamlio.load_file(args.config, "workflow config")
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
    s.add_argument("input", help="the study's output (results/<config>/studies/<study>.nc)")
    s.add_argument("-o", "--output", required=True, help="the Markdown file")
    s.add_argument("--config", help="the config the study ran with (YAML), quoted in the file")
    s.add_argument("--command", default="hopperflow table", help="the command that made the file, quoted in it")


def _run_table(args) -> int:
    from . import tables

    what = f"{args.study} study output"
    title = preflight.netcdf_title(preflight.existing_file(args.input, what))
    if title is None:
        return _fail(f"{what} {args.input} is not a NetCDF file (expected results/<config>/studies/{args.study}.nc)")
    if args.config:
        preflight.existing_file(args.config, f"{args.study} study config")
    preflight.output_path(args.output)
    if title.startswith("hopperflow") and "study" not in title:  # a run, a packing, a figure's summary
        return _fail(f"{args.input} is a {title.removeprefix('hopperflow ')} file, not the {what} "
                     f"(results/<config>/studies/{args.study}.nc, snakemake study_{args.study})")
    try:
        tables.write(args.study, args.input, args.output, args.config, args.command)
    except (KeyError, AttributeError, IndexError) as exc:
        raise DataError(f"table {args.study} cannot be made from {args.input} ({type(exc).__name__}: {exc}): "
                        f"it reads results/<config>/studies/{args.study}.nc (snakemake study_{args.study})") from None
    return 0


# ---- claims: the paper's claims judged from the stored summaries ---------------------------
def _add_claims(sub):
    from .claims_cli import add_arguments

    add_arguments(_command(sub, "claims", "judge the paper's claims from the stored figure summaries",
                           "Reads the simpic, gravtime, simpdf, gravity and alpha summaries, and with the clogging "
                           "summary the family beyond the paper (hopperflow.analysis.claims_beyond); the rules and "
                           "thresholds are in hopperflow.analysis.claims."))


def _run_claims(args) -> int:
    from .claims_cli import run

    return run(args)


# ---- observables: their catalogue, and P_clog's two estimates side by side ---------------------------
def _add_observables(sub):
    s = _command(sub, "observables", "write the catalogue of observables, or compare P_clog's estimates",
                 "Without --p-clog: the table of every observable (hopperflow.analysis.observables.CATALOGUE), as "
                 "docs/generated/observables.md holds it. With --p-clog GRAVITY_SUMMARY: P_clog at every fixed-g "
                 "point, the censored estimate against the one it replaced, and claim 6b under each.")
    s.add_argument("--p-clog", metavar="SUMMARY", help="a gravity summary (results/<config>/summaries/gravity.nc)")
    s.add_argument("-o", "--output", help="write the page here (default: print it)")
    s.add_argument("--command", default=None, help="the command quoted in the page")


def _run_observables(args) -> int:
    import xarray as xr

    from .analysis import observables, pclog_comparison
    from .output import write_text_atomic

    if args.output:
        preflight.output_path(args.output)
    if args.p_clog:
        preflight.input_file(args.p_clog, "summary", "observables --p-clog input")
        gr = xr.load_dataset(args.p_clog, engine="netcdf4")
        if gr.attrs.get("figure") != "gravity" or "p_clog_uncensored" not in gr:
            return _fail(f"observables --p-clog input {args.p_clog} is not a gravity summary with both estimates "
                         f"(it is the {gr.attrs.get('figure')} summary; remake it with hopperflow summarize gravity)")
        command = args.command or f"hopperflow observables --p-clog {args.p_clog}"
        text = pclog_comparison.markdown(gr, args.p_clog, command)
    else:
        text = observables.catalogue_markdown()
    if args.output:
        write_text_atomic(text, args.output, "observables page")
    else:
        print(text, end="")
    return 0


# subcommand -> (add its parser, run it), in the order --help lists them
COMMANDS = {
    "simulate": (_add_simulate, _run_simulate),
    "pack": (_add_pack, _run_pack),
    "validate": (_add_validate, _run_validate),
    "summarize": (_add_summarize, _run_summarize),
    "figure": (_add_figure, _run_figure),
    "show": (_add_show, _run_show),
    "estimate-cost": (_add_estimate_cost, _run_estimate_cost),
    "fit": (_add_fit, _run_fit),
    "export": (_add_export, _run_export),
    "study": (_add_study, _run_study),
    "table": (_add_table, _run_table),
    "claims": (_add_claims, _run_claims),
    "observables": (_add_observables, _run_observables),
}


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="hopperflow", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"hopperflow {__version__}")
    ap.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="COMMAND")
    for add, _ in COMMANDS.values():
        add(sub)
    return ap


def main(argv=None) -> int:
    """Run one command; every way it can end is an exit status and, on failure, one line per problem."""
    args = parser().parse_args(argv)
    try:
        return COMMANDS[args.cmd][1](args)
    except (ConfigError, DataError) as exc:
        return _fail(exc, EXIT_BAD_INPUT)
    except Interrupted as exc:
        return _fail(exc, EXIT_SIGNAL_BASE + exc.signum)
    except KeyboardInterrupt:  # outside a run (its signals are handled there): nothing to save
        return _fail("interrupted", EXIT_SIGNAL_BASE + 2)
    except BrokenPipeError:  # `hopperflow fit ... | head`: the reader has gone, so has the rest of the output
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OutputError as exc:
        return _fail(exc, EXIT_FAILED)
    except Exception as exc:
        from .engine import SimulationError

        if isinstance(exc, SimulationError):
            return _fail(f"simulation failed: {exc}", EXIT_FAILED)
        if args.debug:
            raise
        return _fail(f"unexpected error: {type(exc).__name__}: {exc} (rerun with --debug for the traceback)",
                     EXIT_FAILED)


if __name__ == "__main__":
    sys.exit(main())
