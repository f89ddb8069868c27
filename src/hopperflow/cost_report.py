"""What ``hopperflow estimate-cost`` prints: the cost model of cost.py applied to a workflow config, calibrated
on a results folder's finished runs, in total, by job group and beside a measured run."""

from __future__ import annotations

import contextlib
from pathlib import Path

from .cost import EXACT_OVER_LAGGED
from .errors import ConfigError


def report(args) -> int:
    from . import yamlio
    from .cost import (
        estimate,
        measured_cost_by_point,
        measured_cost_per_droplet_exit,
        measured_cost_per_droplet_step,
        measured_runs,
    )

    if args.measured and not args.by_group:
        raise ConfigError("estimate-cost --measured compares job groups: give --by-group too")
    if args.measured and not Path(args.measured, "benchmarks", "simulate").is_dir():
        raise ConfigError(f"estimate-cost --measured {args.measured}: no benchmarks/simulate folder there (give a "
                          "workflow results folder, results/<config>, of a finished run)")
    cfg = yamlio.load_file(args.workflow_config, "workflow config")
    if not isinstance(cfg, dict) or "engine" not in cfg:
        raise ConfigError(f"workflow config {args.workflow_config} has no engine: section (give config/*.yaml)")
    args.benchmarks = args.benchmarks or f"{args.results}/benchmarks/simulate"
    args.runs = args.runs or f"{args.results}/runs"
    runs = measured_runs(args.benchmarks, args.runs)
    if not runs:
        raise ConfigError(f"no finished runs with benchmark files under {args.benchmarks} and {args.runs}: the "
                          "cost model is measured, so run the workflow (or a smaller config) first")
    try:
        c, n, scheme = measured_cost_per_droplet_step(args.benchmarks, args.runs, runs)
    except ValueError:
        raise ConfigError(f"no run under {args.runs} gives the cost per droplet-step, which every estimate starts "
                          "from: it needs a finished run with fixed steps (integrator.step: fixed), more than 1000 "
                          "steps and no fast-forward jump (a run of config/smoke.yaml is enough)") from None
    # each point is costed with its own engine (a scene's override merged): the cost per droplet-step and per
    # exit measured with its viscous scheme and kind of step, the other scheme's times the exact/lagged ratio
    c_by = {}
    for v in ("exact", "lagged"):
        with contextlib.suppress(ValueError):
            c_by[v] = measured_cost_per_droplet_step(args.benchmarks, args.runs,
                                                     [r for r in runs if r["p"].integrator.viscous == v])[0]
    factor = EXACT_OVER_LAGGED if args.viscous_factor is None else args.viscous_factor
    step = cfg.get("engine", {}).get("integrator", {}).get("step", "fixed")
    per_exit = {(k, v): pe for k in ("fixed", "adaptive") for v in ("exact", "lagged")
                if (pe := measured_cost_per_droplet_exit(runs, k, v))}
    est = estimate(cfg, c_by, factor, per_exit, measured_cost_by_point(runs), runs)
    print(f"measured: {c * 1e6:.3f} core-microseconds per droplet-step (median of {n} runs, viscous {scheme}"
          + ("; " + ", ".join(f"{v} {x * 1e6:.3f}" for v, x in c_by.items()) if len(c_by) > 1 else "") + ")")
    for (kind, v), pe in per_exit.items():
        print(f"measured, fast-forward compliance runs with {kind} steps, {v}: core-microseconds per "
              "droplet-exit " + ", ".join(f"{e * 1e6:.0f} at r = {r:g}" for r, e in pe.items()))
    print(f"{args.workflow_config}: {est['runs']} runs, about {est['core_hours']:.3g} core-hours (a scheme not "
          f"measured: the other's times the exact/lagged ratio {factor:g}); largest runs:")
    for name, s in est["largest"]:
        print(f"  {name}: {s / 3600:.3g} core-hours")
    if est["measured_points"]:
        print(f"  {est['measured_points']} of {est['runs']} runs costed at the measured CPU of the same point "
              "(any seed)")
    if est["timed_points"]:
        how = (f", the fixed-step ones times the measured adaptive/fixed factor {est['step_mode_factor']:.3g}"
               if step == "adaptive" and est["step_mode_factor"] is not None else "")
        print(f"  {est['timed_points']} fixed-g runs costed by their expected length at the CPU per time, flux and "
              f"clog rate measured at the same point with other stop rules{how}")
    if est["measured_points"] < est["runs"] and cfg.get("engine", {}).get("fastforward", {}).get("enabled"):
        print("  fastforward.enabled: compliance runs costed per exit" if per_exit else
              "  fastforward.enabled: no measured fast-forward compliance runs, so compliance runs are costed at "
              "fixed step, an upper bound")
        if not est["timed_points"]:
            print("  fixed-g runs are costed at fixed step up to max_time, an upper bound")
    if step == "adaptive" and est["measured_points"] < est["runs"]:
        print("  integrator.step adaptive: runs without a measurement of their kind are costed at fixed step, "
              "an upper bound")
    if args.by_group:
        print_groups(cfg, est, args.measured)
    return 0


def print_groups(cfg, est, measured_folder) -> None:
    from .cost import by_group, measured_cpu_by_point

    want = by_group(cfg, est["by_point"])
    got = by_group(cfg, measured_cpu_by_point(f"{measured_folder}/benchmarks/simulate")) if measured_folder else {}
    print("job group: runs, estimated CPU s" + (f" | measured in {measured_folder}: runs, CPU s, estimated/measured"
                                               if measured_folder else ""))
    for g, (n, cpu) in want.items():
        line = f"  {g}: {n}, {cpu:.0f}"
        if measured_folder:
            m_n, m_cpu = got.get(g, (0, 0.0))
            line += f" | {m_n}, {m_cpu:.0f}, " + (f"{cpu / m_cpu:.2f}" if m_cpu > 0 else "-")
        print(line)
