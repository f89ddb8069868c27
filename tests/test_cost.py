"""The cost model behind ``hopperflow estimate-cost`` (cost.py)."""

import math

import pytest
import yaml
from conftest import ROOT

from hopperflow.cost import estimate, per_exit_at, planned_steps
from hopperflow.params import load_params
from hopperflow.sweeps import all_points, engine_config


def test_per_exit_cost_is_log_linear_between_measured_rates_and_clamped_beyond():
    e = {1e-3: 4.0, 1e-1: 1.0}
    assert per_exit_at(e, 1e-3) == 4.0 and per_exit_at(e, 1e-1) == 1.0
    assert per_exit_at(e, 1e-2) == pytest.approx(2.5, rel=1e-12)  # halfway in log r
    assert per_exit_at(e, 1e-5) == 4.0 and per_exit_at(e, 1.0) == 1.0


def _cfg(ff: bool) -> dict:
    with open(ROOT / "config/smoke.yaml") as f:
        cfg = yaml.safe_load(f)
    cfg["engine"]["fastforward"] = {"enabled": ff}
    return cfg


def test_fast_forward_compliance_runs_are_costed_by_exits_capped_at_fixed_step():
    c = 1e-7
    fixed_step = estimate(_cfg(True), c)["core_hours"]
    # no fast-forward: per step
    assert estimate(_cfg(False), c, per_exit={("fixed", "lagged"): {1e-2: 1e-9}})["core_hours"] == fixed_step
    capped = estimate(_cfg(True), c, per_exit={("fixed", "lagged"): {1e-2: 1e3}})["core_hours"]
    assert capped == pytest.approx(fixed_step, rel=1e-12)
    e = 1e-9
    cfg = _cfg(True)
    expect = 0.0
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        s = c * p.droplets.n * planned_steps(p)
        if p.driving.mode == "compliance":
            s = min(s, e * p.droplets.n * (p.run.exits + p.run.transient_exits))
        expect += s
    got = estimate(cfg, c, per_exit={("fixed", "lagged"): {1e-2: e}})["core_hours"]
    assert got == pytest.approx(expect / 3600, rel=1e-12) and got < fixed_step
    assert math.isfinite(got)


def test_per_exit_costs_come_from_fast_forward_compliance_runs_only():
    from hopperflow.cost import measured_cost_per_droplet_exit

    def run(mode, ff, rate, cpu, exits):
        drv = {"mode": mode, "rate": rate} if mode == "compliance" else {"mode": mode, "g": 0.01}
        p = load_params({"droplets": {"n": 100}, "driving": drv, "fastforward": {"enabled": ff}})
        return {"cpu": cpu, "p": p, "steps": 10**5, "exits": exits, "jumped": 1.0}

    runs = [run("compliance", True, 1e-3, 10.0, 100), run("compliance", True, 1e-3, 30.0, 100),
            run("compliance", True, 1e-3, 20.0, 100), run("compliance", False, 1e-3, 1e3, 100),
            run("fixed", True, 1e-3, 1e3, 100), run("compliance", True, 1e-2, 5.0, 50)]
    assert measured_cost_per_droplet_exit(runs) == {1e-3: pytest.approx(20.0 / 1e4), 1e-2: pytest.approx(1e-3)}
    # adaptive steps are their own cost model: neither kind of run costs the other
    adaptive = dict(run("compliance", True, 1e-3, 4.0, 100), p=load_params(
        {"droplets": {"n": 100}, "driving": {"mode": "compliance", "rate": 1e-3}, "fastforward": {"enabled": True},
         "integrator": {"step": "adaptive"}}))
    assert measured_cost_per_droplet_exit(runs + [adaptive]) == measured_cost_per_droplet_exit(runs)
    assert measured_cost_per_droplet_exit(runs + [adaptive], "adaptive") == {1e-3: pytest.approx(4.0 / 1e4)}


def test_points_measured_with_another_seed_are_costed_at_their_measured_cpu():
    from hopperflow.cost import measured_cost_by_point, point_key

    cfg = _cfg(True)
    cfg["seeds"] = [1, 2, 3]
    pts = [load_params(engine_config(cfg, pt)) for pt in all_points(cfg)]
    seed1 = [p for p in pts if p.run.seed == 1]
    first = seed1[0]
    # three other seeds of the first point measured, with another checkpoint interval: the median is used
    runs = [{"cpu": cpu, "p": first.replace({"run.seed": seed, "run.checkpoint_every_s": 5.0})}
            for cpu, seed in ((100.0, 7), (300.0, 8), (200.0, 9))]
    by_point = measured_cost_by_point(runs)
    assert by_point == {point_key(first): 200.0}
    c = 1e-7
    est = estimate(cfg, c, by_point=by_point)
    same = [p for p in pts if point_key(p) == point_key(first)]
    assert est["measured_points"] == len(same) == 3  # one per seed
    rest = sum(c * p.droplets.n * planned_steps(p) for p in pts if point_key(p) != point_key(first))
    assert est["core_hours"] == pytest.approx((3 * 200.0 + rest) / 3600, rel=1e-12)
    # another scheme is another point
    other = {"cpu": 1.0, "p": first.replace({"integrator.viscous": "exact" if first.integrator.viscous == "lagged"
                                                                   else "lagged"})}
    assert estimate(cfg, c, by_point=measured_cost_by_point([other]))["measured_points"] == 0


def test_fixed_g_runs_are_costed_by_their_expected_length_and_the_step_mode_factor():
    """A fixed-g point measured with other stop rules: its flux, clog rate and CPU per time give the planned
    run's length (the first of max_time, its exits, its clogs) and cost; adaptive steps at a point measured
    only at fixed step take the adaptive/fixed factor measured at another point."""
    from hopperflow.cost import planned_time, point_rates, step_mode_factor

    def run(g, step, cpu, time, exits, clogs, **stops):
        p = load_params({"droplets": {"n": 100}, "driving": {"mode": "fixed", "g": g},
                         "integrator": {"step": step}, "run": {"exits": 50, "clogs": 5, "max_time": 1e5, **stops}})
        return {"cpu": cpu, "p": p, "steps": 10**5, "exits": exits, "jumped": 0.0, "time": time, "clogs": clogs}

    runs = [run(0.01, "fixed", 100.0, 1e4, 200, 10), run(0.02, "fixed", 50.0, 1e4, 400, 2),
            run(0.02, "adaptive", 10.0, 1e4, 380, 2)]
    rates = point_rates(runs)
    assert step_mode_factor(runs) == pytest.approx(0.2)
    planned = load_params({"droplets": {"n": 100}, "driving": {"mode": "fixed", "g": 0.01},
                           "run": {"exits": 1000, "transient_exits": 100, "clogs": 20, "max_time": 1e6}})
    own = rates[planned.digest(exclude=("run.seed", "run.checkpoint_every_s", "run.exits", "run.transient_exits",
                                         "run.clogs", "run.max_time"))]
    assert own["flux"] == pytest.approx(0.02) and own["clog_rate"] == pytest.approx(1e-3)
    assert planned_time(planned, own) == pytest.approx(2e4)  # 20 clogs come before 1100 exits (5.5e4)
    est = estimate(_cfg(False), 1e-6, runs=runs)
    assert est["step_mode_factor"] == pytest.approx(0.2) and est["timed_points"] == 0  # smoke's points differ


def test_a_results_folder_of_adaptive_runs_only_gets_a_clear_refusal(monkeypatch, tmp_path, capsys):
    from hopperflow import cli, cost

    p = load_params({"droplets": {"n": 100}, "integrator": {"step": "adaptive"}})
    monkeypatch.setattr(cost, "measured_runs", lambda *a: [{"cpu": 1.0, "p": p, "steps": 10**5, "exits": 10,
                                                           "time": 1e3, "clogs": 0, "jumped": 0.0}])
    with pytest.raises(ValueError, match="no finished runs"):
        cost.measured_cost_per_droplet_step("b", "r", cost.measured_runs())
    wf = tmp_path / "wf.yaml"
    wf.write_text((ROOT / "config/smoke.yaml").read_text())
    assert cli.main(["estimate-cost", str(wf), "--benchmarks", "b", "--runs", "r"]) == 2
    err = capsys.readouterr().err
    assert "cost per droplet-step" in err and "integrator.step: fixed" in err and len(err.strip().splitlines()) == 1


def test_each_scene_is_costed_with_its_own_engine():
    """A scene whose override changes the viscous scheme or the kind of step is costed with its own: the
    factor applies to its points only, and its fast-forward compliance runs take the per-exit cost measured
    with its kind of step."""
    c, e_fixed, e_adaptive = 1e-7, 1e-9, 1e-10
    cfg = _cfg(True)
    cfg["engine"]["integrator"]["viscous"] = "lagged"
    cfg["scenes"]["gravtime"]["engine"] = {"integrator": {"viscous": "exact", "step": "adaptive"}}
    per_exit = {("fixed", "lagged"): {1e-2: e_fixed}, ("adaptive", "lagged"): {1e-2: e_adaptive}}
    expect = 0.0
    for pt in all_points(cfg):
        p = load_params(engine_config(cfg, pt))
        f = 3.0 if p.integrator.viscous == "exact" else 1.0
        s = c * f * p.droplets.n * planned_steps(p)
        if p.driving.mode == "compliance":
            e = e_adaptive if p.integrator.step == "adaptive" else e_fixed
            s = min(s, e * f * p.droplets.n * (p.run.exits + p.run.transient_exits))
        expect += s
    assert {load_params(engine_config(cfg, pt)).integrator.viscous for pt in all_points(cfg)} == {"lagged", "exact"}
    got = estimate(cfg, {"lagged": c}, 3.0, per_exit)["core_hours"]
    assert got == pytest.approx(expect / 3600, rel=1e-12)
    assert estimate(cfg, c, 3.0, per_exit, scheme="lagged")["core_hours"] == got  # one number, its scheme named
    # measured with the exact solve instead: the lagged points take 1/3 of it
    exact_only = {("fixed", "exact"): {1e-2: e_fixed}, ("adaptive", "exact"): {1e-2: e_adaptive}}
    cheaper = estimate(cfg, {"exact": c}, 3.0, exact_only)["core_hours"]
    assert cheaper < got
