"""CF-1.8 metadata of every NetCDF the package writes (run, packing, figure summaries), checked by the IOOS
compliance checker; run files written before the samples' coordinate was renamed are still read."""

import json
import warnings

import numpy as np
import pytest
import xarray as xr
from conftest import SMALL, params

from hopperflow import experiment_summary, summaries
from hopperflow.analysis.observables import run_samples, run_values
from hopperflow.cost import measured_runs
from hopperflow.errors import OutputError
from hopperflow.experiments import load_experiment
from hopperflow.output import int32, run_dataset, write_atomic
from hopperflow.packing import load_packing
from hopperflow.preflight import TITLES, input_file
from hopperflow.run import make_run, simulate
from hopperflow.runfile import SAMPLE_TIME, open_run
from hopperflow.state import S_STEPS

# a short compliance run on the 60-droplet packing
RUN = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-2, "stiffness": 1e-3},
       "run": {"exits": 10, "transient_exits": 3, "sample_dt": 10.0, "snapshot_times": [0.0, 100.0]}}
INTEGER_VARIABLES = ("droplet_id", "clog_exits", "arch_size", "arch_droplet_id", "snapshot_droplet_id", "n_steps",
                     "n_neighbour_rebuilds", "n_step_redos", "n_droplets_left", "exit")


@pytest.fixture(scope="module")
def files(small_packing, tmp_path_factory):
    """A run, its packing and four summaries made from them: kind -> path."""
    d = tmp_path_factory.mktemp("netcdf")
    run = d / "run.nc"
    simulate(params(RUN), run, packing=small_packing)
    out = {"run": run, "packing": small_packing}
    for name, ds in (("gravtime", summaries.summarize_gravtime([run])), ("simpdf", summaries.summarize_simpdf([run])),
                     ("chamber", summaries.summarize_chamber(small_packing)),
                     ("experiments", experiment_summary.summarize_experiments([run], bootstrap=2))):
        out[name] = d / f"{name}.nc"
        write_atomic(ds, out[name])
    return out


def cf_check(path, tmp_path) -> dict:
    """The checker's cf:1.8 report of ``path``: {"errors": [...], "warnings": [...]} (failed checks' messages)."""
    with warnings.catch_warnings():  # the checker's plugins announce their own deprecations on import
        warnings.simplefilter("ignore", DeprecationWarning)
        runner = pytest.importorskip("compliance_checker.runner")
        runner.CheckSuite.load_all_available_checkers()
    report = tmp_path / f"{path.stem}.json"
    runner.ComplianceChecker.run_checker(str(path), ["cf:1.8"], 0, "normal", output_filename=str(report),
                                         output_format="json")
    res = json.loads(report.read_text())["cf:1.8"]

    def failed(key):
        return [f"{r['name']}: {m}" for r in res[key] if r["value"][0] < r["value"][1] for m in r["msgs"]]

    return {"errors": failed("high_priorities"), "warnings": failed("medium_priorities")}


@pytest.mark.parametrize("kind", ["run", "packing", "gravtime", "simpdf", "chamber", "experiments"])
def test_each_kind_of_file_passes_the_cf_check(files, kind, tmp_path):
    report = cf_check(files[kind], tmp_path)
    assert report["errors"] == [], "\n".join(report["errors"])
    ds = xr.open_dataset(files[kind], engine="netcdf4")
    assert ds.attrs["Conventions"] == "CF-1.8" and "Clogging and avalanches" in ds.attrs["references"]
    assert ds.attrs["history"][:4].isdigit() and ds.attrs["history"].endswith("Z", 0, 20)
    assert ds.attrs["title"] == TITLES["summary" if kind not in ("run", "packing") else kind]
    ds.close()


def test_the_check_finds_the_old_errors(tmp_path):
    """Not vacuous: an int64 variable, an unparseable unit and a coordinate named time are reported."""
    pytest.importorskip("compliance_checker")
    old = xr.Dataset({"n": ("time", np.arange(3, dtype=np.int64), {"units": "1", "long_name": "n"})},
                     coords={"time": ("time", [0.0, 1.0, 2.0], {"units": "simulation length^2", "long_name": "t"})})
    old.to_netcdf(tmp_path / "old.nc")
    errors = "\n".join(cf_check(tmp_path / "old.nc", tmp_path)["errors"])
    assert "int64" in errors and "UDUNITS" in errors and "time" in errors


def test_run_file_names_types_and_provenance(files):
    ds = xr.open_dataset(files["run"], engine="netcdf4")
    assert SAMPLE_TIME in ds.dims and "time" not in ds.variables and "time" not in ds.dims
    assert ds.g.dims == (SAMPLE_TIME,) and ds[SAMPLE_TIME].attrs["units"] == "1"
    assert "b_droplet <R> / F0" in ds[SAMPLE_TIME].attrs["long_name"]
    for name in INTEGER_VARIABLES:
        assert ds[name].dtype == np.int32, name
    assert np.array_equal(ds.exit.values, np.arange(ds.sizes["exit"]))
    assert list(ds.steady.attrs["flag_values"]) == [0, 1] and ds.steady.attrs["flag_meanings"] == "transient steady"
    for key in ("hopperflow_version", "git_commit", "numpy_version", "numba_version", "python_version"):
        assert ds.attrs[key], key
    assert ds.attrs["numpy_version"] == np.__version__
    for name in ds.coords:
        assert "_FillValue" not in ds[name].encoding or ds[name].encoding["_FillValue"] is None, name
    ds.close()


def test_packing_keeps_what_load_packing_and_the_workflow_read(files):
    p = params(SMALL)
    ds = xr.open_dataset(files["packing"], engine="netcdf4")
    assert ds.droplet_id.dtype == np.int32 and ds.attrs["title"] == TITLES["packing"]
    for key in ("config", "settled", "seed", "packing_droplets_n", "packing_hopper_exit_width"):
        assert key in ds.attrs, key
    ds.close()
    pk = load_packing(files["packing"], p)
    assert pk["ids"].dtype == np.int64 and isinstance(pk["settled"], bool)
    assert input_file(files["packing"], "packing") == files["packing"]


def test_summaries_are_recognised_as_summaries(files):
    for kind in ("gravtime", "simpdf", "chamber", "experiments"):
        assert input_file(files[kind], "summary") == files[kind]


@pytest.fixture(scope="module")
def legacy_run(files, tmp_path_factory):
    """The run file as written before the rename: samples on a dimension and coordinate named ``time``."""
    path = tmp_path_factory.mktemp("legacy") / "run.nc"
    xr.load_dataset(files["run"], engine="netcdf4").rename({SAMPLE_TIME: "time"}).to_netcdf(path)
    with xr.open_dataset(path, engine="netcdf4") as ds:
        assert "time" in ds.dims and SAMPLE_TIME not in ds.variables
    return path


def test_open_run_gives_legacy_files_todays_names(files, legacy_run):
    new, old = open_run(files["run"]), open_run(legacy_run)
    assert "time" not in old.variables and old.g.dims == (SAMPLE_TIME,)
    for k in list(new.data_vars) + list(new.coords):
        assert np.array_equal(new[k].values, old[k].values, equal_nan=True), k
    with open_run(legacy_run, lazy=True) as lazy:
        assert np.array_equal(lazy[SAMPLE_TIME].values, new[SAMPLE_TIME].values)


def _same(a: xr.Dataset, b: xr.Dataset):
    assert set(a.variables) == set(b.variables)
    for k in a.variables:
        x, y = a[k].values, b[k].values
        assert np.array_equal(x, y, equal_nan=True) if x.dtype.kind in "fiu" else (x == y).all(), k


def test_readers_give_the_same_results_on_a_legacy_run_file(files, legacy_run, tmp_path):
    new, old = files["run"], legacy_run
    _same(summaries.summarize_gravtime([new]), summaries.summarize_gravtime([old]))
    _same(summaries.summarize_gravity([new]), summaries.summarize_gravity([old]))
    _same(summaries.summarize_simpdf([new]), summaries.summarize_simpdf([old]))
    a, b = load_experiment(new), load_experiment(old)
    assert np.array_equal(a.exit_times, b.exit_times) and a.phi == b.phi and np.isfinite(a.phi)
    oa, ob = run_values(open_run(new)), run_values(open_run(old))
    assert oa.keys() == ob.keys() and all(np.array_equal(oa[k], ob[k], equal_nan=True) for k in oa)
    sa, sb = run_samples(open_run(new)), run_samples(open_run(old))
    assert all(np.array_equal(sa[k], sb[k]) for k in sa)
    # cost: a benchmark file beside each run
    for name, src in (("new", new), ("old", old)):
        (tmp_path / "runs").mkdir(exist_ok=True)
        (tmp_path / "bench").mkdir(exist_ok=True)
        (tmp_path / "runs" / f"{name}.nc").write_bytes(src.read_bytes())
        (tmp_path / "bench" / f"{name}.tsv").write_text("s\tcpu_time\n1.5\t1.25\n")
    got = measured_runs(tmp_path / "bench", tmp_path / "runs")
    assert [r["steps"] for r in got] == [int(open_run(new).n_steps)] * 2


def test_int32_keeps_values_and_refuses_what_does_not_fit():
    vals = np.array([-(2**31), -1, 0, 2**31 - 1], np.int64)
    out = int32(vals, "ids")
    assert out.dtype == np.int32 and np.array_equal(out, vals)
    assert int32([], "empty").dtype == np.int32
    for bad in ([2**31], [-(2**31) - 1], [0.5]):
        with pytest.raises(OutputError, match="cannot store ids as int32"):
            int32(np.array(bad), "ids")


def test_a_run_whose_counter_overflows_int32_is_refused(small_packing):
    run = make_run(params(RUN), small_packing)
    run.packing_source = "test"
    run.e.stats[S_STEPS] = 2**31
    with pytest.raises(OutputError, match="n_steps"):
        run_dataset(run)
