"""From the workflow config to points (sweeps.py): per-scene engine settings, seeds and stop rules,
and which points and packings scenes share."""

import copy

import pytest
import yaml

from hopperflow import sweeps
from hopperflow.figures.registry import scene_reads
from hopperflow.params import ConfigError

BASE = yaml.safe_load(open("config/smoke.yaml"))
BASE["scenes"].pop("clogging")  # the paper's scenes alone (the clogging scene runs a model of its own)


def _cfg(**scene_settings):
    cfg = copy.deepcopy(BASE)
    for scene, extra in scene_settings.items():
        cfg["scenes"][scene].update(extra)
    return cfg


def _names(cfg, scene=None):
    pts = sweeps.scene_points(cfg, scene) if scene else sweeps.all_points(cfg)
    return {p.name for p in pts}


def test_no_override_keeps_todays_names():
    names = _names(BASE)
    assert "compliance/w1.4_r0.01_s0.001_seed1" in names and not any("_v" in n for n in names)
    # seeds 2 to 4: the accuracy and the scenes studies
    assert set(sweeps.packings(BASE)) == {"w1.4_seed1", "w2_seed1", "w1.4_seed2", "w1.4_seed3", "w1.4_seed4"}
    # an override that repeats the top level's values is no override
    same = _cfg(gravity={"engine": {"droplets": {"n": BASE["engine"]["droplets"]["n"]}},
                         "compliance": {"exits": BASE["compliance"]["exits"]}})
    assert _names(same) == names


def test_an_engine_override_gets_its_own_points_and_keeps_the_others():
    outlet = {"hopper": {"outlet_length": 5.0, "outlet_walls": True}}
    cfg = _cfg(gravity={"engine": outlet})
    grav = _names(cfg, "gravity")
    assert all(n.split("_")[-1].startswith("v") for n in grav)
    assert _names(cfg, "alpha") == _names(BASE, "alpha")  # alpha still reads the plain runs
    pt = sweeps.scene_points(cfg, "gravity")[0]
    assert sweeps.engine_config(cfg, pt)["hopper"]["outlet_length"] == 5.0
    assert sweeps.engine_config(cfg, sweeps.scene_points(cfg, "alpha")[0])["hopper"].get("outlet_length") is None
    # the outlet keys do not change a packing: the override's points share the plain packings
    assert {p.packing for p in sweeps.scene_points(cfg, "gravity")} <= set(sweeps.packings(BASE))
    # two scenes with the same override share their common points
    both = _cfg(gravity={"engine": outlet}, alpha={"engine": copy.deepcopy(outlet)})
    shared = _names(both, "gravity") & _names(both, "alpha")
    assert shared and shared == {n for n in _names(both, "gravity") if "/w" in n and "_r" in n}


def test_a_droplets_or_hopper_override_gets_its_own_packings():
    cfg = _cfg(simpdf={"engine": {"droplets": {"n": 30}}})
    pk = sweeps.packings(cfg)
    own = {p.packing for p in sweeps.scene_points(cfg, "simpdf")}
    assert len(own) == 1 and next(iter(own)).startswith("w1.4_seed1_p") and own <= set(pk)
    w, seed, variant = pk[next(iter(own))]
    assert sweeps.packing_config(cfg, w, seed, variant)["droplets"]["n"] == 30
    assert sweeps.packing_config(cfg, w, seed)["droplets"]["n"] == BASE["engine"]["droplets"]["n"]


def test_scene_seeds_and_stop_rules():
    cfg = _cfg(gravity={"seeds": [1, 2, 3], "fixed": {"clogs": 7}})
    grav = sweeps.scene_points(cfg, "gravity")
    assert {p.seed for p in grav} == {1, 2, 3}
    fixed = [p for p in grav if p.kind == "fixed"]
    assert all(p.variant for p in fixed) and sweeps.engine_config(cfg, fixed[0])["run"]["clogs"] == 7
    # the compliance runs keep the top level's stop rules: seeds 1 are shared with alpha
    assert not any(p.variant for p in grav if p.kind == "compliance")
    assert _names(cfg, "alpha") <= _names(cfg)


def test_a_bad_override_is_refused_naming_the_scene_key():
    cfg = _cfg(gravity={"engine": {"hopper": {"outlet_walls": True}}})
    with pytest.raises(ConfigError, match=r"^scenes\.gravity\.engine: hopper\.outlet_walls"):
        sweeps.validate_points(cfg, scene_reads())
    cfg = _cfg(alpha={"engine": {"droplets": {"m": 3}}})
    with pytest.raises(ConfigError, match=r"scenes\.alpha\.engine: .*droplets\.m"):
        sweeps.validate_points(cfg, scene_reads())


@pytest.mark.parametrize("override, message", [
    ({"droplets": 5}, r"scenes\.gravity\.engine\.droplets: must be a mapping"),
    ({"hopper": None}, r"scenes\.gravity\.engine\.hopper: must be a mapping"),
    ([1, 2], r"scenes\.gravity\.engine: must be a mapping"),
    ({"run": {"seed": 3}}, r"scenes\.gravity\.engine\.run\.seed: set by each point"),
    ({"driving": {"rate": 1e-3}}, r"scenes\.gravity\.engine\.driving\.rate: set by each point"),
    ({"hopper": {"exit_width": 2.0}}, r"scenes\.gravity\.engine\.hopper\.exit_width: set by each point"),
])
def test_a_malformed_override_is_one_line_not_a_traceback(override, message):
    with pytest.raises(ConfigError, match=message):
        sweeps.validate_points(_cfg(gravity={"engine": override}), scene_reads())


def test_writing_a_default_value_forks_no_run():
    # packing.v_settle is written at its default: the same model, the same files
    cfg = _cfg(gravity={"engine": {"packing": {"v_settle": 1.0e-4}, "hopper": {"outlet_walls": False}}})
    assert _names(cfg) == _names(BASE) and set(sweeps.packings(cfg)) == set(sweeps.packings(BASE))


def test_gravtime_runs_every_seed_of_its_scene():
    cfg = _cfg(gravtime={"seeds": [1, 2, 3]})
    assert {p.seed for p in sweeps.scene_points(cfg, "gravtime")} == {1, 2, 3}


def test_a_sweep_is_the_product_of_its_axes_or_its_points_listed():
    cfg = copy.deepcopy(BASE)
    cfg["scenes"]["mine"] = {"sweeps": {
        "grid": {"driving": "fixed", "exit_width": [1.4, 1.6, 1.8], "g": [0.01, 0.1]},
        "listed": {"driving": "compliance", "points": [{"exit_width": 1.5, "rate": 1e-2, "stiffness": 1e-3},
                                                        {"exit_width": 2.5, "rate": 3e-2, "stiffness": 1e-3}]}},
        "seeds": [7]}
    names = [p.name for p in sweeps.scene_points(cfg, "mine")]
    assert names == [f"fixed/w{w}_g{g}_seed7" for w in (1.4, 1.6, 1.8) for g in (0.01, 0.1)] + [
        "compliance/w1.5_r0.01_s0.001_seed7", "compliance/w2.5_r0.03_s0.001_seed7"]
    sweeps.validate_points(cfg, scene_reads())
    assert sweeps.scene_axis(cfg, "mine", "exit_width") == [1.4, 1.5, 1.6, 1.8, 2.5]
    assert sweeps.scene_axis(cfg, "mine", "stiffness") == 1e-3 and sweeps.scene_axis(cfg, "mine", "g", "grid") == [
        0.01, 0.1]
    assert sweeps.run_scenes(cfg)[-1] == "mine"  # after the paper's, in the config's order


def test_a_point_two_sweeps_share_is_one_run_and_seeds_can_be_the_first_n():
    alpha = sweeps.scene_points(BASE, "alpha")  # w 1.4 and 2, r 1e-2 at s 1e-3 is in both sweeps
    assert len(alpha) == len(set(alpha)) == 2 * (2 + 2 - 1) * len(BASE["seeds"])
    cfg = copy.deepcopy(BASE)
    cfg["seeds"] = [5, 6, 7]
    cfg["scenes"]["gravtime"]["seeds"] = 2
    assert {p.seed for p in sweeps.scene_points(cfg, "gravtime")} == {5, 6}
    assert [p.seed for p in sweeps.scene_points(cfg, "intervala")] == [5]  # seeds: 1 in the smoke config


def test_snapshots_make_a_scenes_own_tagged_points():
    pt = sweeps.scene_points(BASE, "intervala")[0]
    assert pt.tag == "intervala" and pt.name.startswith("compliance/intervala_")
    run = sweeps.engine_config(BASE, pt)["run"]
    assert run["transient_snapshots"] == 40 and run["transient_snapshot_dt"] == 5.0
    simpic = sweeps.engine_config(BASE, sweeps.scene_points(BASE, "simpic")[0])["run"]
    assert simpic["transient_snapshots"] == 1 and "transient_snapshot_dt" not in simpic


@pytest.mark.parametrize("sweep, message", [
    ({"driving": "fixed", "exit_width": 1.4, "g": 0.01, "rate": 1e-3},
     r"^scenes\.mine\.sweeps\.s: rate is not an axis of fixed runs \(they take exit_width, g\)$"),
    ({"driving": "compliance", "exit_width": 1.4, "rate": 1e-3},
     r"^scenes\.mine\.sweeps\.s: compliance runs need stiffness \(a value or a list\), or points$"),
    ({"driving": "fixed", "exit_width": 1.4, "points": [{"exit_width": 1.4, "g": 0.01}]},
     r"^scenes\.mine\.sweeps\.s: give either its axes \(exit_width\) or its points, not both$"),
    ({"driving": "fixed", "points": [{"exit_width": 1.4}]},
     r"^scenes\.mine\.sweeps\.s\.points\[0\]: each point gives exactly exit_width, g \(got exit_width\)$"),
])
def test_a_sweep_without_its_drivings_axes_is_refused_naming_it(sweep, message):
    cfg = copy.deepcopy(BASE)
    cfg["scenes"]["mine"] = {"sweeps": {"s": sweep}}
    with pytest.raises(ConfigError, match=message):
        sweeps.validate_points(cfg, scene_reads())


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["scenes"]["simpdf"]["sweeps"]["rates"].update(driving="fixed", g=0.01, rate=None),
     r"^scenes\.simpdf\.sweeps: its figure reads compliance runs \(got fixed\)$"),
    (lambda c: c["scenes"]["gravity"]["sweeps"].pop("fixed"),
     r"^scenes\.gravity\.sweeps: its figure reads compliance and fixed runs \(got compliance\)$"),
    (lambda c: c["scenes"]["intervala"]["sweeps"]["run"].update(rate=[1e-2, 3e-2]),
     r"^scenes\.intervala\.sweeps: its figure draws one point \(got 2\)$"),
    (lambda c: c["scenes"]["intervala"].update(seeds=[1, 2]),
     r"^scenes\.intervala\.seeds: its figure draws one run \(give seeds: 1\)$"),
    (lambda c: c["scenes"]["alpha"]["sweeps"]["stiffnesses"].update(rate=[1e-2, 3e-2]),
     r"^scenes\.alpha\.sweeps\.stiffnesses\.rate: one value \(the panel's fixed rate\)$"),
    (lambda c: c["scenes"]["alpha"]["sweeps"].update(panel=c["scenes"]["alpha"]["sweeps"].pop("rates")),
     r"^scenes\.alpha\.sweeps: its two panels read the sweeps rates and stiffnesses \(missing rates\)$"),
    (lambda c: c["scenes"].update(clogging={"sweeps": {"s": {"driving": "compliance", "exit_width": 1.4,
                                                            "rate": 1e-3, "stiffness": 1e-4}}}),
     r"^scenes\.clogging\.sweeps: its figure reads fixed runs \(got compliance\)$"),
    (lambda c: c["scenes"]["gravtime"].update(seeds=3),
     r"^scenes\.gravtime\.seeds = 3: the config has only 1 seeds to take the first of$"),
    (lambda c: c["scenes"].update({"my scene": c["scenes"]["gravtime"]}),
     r"^scenes\.my scene: a scene's name is letters, digits and underscores, from a letter$"),
])
def test_a_paper_scene_whose_sweeps_its_figure_cannot_read_is_refused(edit, message):
    """Each summary declares what it reads of its scene's sweeps (figures.registry: Summary.reads); the check
    runs them, and knows no scene by name."""
    cfg = copy.deepcopy(BASE)
    edit(cfg)
    for sw in cfg["scenes"]["simpdf"]["sweeps"].values():
        if sw.get("rate", 0) is None:
            del sw["rate"], sw["stiffness"]
    with pytest.raises(ConfigError, match=message):
        sweeps.validate_points(cfg, scene_reads())
