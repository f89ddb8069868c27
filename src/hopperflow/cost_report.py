"""What ``hopperflow estimate-cost`` prints: the cost model of cost.py, calibrated on results folders' finished
runs, applied to a workflow config, in total, by job group and beside a measured run."""

from __future__ import annotations

from pathlib import Path

from .cost import EXACT_OVER_LAGGED
from .errors import ConfigError


def calibration_runs(args) -> list[dict]:
    """The finished runs of every --results folder (or --benchmarks/--runs), refused in one line when none."""
    from .cost import measured_runs

    if args.benchmarks or args.runs:
        first = args.results[0]
        folders = [(args.benchmarks or f"{first}/benchmarks/simulate", args.runs or f"{first}/runs")]
    else:
        folders = [(f"{r}/benchmarks/simulate", f"{r}/runs") for r in args.results]
    runs = [r for bench, run_dir in folders for r in measured_runs(bench, run_dir)]
    args.calibration = ", ".join(run_dir for _, run_dir in folders)
    if not runs:
        where = " and ".join(f"{b} and {r}" for b, r in folders)
        raise ConfigError(f"no finished runs with benchmark files under {where}: the cost model is measured, so "
                          "run the workflow (or a smaller config) first")
    return runs


def report(args) -> int:
    from . import yamlio
    from .cost import estimate, kind_name

    if args.measured and not args.by_group:
        raise ConfigError("estimate-cost --measured compares job groups: give --by-group too")
    if args.measured and not Path(args.measured, "benchmarks", "simulate").is_dir():
        raise ConfigError(f"estimate-cost --measured {args.measured}: no benchmarks/simulate folder there (give a "
                          "workflow results folder, results/<config>, of a finished run)")
    cfg = yamlio.load_file(args.workflow_config, "workflow config")
    if not isinstance(cfg, dict) or "engine" not in cfg:
        raise ConfigError(f"workflow config {args.workflow_config} has no engine: section (give config/*.yaml)")
    from .figures.registry import scene_reads
    from .sweeps import check_sweeps
    from .workflow_config import drop_nulls

    cfg = drop_nulls(cfg)
    check_sweeps(cfg, scene_reads())  # a sweep without its driving's axes: one line naming it, before any costing
    args.results = args.results or ["results/config"]
    runs = calibration_runs(args)
    factor = EXACT_OVER_LAGGED if args.viscous_factor is None else args.viscous_factor
    est = estimate(cfg, runs, factor)
    fit = est["fit"]
    print(f"calibrated on {fit.runs} finished runs (runs under {args.calibration}): {fit.t0:.2f} core-s per job, "
          f"{fit.e * 1e6:.2f} core-microseconds per droplet-exit, and per engine kind core-microseconds per "
          "droplet-step | per unit of time fast-forwarded:")
    for k in fit.a:
        print(f"  {kind_name(k)}: {fit.a[k] * 1e6:.4f} | {fit.b[k] * 1e6:.4f}")
    print(f"{args.workflow_config}: {est['runs']} runs, about {est['core_hours']:.3g} core-hours; largest runs:")
    for name, s in est["largest"]:
        print(f"  {name}: {s / 3600:.3g} core-hours")
    if est["measured_points"]:
        print(f"  {est['measured_points']} of {est['runs']} runs costed at the measured CPU of the same point "
              "(any seed)")
    for k, sub in est["substitutes"].items():
        print(f"  {k}: not measured, costed as {sub} (run a config with this kind to calibrate it)")
    for mode in est["unmeasured_driving"]:
        print(f"  no {mode} run with flowing time measured: its runs are costed at explicit steps to max_time, "
              "an upper bound")
    if args.by_group:
        print_groups(cfg, est, args.measured)
    return 0


def print_groups(cfg, est, measured_folder) -> None:
    from .cost import by_group, measured_cpu_by_point

    want = by_group(cfg, est["by_point"])
    measured = measured_cpu_by_point(f"{measured_folder}/benchmarks/simulate") if measured_folder else {}
    got = by_group(cfg, measured)
    # the estimate of the same runs the folder measured: a run still under way is compared run for run
    same = by_group(cfg, {k: est["by_point"][k] for k in measured if k in est["by_point"]})
    print("job group: runs, estimated CPU s" + (f" | measured in {measured_folder}: runs, CPU s, the estimate of "
                                               "those runs, estimated/measured" if measured_folder else ""))
    for g, (n, cpu) in want.items():
        line = f"  {g}: {n}, {cpu:.0f}"
        if measured_folder:
            m_n, m_cpu = got.get(g, (0, 0.0))
            e_cpu = same.get(g, (0, 0.0))[1]
            line += f" | {m_n}, {m_cpu:.0f}, {e_cpu:.0f}, " + (f"{e_cpu / m_cpu:.2f}" if m_cpu > 0 else "-")
        print(line)
