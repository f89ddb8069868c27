"""What ``hopperflow estimate-cost`` prints: the cost model of cost.py applied to a workflow config, calibrated
on a results folder's finished runs, in total, by job group and beside a measured run."""

from __future__ import annotations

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
    # each point is costed with its own engine (a scene's override merged): its viscous scheme against the one
    # c was measured with, its kind of step for the per-exit cost
    measured_one = "," not in scheme
    factor = args.viscous_factor
    if factor is None:
        factor = EXACT_OVER_LAGGED if scheme == "lagged" else 1 / EXACT_OVER_LAGGED
    step = cfg.get("engine", {}).get("integrator", {}).get("step", "fixed")
    per_exit = {k: measured_cost_per_droplet_exit(runs, k) for k in ("fixed", "adaptive")}
    est = estimate(cfg, c, factor, per_exit, measured_cost_by_point(runs), runs,
                   scheme=scheme if measured_one else None)
    print(f"measured: {c * 1e6:.3f} core-microseconds per droplet-step (median of {n} runs, viscous {scheme})")
    for kind, pe in per_exit.items():
        if pe:
            print(f"measured, fast-forward compliance runs with {kind} steps: core-microseconds per droplet-exit "
                  + ", ".join(f"{e * 1e6:.0f} at r = {r:g}" for r, e in pe.items()))
    print(f"{args.workflow_config}: {est['runs']} runs, about {est['core_hours']:.3g} core-hours "
          f"(points with the other viscous scheme than {scheme}: factor {factor:g}); largest runs:")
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
        print("  fastforward.enabled: compliance runs costed per exit" if any(per_exit.values()) else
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
