"""The ``hopperflow`` command line.

    hopperflow simulate CONFIG.yaml -o run.nc [--packing packing.nc] [--set key=value ...] [--quiet]
    hopperflow pack CONFIG.yaml -o packing.nc [--set key=value ...]
    hopperflow validate CONFIG.yaml [--set key=value ...]    # print the full, validated config
    hopperflow summarize FIGURE INPUT.nc ... -o summary.nc [--rate R --stiffness S]
    hopperflow figure FIGURE summary.nc -o figure.pdf         # writes figure.png beside it
    hopperflow estimate-cost WORKFLOW_CONFIG.yaml [--benchmarks benchmarks/simulate --runs results/runs]
    hopperflow fit FILE [--bootstrap N] [--gof N]   # run .nc, exit-time CSV or trajectory CSV -> JSON
    hopperflow export RUN.nc -o OUT.csv [--tracks]  # a run as experiment data (exit times or trajectories)
    hopperflow study stability -o stability.nc [--csv stability.csv]   # measured dt limits
"""

from __future__ import annotations

import argparse
import sys

from .params import ConfigError, load_params, parse_override


def _params(args):
    overrides = dict(parse_override(s) for s in args.set or [])
    return load_params(args.config, overrides)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="hopperflow", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(sp):
        sp.add_argument("config", help="YAML configuration (sections droplets, hopper, driving, ...)")
        sp.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one key, e.g. driving.rate=1e-2")

    s = sub.add_parser("simulate", help="run one simulation and write its NetCDF")
    common(s)
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--packing", help="settled packing from 'hopperflow pack' (default: settle one now)")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s = sub.add_parser("pack", help="settle N droplets with the exit blocked and write the packing")
    common(s)
    s.add_argument("-o", "--output", required=True)
    s = sub.add_parser("validate", help="validate a config and print it in full")
    common(s)

    s = sub.add_parser("summarize", help="reduce runs (or a packing) to one figure's summary NetCDF")
    s.add_argument("figure")
    s.add_argument("inputs", nargs="+")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--rate", type=float, help="alpha: the fixed r of panel (b)")
    s.add_argument("--stiffness", type=float, help="alpha: the fixed s of panel (a)")
    s.add_argument("--bootstrap", type=int, default=50,
                   help="alpha, simpdf, experiments: resamples for alpha's spread over the x_min choice")
    s = sub.add_parser("figure", help="draw one figure (PDF and PNG) from its summary")
    s.add_argument("figure")
    s.add_argument("summary")
    s.add_argument("-o", "--output", required=True)

    s = sub.add_parser("estimate-cost", help="core-hours of a workflow config, from measured benchmark files")
    s.add_argument("workflow_config")
    s.add_argument("--benchmarks", default="benchmarks/simulate")
    s.add_argument("--runs", default="results/runs")
    s.add_argument("--viscous-factor", type=float, default=None,
                   help="cost ratio of the config's viscous scheme to the measured one (default: 1, or the "
                        "benchmark's exact/lagged ratio 3.7 when they differ)")

    s = sub.add_parser("fit", help="fit the exit intervals of one experiment; print JSON")
    s.add_argument("file", help="hopperflow run (.nc), CSV with column exit_time (s), or trackpy trajectories")
    s.add_argument("--bootstrap", type=int, default=100, help="resamples for the uncertainty of alpha (0: none)")
    s.add_argument("--gof", type=int, default=100, help="synthetic sets for the goodness-of-fit p-value (0: none)")
    s.add_argument("--max-candidates", type=int, default=1000, help="x_min candidates scanned")
    s.add_argument("--seed", type=int, default=0)

    s = sub.add_parser("export", help="write a run as experiment data: exit-time CSV or trajectories, with sidecar")
    s.add_argument("run")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--tracks", action="store_true", help="trajectories from the run's snapshots")
    s.add_argument("--id", help="experiment id for the sidecar")

    s = sub.add_parser("study", help="numerical studies: stability (largest stable dt, measured); accuracy "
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

    args = ap.parse_args(argv)
    if args.cmd == "study":
        return _study(args)
    if args.cmd == "export":
        from .experiments import DataError, export_exit_times, export_tracks

        try:
            (export_tracks if args.tracks else export_exit_times)(args.run, args.output, args.id)
        except DataError as exc:
            print(f"hopperflow: {exc}", file=sys.stderr)
            return 2
        return 0
    if args.cmd == "fit":
        return _fit(args)
    if args.cmd == "estimate-cost":
        return _estimate_cost(args)
    if args.cmd == "summarize":
        return _summarize(args)
    if args.cmd == "figure":
        import xarray as xr

        from .figures import draw
        from .figures.common import save

        save(draw(args.figure, xr.load_dataset(args.summary, engine="netcdf4")), args.output)
        return 0
    try:
        p = _params(args)
        if args.cmd == "validate":
            sys.stdout.write(p.to_yaml())
            return 0
        if args.cmd == "pack":
            from .output import write_atomic
            from .packing import make_packing, packing_dataset

            write_atomic(packing_dataset(p, make_packing(p)), args.output)
            return 0
        from .run import SimulationError, simulate

        try:
            ds = simulate(p, args.output, packing=args.packing, quiet=args.quiet)
        except SimulationError as exc:
            print(f"hopperflow: simulation failed: {exc}", file=sys.stderr)
            return 1
        if not args.quiet:
            print(f"{args.output}: {ds.sizes['exit']} exits, stopped by {ds.attrs['stop_reason']} "
                  f"at t = {float(ds.final_time):.6g}", file=sys.stderr)
        return 0
    except ConfigError as exc:
        print(f"hopperflow: {exc}", file=sys.stderr)
        return 2


def _jsonable(v):
    import math

    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if hasattr(v, "item"):
        return _jsonable(v.item())
    return v


def _fit(args) -> int:
    import json

    import numpy as np

    from .analysis import fit_intervals, intervals
    from .experiments import DataError, load_experiment

    try:
        ex = load_experiment(args.file)
    except DataError as exc:
        print(f"hopperflow: {exc}", file=sys.stderr)
        return 2
    res = fit_intervals(intervals(ex.exit_times), rng=np.random.default_rng(args.seed), bootstrap=args.bootstrap,
                        gof=args.gof, max_candidates=args.max_candidates)
    out = {"file": str(args.file), "id": ex.id, "source": ex.source, "n_exits": int(ex.exit_times.size),
           "flux": ex.flux, "phi": ex.phi, **res}
    print(json.dumps(_jsonable(out), indent=2))
    return 0


EXACT_OVER_LAGGED = 3.7  # python -m hopperflow.bench, N = 500: 185.7 / 50.8 µs (README)


def _study(args) -> int:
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


def _estimate_cost(args) -> int:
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


def _summarize(args) -> int:
    from . import summaries
    from .output import write_atomic

    f = args.figure
    fn = getattr(summaries, f"summarize_{f}", None)
    if fn is None:
        print(f"hopperflow: no summary for figure {f!r}", file=sys.stderr)
        return 2
    if f == "experiments":
        ds = fn(args.inputs, bootstrap=args.bootstrap)
    elif f in ("chamber", "simpic", "intervala"):
        if len(args.inputs) != 1:
            print(f"hopperflow: {f} takes exactly one input file", file=sys.stderr)
            return 2
        ds = fn(args.inputs[0])
    elif f == "alpha":
        if args.rate is None or args.stiffness is None:
            print("hopperflow: alpha needs --rate and --stiffness", file=sys.stderr)
            return 2
        ds = fn(args.inputs, rate=args.rate, stiffness=args.stiffness, bootstrap=args.bootstrap)
    elif f == "simpdf":
        ds = fn(args.inputs, bootstrap=args.bootstrap)
    else:
        ds = fn(args.inputs)
    write_atomic(ds, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
