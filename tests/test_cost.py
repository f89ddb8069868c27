"""The cost model behind ``hopperflow estimate-cost`` (cost.py): a run costs t0 + N e X + N a_k S + b_k J."""

import math

import pytest
import yaml
from conftest import ROOT

from hopperflow import cost
from hopperflow.params import load_params
from hopperflow.sweeps import all_points, engine_config

T0, E, A, B = 3.0, 1e-5, 1e-7, 2e-6  # overhead, per droplet-exit, per droplet-step, per unit of time jumped


def _params(mode="compliance", x=1e-3, n=100, step="fixed", viscous="lagged", width=1.4, **run):
    drv = {"mode": mode, "rate": x} if mode == "compliance" else {"mode": mode, "g": x}
    return load_params({"droplets": {"n": n}, "driving": drv, "hopper": {"exit_width": width},
                        "integrator": {"step": step, "viscous": viscous}, "run": run,
                        "fastforward": {"enabled": True}})


def _run(p, steps, time, jumped, exits, clogs=0, a=A, b=B):
    """A measured run whose CPU is the model's exactly."""
    return {"cpu": T0 + p.droplets.n * (E * exits + a * steps) + b * jumped, "p": p, "steps": steps, "exits": exits,
            "clogs": clogs, "time": time, "jumped": jumped}


def test_the_fit_recovers_the_overhead_and_each_kinds_costs_across_sizes():
    runs = []
    for n, steps, jumped, exits in ((100, 1e5, 1e4, 100), (500, 3e5, 2e5, 400), (150, 5e4, 9e5, 30),
                                    (500, 2e4, 1e3, 250)):
        runs.append(_run(_params(n=n), steps, steps * 0.1 + jumped, jumped, exits))
        runs.append(_run(_params(n=n, step="adaptive", viscous="exact"), steps, steps + jumped, jumped, exits // 2,
                         a=5 * A, b=3 * B))
    fit = cost.fit_costs(runs)
    lag, ex = cost.kind(runs[0]["p"]), cost.kind(runs[1]["p"])
    assert fit.t0 == pytest.approx(T0, rel=1e-6) and fit.e == pytest.approx(E, rel=1e-6)
    assert fit.a[lag] == pytest.approx(A, rel=1e-6) and fit.b[lag] == pytest.approx(B, rel=1e-6)
    assert fit.a[ex] == pytest.approx(5 * A, rel=1e-6) and fit.b[ex] == pytest.approx(3 * B, rel=1e-6)
    # a kind never measured: the same step's other scheme times the exact/lagged ratio, and it is named
    a, b, sub = fit.rates(cost.kind(_params(viscous="exact")), 3.7)
    assert a == pytest.approx(3.7 * A, rel=1e-6) and "x 3.7" in sub
    a, b, sub = fit.rates(cost.kind(_params(step="adaptive", viscous="lagged")), 4.0)
    assert a == pytest.approx(5 * A / 4.0, rel=1e-6)
    assert fit.rates(lag)[2] is None


def test_curves_are_log_log_between_points_and_power_laws_beyond():
    pts = {1e-3: 100.0, 1e-2: 10.0}  # y = 0.1 / x
    assert cost._curve(pts, 3e-3, power_law=True) == pytest.approx(0.1 / 3e-3, rel=1e-9)
    assert cost._curve(pts, 1e-1, power_law=True) == pytest.approx(1.0, rel=1e-9)
    assert cost._curve(pts, 1e-4, power_law=True) == pytest.approx(1e3, rel=1e-9)
    # linear in log x between, the nearest value beyond
    assert cost._curve(pts, math.sqrt(1e-5), power_law=False) == pytest.approx(55.0, rel=1e-9)
    assert cost._curve(pts, 1e-5, power_law=False) == 100.0 and cost._curve(pts, 1.0, power_law=False) == 10.0
    assert cost._curve({0.5: 7.0}, 9.0, power_law=True) == 7.0
    # log-log between, the nearest value beyond (extend=False)
    assert cost._curve(pts, 3e-3, power_law=True, extend=False) == pytest.approx(0.1 / 3e-3, rel=1e-9)
    assert cost._curve(pts, 1e-4, power_law=True, extend=False) == pytest.approx(100.0, rel=1e-12)
    assert cost._curve(pts, 1e-1, power_law=True, extend=False) == pytest.approx(10.0, rel=1e-12)


def test_a_planned_compliance_runs_time_follows_its_exits_and_the_measured_flowing_time_per_exit():
    # measured: 200 exits at r = 1e-3 in 2e5 time units (kappa 1), 50 of flowing time per exit
    runs = [_run(_params(x=1e-3), 1e5, 2e5, 2e5 - 1e4, 200), _run(_params(x=1e-2), 1e5, 2e4, 2e4 - 8e3, 200)]
    flow = cost.Flow(runs)
    assert flow.kappa == pytest.approx(1.0)
    p = _params(x=1e-3, n=500, exits=300, transient_exits=100, width=2.0)  # nearest width: 1.4's runs
    flowing, jumped, passed = flow.times(p)
    assert flowing == pytest.approx(400 * 50.0) and flowing + jumped == pytest.approx(400 / 1e-3) and passed == 400
    # slower than any measured rate the flowing time per exit stays the slowest measured (avalanches), not a
    # power law through the two measured rates (50 and 40 per exit: 400 * 50 * 10**(+log10(50/40)) otherwise)
    slow = flow.times(p.replace({"driving.rate": 1e-4}))
    assert slow[0] == pytest.approx(400 * 50.0) and slow[0] + slow[1] == pytest.approx(400 / 1e-4)
    # at a high rate the flowing time is the whole run
    fast = flow.times(_params(x=1.0, exits=300, transient_exits=100))
    assert fast[1] == 0.0 and fast[0] == pytest.approx(400.0)
    # a run capped by max_time passes the exits that fit in it
    capped = flow.times(p.replace({"run.max_time": 1e5}))
    assert capped[2] == pytest.approx(100.0) and capped[0] == pytest.approx(100 * 50.0)
    # without fast-forward nothing is jumped
    p_noff = p.replace({"fastforward.enabled": False})
    assert flow.times(p_noff) == (pytest.approx(4e5), 0.0, pytest.approx(400.0))
    assert flow.times(_params(mode="fixed", x=0.01)) is None  # no fixed-g run measured


def test_a_planned_fixed_g_run_stops_at_the_first_of_its_exits_clogs_and_max_time():
    # measured at g = 0.01: 100 exits, 10 clogs in 1e4, flowing half of it: q = 0.02, c = 0.1, phi = 0.5
    runs = [_run(_params(mode="fixed", x=0.01), 1e5, 1e4, 5e3, 100, clogs=10)]
    flow = cost.Flow(runs)
    by_exits = flow.times(_params(mode="fixed", x=0.01, exits=40, transient_exits=0, clogs=20, max_time=1e9))
    assert by_exits == (pytest.approx(2e3), pytest.approx(2e3), pytest.approx(40))  # 2e3 flowing, as long clogged
    by_clogs = flow.times(_params(mode="fixed", x=0.01, exits=1000, transient_exits=0, clogs=5, max_time=1e9))
    assert sum(by_clogs[:2]) == pytest.approx(50 / 0.02 / 0.5) and by_clogs[2] == pytest.approx(50)  # 5 clogs: 50 exits
    capped = flow.times(_params(mode="fixed", x=0.01, exits=1000, transient_exits=0, clogs=500, max_time=3e3))
    assert sum(capped[:2]) == pytest.approx(3e3) and capped[0] == pytest.approx(1.5e3)
    assert capped[2] == pytest.approx(30)


def _smoke(ff: bool = True) -> dict:
    with open(ROOT / "config/smoke.yaml") as f:
        cfg = yaml.safe_load(f)
    cfg["engine"]["fastforward"] = {"enabled": ff}
    return cfg


def _smoke_runs(cfg):
    """One measured run per driving of the smoke config, by the model."""
    out, seen = [], set()
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt)).replace({"run.seed": 99})
        if cost.point_key(p) in seen:
            continue
        seen.add(cost.point_key(p))
        exits = p.run.exits + p.run.transient_exits
        t = exits / p.driving.rate if p.driving.mode == "compliance" else 10.0 * exits
        out.append(_run(p, t / p.integrator.dt / 2, t, t / 2, exits))
    return out


def test_the_estimate_of_a_config_is_the_model_summed_over_its_points():
    cfg = _smoke()
    runs = _smoke_runs(cfg)
    est = cost.estimate(cfg, [dict(r, p=r["p"].replace({"run.exits": r["p"].run.exits + 1})) for r in runs])
    assert est["measured_points"] == 0 and not est["substitutes"]
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        t = (p.run.exits + p.run.transient_exits) / p.driving.rate if p.driving.mode == "compliance" else None
        if t is not None and math.isfinite(t):
            flowing, jumped, passed = cost.Flow(runs).times(p)
            f, k = est["fit"], cost.kind(p)
            want = f.t0 + p.droplets.n * (f.e * passed + f.a[k] * flowing / p.integrator.dt) + f.b[k] * jumped
            assert est["by_point"][pt.name] == pytest.approx(want, rel=1e-4)
    assert est["core_hours"] == pytest.approx(sum(est["by_point"].values()) / 3600)


def test_points_measured_with_another_seed_are_costed_at_their_measured_cpu():
    cfg = _smoke()
    cfg["seeds"] = [1, 2, 3]
    runs = _smoke_runs(cfg)
    first = load_params(engine_config(cfg, all_points(cfg)[0]))
    runs = runs[1:] + [dict(runs[0], cpu=cpu, p=first.replace({"run.seed": seed, "run.checkpoint_every_s": 5.0}))
             for cpu, seed in ((100.0, 7), (300.0, 8), (200.0, 9))]
    est = cost.estimate(cfg, runs)
    same = [pt.name for pt in all_points(cfg)
            if cost.point_key(load_params(engine_config(cfg, pt))) == cost.point_key(first)]
    assert len(same) == 3 and all(est["by_point"][n] == 200.0 for n in same)
    # the smoke runs themselves (seed 99) are the other points' measurements too
    assert est["measured_points"] == len(all_points(cfg))


def test_each_scene_is_costed_with_its_own_engine_kind():
    cfg = _smoke()
    runs = [dict(r, p=r["p"].replace({"run.exits": r["p"].run.exits + 1})) for r in _smoke_runs(cfg)]
    base = cost.estimate(cfg, runs)
    cfg["scenes"]["gravtime"]["engine"] = {"integrator": {"viscous": "exact"}}
    est = cost.estimate(cfg, runs, 3.0)
    assert list(est["substitutes"]) == ["fixed steps, exact, jacobi"]
    flow = cost.Flow(runs)
    exact = [pt for pt in all_points(cfg) if load_params(engine_config(cfg, pt)).integrator.viscous == "exact"]
    assert exact and est["core_hours"] > base["core_hours"]
    for pt in exact:
        p = load_params(engine_config(cfg, pt))
        flowing, jumped, passed = flow.times(p)
        f, lagged = est["fit"], cost.kind(p.replace({"integrator.viscous": "lagged"}))
        want = (f.t0 + p.droplets.n * (f.e * passed + 3.0 * f.a[lagged] * flowing / p.integrator.dt)
                + f.b[lagged] * jumped)
        assert est["by_point"][pt.name] == pytest.approx(want, rel=1e-4)


def test_a_config_with_no_runs_to_calibrate_on_is_refused(tmp_path, capsys):
    from hopperflow import cli

    wf = tmp_path / "wf.yaml"
    wf.write_text((ROOT / "config/smoke.yaml").read_text())
    (tmp_path / "b").mkdir()
    (tmp_path / "r").mkdir()
    assert cli.main(["estimate-cost", str(wf), "--benchmarks", str(tmp_path / "b"), "--runs",
                     str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "no finished runs" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(ValueError, match="no measured runs"):
        cost.fit_costs([])


def test_a_driving_whose_runs_only_jumped_has_nothing_to_scale_from():
    runs = [_run(_params(mode="fixed", x=0.01), 10, 1e4, 1e4, 5, clogs=1)]  # fast-forwarded all the way
    assert cost.Flow(runs).times(_params(mode="fixed", x=0.01)) is None


def _same_kinds(paper: dict, small: dict) -> None:
    """Each scene and driving of ``paper`` and ``small`` runs the same kind of step, viscous scheme and
    fast-forward solver, and the same outlet, ``small`` at the default config's size."""
    from hopperflow.sweeps import run_scenes, scene_engine

    assert set(run_scenes(paper)) == set(run_scenes(small))
    for scene in run_scenes(paper):
        for drive in ("compliance", "fixed"):
            big, mine = (load_params(scene_engine(c, scene, drive)) for c in (paper, small))
            assert cost.kind(big) == cost.kind(mine), (scene, drive)
            assert (big.hopper.outlet_length, big.hopper.outlet_walls) == (
                mine.hopper.outlet_length, mine.hopper.outlet_walls), (scene, drive)
            assert (mine.droplets.n, mine.hopper.channel_width) == (150, 10.0)


def test_the_calibration_overlays_give_the_default_size_the_paper_configs_engine_kinds():
    """The runs estimate-cost is calibrated on for the paper config run each scene and driving of
    config/paper.yaml with its kind and outlet (otherwise its kinds would be costed by substitutes):
    config/studies/paper_kinds.yaml over the default config, and config/studies/paper_small.yaml over the
    paper config, which also keeps every sweep point and stop rule of it but the seeds."""
    from conftest import stacked_config

    from hopperflow.sweeps import scene_points

    paper = stacked_config("config/paper.yaml")
    _same_kinds(paper, stacked_config("config/studies/paper_kinds.yaml"))
    small = stacked_config("config/paper.yaml", "config/studies/paper_small.yaml")
    _same_kinds(paper, small)

    def points(cfg):
        return {(s, p.name.split("_seed")[0].split("/")[0], p.name.split("/")[-1].split("_seed")[0])
                for s in cfg["scenes"] if s != "chamber" for p in scene_points(cfg, s)}

    assert points(small) == points(paper)
    assert {load_params(engine_config(small, p)).run.seed for p in all_points(small)} == {1, 2}
    assert len(all_points(small)) < len(all_points(paper)) / 3


def test_beside_a_run_under_way_each_group_is_compared_on_the_runs_it_has_finished(tmp_path, capsys):
    """estimate-cost --by-group --measured: the estimate of the very runs the folder measured, beside their
    measured CPU, so that a run still under way is judged run for run (not its whole plan against part of it)."""
    from hopperflow.cost_report import print_groups

    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())
    groups = cost.job_groups(cfg)
    fixed = sorted(n for n, g in groups.items() if g == "gravity, fixed g")
    assert len(fixed) >= 2
    est = {"by_point": {n: 10.0 for n in groups}}
    bench = tmp_path / "m" / "benchmarks" / "simulate"
    for name in fixed[:1]:  # one of the group's runs finished, at 4 CPU s
        tsv = bench / f"{name}.tsv"  # not with_suffix: point names hold dots (w1.4_g0.01)
        tsv.parent.mkdir(parents=True, exist_ok=True)
        tsv.write_text("s\tcpu_time\n9.0\t4.0\n")
    print_groups(cfg, est, tmp_path / "m")
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("  gravity, fixed g:"))
    assert line == f"  gravity, fixed g: {len(fixed)}, {10 * len(fixed)} | 1, 4, 10, 2.50"
