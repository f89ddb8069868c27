"""One definition of every observable (analysis.observables): censored clogging statistics against their known
answers, flowing intervals, resampling streams keyed by what they resample, and no second definition anywhere."""

import ast
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from hopperflow import summaries
from hopperflow.analysis import claims, ensemble
from hopperflow.analysis import observables as obs

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "hopperflow"
GAP = 500.0  # a clog's duration in the synthetic runs (detection and reset), far above any flowing interval


def _fixed_run(sizes, tail: int, stop: str = "max_time") -> xr.Dataset:
    """A fixed-g run file's clogging variables: avalanches of ``sizes`` droplets (one per time unit), each
    followed by a clog lasting GAP, then ``tail`` droplets before the run ends (censored)."""
    t, clog, unclog, now = [], [], [], 0.0
    for s in sizes:
        for _ in range(int(s)):
            now += 1.0
            t.append(now)
        clog.append(now)
        now += GAP
        unclog.append(now)
    for _ in range(tail):
        now += 1.0
        t.append(now)
    return xr.Dataset(
        {"exit_time": ("exit", np.array(t, float)), "steady": ("exit", np.ones(len(t), np.int8)),
         "droplet_id": ("exit", np.arange(len(t))), "clog_exits": ("clog", np.asarray(sizes, np.int64)),
         "clog_time": ("clog", np.array(clog, float)), "unclog_time": ("clog", np.array(unclog, float)),
         "final_time": now + 0.5},
        attrs={"driving_mode": "fixed", "transient_end_time": 0.0, "stop_reason": stop,
               "config": yaml.safe_dump({"clog": {"quiet_time": 100.0}})})


def _bernoulli_run(rng, p: float, droplets: int) -> xr.Dataset:
    """A run of ``droplets`` droplets, each followed by a clog with probability p (a run capped by max_time)."""
    clogs = np.flatnonzero(rng.random(droplets) < p)
    sizes = np.diff(np.r_[-1, clogs]) if clogs.size else np.zeros(0, int)
    return _fixed_run(sizes, droplets - int(sizes.sum()))


def test_p_clog_counts_the_droplets_after_the_last_clog():
    ds = _fixed_run([10, 30], tail=60)
    assert obs.clog_counts(ds) == (2, 100)
    assert obs.p_clog_run(ds) == pytest.approx(2 / 100)
    assert obs.p_clog_uncensored(ds) == pytest.approx(2 / 40)  # the old estimate drops the 60 after the last
    sizes, seen = obs.avalanche_sizes(ds)
    assert sizes.tolist() == [10, 30, 60] and seen.tolist() == [True, True, False]


def test_no_clog_gives_zero_with_its_exact_upper_bound():
    ds = _fixed_run([], tail=300)
    assert obs.p_clog_run(ds) == 0.0
    lo, hi = obs.p_clog_exact([obs.clog_counts(ds)])
    assert lo == 0.0 and hi == pytest.approx(-math.log(0.05) / 300)  # about 3/300, the rule of three
    assert math.isinf(obs.mean_avalanche([obs.clog_counts(ds)] * 4).estimate)


def test_a_run_that_stops_on_its_last_clog_has_nothing_censored():
    sizes, seen = obs.avalanche_sizes(_fixed_run([5, 7], tail=0, stop="clogs"))
    assert sizes.tolist() == [5, 7] and seen.all()


def test_the_censored_p_clog_is_unbiased_where_the_old_estimate_is_not():
    """Short capped runs (200 droplets, P = 0.01: two clogs a run) are where dropping the censored droplets
    biases P_clog upward; clogs over droplets passed is unbiased (k is binomial in the droplets)."""
    rng = np.random.default_rng(3)
    P, runs = 0.01, [_bernoulli_run(rng, 0.01, 200) for _ in range(2000)]
    new = obs.p_clog([obs.clog_counts(ds) for ds in runs]).estimate
    old = np.mean([obs.p_clog_uncensored(ds) for ds in runs])
    se = math.sqrt(P / (2000 * 200))  # of the pooled new estimate
    assert new == pytest.approx(P, abs=3 * se)
    assert old > 1.5 * P  # the old estimate of the same runs, far above


def test_the_interval_of_p_clog_over_eight_runs_covers_near_its_level():
    """The ratio estimator's t interval over 8 runs of 2000 droplets at P = 0.005 (10 clogs a run)."""
    rng = np.random.default_rng(4)
    P, covered, trials = 0.005, 0, 400
    for _ in range(trials):
        k = rng.binomial(2000, P, 8)
        lo, hi = obs.p_clog(np.c_[k, np.full(8, 2000)], replicates=10).interval(0.95)
        covered += lo <= P <= hi
    assert abs(covered / trials - 0.95) <= 3 * math.sqrt(0.05 * 0.95 / trials)


def test_the_mean_avalanche_size_is_one_over_p_clog():
    counts = [(3, 300), (5, 420), (2, 250), (4, 380)]
    pc, s = obs.p_clog(counts), obs.mean_avalanche(counts)
    assert s.estimate == pytest.approx(1350 / 14) and s.estimate == pytest.approx(1 / pc.estimate)
    assert s.se == pytest.approx(pc.se / pc.estimate**2)


def test_kaplan_meier_by_hand_and_against_the_geometric_survival():
    runs = [(np.array([2, 3]), np.array([True, True])), (np.array([3, 5]), np.array([False, True])),
            (np.array([7]), np.array([False]))]
    s, surv = obs.avalanche_survival(runs)
    # at risk 5, one ends at 2: 4/5; at 3 (the censored 3 still at risk) 4, one ends: 3/5; at 5, 2 at risk
    # (5 and the censored 7), one ends: 3/10, which holds to the censored 7
    assert s.tolist() == [2, 3, 5, 7] and surv.tolist() == pytest.approx([1.0, 0.8, 0.6, 0.3])
    assert obs.avalanche_survival(runs, sizes=[0, 4, 6])[1].tolist() == pytest.approx([1.0, 0.6, 0.3])
    rng = np.random.default_rng(5)
    every = [obs.avalanche_sizes(_bernoulli_run(rng, 0.1, 60)) for _ in range(800)]
    s, surv = obs.avalanche_survival(every)
    for size in (5, 10, 20):  # a clog follows each droplet with probability 0.1: P(S >= s) = 0.9**(s - 1)
        assert surv[np.searchsorted(s, size)] == pytest.approx(0.9 ** (size - 1), abs=0.03)


def test_fixed_g_intervals_are_flowing_only_and_compliance_keeps_its_clogs():
    ds = _fixed_run([10, 30], tail=60)
    iv = obs.exit_intervals(ds)
    assert iv.size == 99 - 2 and (iv == 1.0).all()  # the two intervals across a clog (GAP + 1) are gone
    ds.attrs["driving_mode"] = "compliance"
    iv = obs.exit_intervals(ds)
    assert iv.size == 99 and (iv > GAP).sum() == 2  # compliance: its clogs are the avalanches


def test_a_keyed_stream_depends_on_its_key_only():
    a = ensemble.keyed_rng("gravity", "p_clog", {"w": 1.4, "g": 0.001}).random(3)
    b = ensemble.keyed_rng("gravity", "p_clog", {"g": 0.001, "w": 1.4}).random(3)  # order of the point's keys
    c = ensemble.keyed_rng("gravity", "p_clog", {"w": 1.4, "g": 0.002}).random(3)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.array_equal(a, ensemble.keyed_rng("gravity", "p_clog", {"w": 1.4, "g": 0.1 / 100}).random(3))


def _variant(src: Path, dest: Path, seed: int, rate: float | None = None) -> Path:
    """A copy of a run file posing as another seed (every fifth exit dropped, from a place the seed sets, so the
    runs of a point differ and their bootstrap depends on its stream), and at another rate if given."""
    ds = xr.load_dataset(src)
    keep = np.flatnonzero(np.arange(ds.sizes["exit"]) % 5 != seed % 5)
    ds = ds.isel(exit=keep)
    cfg = yaml.safe_load(ds.attrs["config"])
    cfg["run"]["seed"] = seed
    if rate is not None:
        cfg["driving"]["rate"] = rate
    ds.attrs["config"] = yaml.safe_dump(cfg)
    ds.to_netcdf(dest)
    return dest


def test_adding_a_rate_leaves_every_other_points_summary_bit_for_bit(smoke_dir, tmp_path):
    """Four runs per point (so that every bootstrap over runs is drawn), then two new rates, below and above:
    every index of the rate axis shifts, and no number of the other points moves."""
    runs = sorted(f for f in (smoke_dir / "results/smoke/runs").rglob("*.nc") if {"compliance", "fixed"} & set(f.parts))
    seeds = [_variant(f, tmp_path / f"{f.stem}_v{k}.nc", k) for f in runs for k in range(1, 5)]
    comp = next(f for f in runs if "compliance" in f.parts)
    new = [_variant(comp, tmp_path / f"new{k}_{r:g}.nc", k, r) for r in (2.5e-4, 7.7e-2) for k in range(1, 5)]
    before, after = summaries.summarize_gravity(seeds), summaries.summarize_gravity(seeds + new)
    assert after.sizes["rate"] == before.sizes["rate"] + 2
    assert np.isfinite(before.lr_broad_compliance_replicates.values).any()  # the streams were drawn
    for name, v in before.data_vars.items():
        old = after[name].sel({d: before[d] for d in v.dims if d in before.coords})
        assert np.array_equal(v.values, old.values, equal_nan=True), name


def test_adding_or_reordering_claims_leaves_every_other_claims_replicates_bit_for_bit(monkeypatch):
    from test_claims import RATES, _alpha_summary, _gravity_summary

    sums = {"gravity": _gravity_summary([1.5e-4, 1e-3, 1e-2]), "alpha": _alpha_summary(np.linspace(2, 3, RATES.size))}
    monkeypatch.setattr(claims, "LEDGER", (claims.gravity_claims, claims.alpha_claims))
    first = {c.claim_id: c.measured for c in claims.evaluate(sums)}
    assert sum(np.isfinite(m.replicates).any() for m in first.values()) >= 10

    def extra_claim(s):  # a new claim, read first
        gr = s["gravity"]
        return [claims.Claim("0", "gravity", "", "<g>", "", "", "", claims.POSITIVE,
                             claims.mean_of(gr, "g_spread", exit_width=1.4, rate=RATES[2]))]

    monkeypatch.setattr(claims, "LEDGER", (extra_claim, claims.alpha_claims, claims.gravity_claims))
    second = {c.claim_id: c.measured for c in claims.evaluate(sums)}
    assert set(second) == set(first) | {"0"}
    for cid, m in first.items():
        assert np.array_equal(m.replicates, second[cid].replicates, equal_nan=True), cid
        assert np.array_equal(m.value, second[cid].value, equal_nan=True), cid


# ---- one definition: no other module computes an observable from a run's variables ------------------
RUN_VARIABLES = {"exit_time", "clog_exits", "clog_time", "unclog_time", "arch_size", "steady", "phi_exit",
                 "removal_time", "g"}
ALLOWED = {  # module -> why it may read a run's variables directly
    "analysis/observables.py": "the definitions",
    "output.py": "writes run files",
    "run.py": "records the run (its Records are what output.py writes)",
    "progress.py": "the progress bar's count of exits so far",
    "bench_exits.py": "the benchmark's count of exits so far (CPU per exit), not a published observable",
    "studies/cut.py": "cuts run files at a time (a file operation, not an observable)",
    "figures": "reads figure summaries (their g coordinate, simpic's exit times), not runs",
    "analysis/claims.py": "reads figure summaries (the gravity summary's g coordinate), not runs",
    "analysis/pclog_comparison.py": "reads the gravity summary (its g coordinate), not runs",
    "analysis/claims_beyond.py": "reads the clogging summary (its g coordinate), not runs",
}


def _run_variable_reads(src: str) -> set[str]:
    """Run variables a module reads: ``x.<variable>`` (``x.g`` only as ``.g.values``, ``.g.data``: g is also a
    parameter), ``x["<variable>"]``, ``x[SAMPLE_TIME]``, ``x.sizes["clog"]``, and the attribute
    ``transient_end_time`` read from ``.attrs``."""
    hits = set()

    def attrs_of(node) -> bool:
        return isinstance(node, ast.Attribute) and node.attr == "attrs"

    for n in ast.walk(ast.parse(src)):
        if isinstance(n, ast.Attribute) and n.attr in RUN_VARIABLES - {"g"}:
            hits.add(n.attr)
        if isinstance(n, ast.Attribute) and n.attr in ("values", "data", "size") \
                and isinstance(n.value, ast.Attribute) and n.value.attr == "g":
            hits.add("g")
        if isinstance(n, ast.Subscript) and isinstance(n.slice, ast.Constant):
            key = n.slice.value
            if key in RUN_VARIABLES - {"g"} or (key == "transient_end_time" and attrs_of(n.value)) or (
                    key == "clog" and isinstance(n.value, ast.Attribute) and n.value.attr == "sizes"):
                hits.add(key)
        if isinstance(n, ast.Subscript) and isinstance(n.slice, ast.Name) and n.slice.id == "SAMPLE_TIME":
            hits.add("SAMPLE_TIME")
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute) and n.func.attr == "get" \
                and attrs_of(n.func.value) and n.args and isinstance(n.args[0], ast.Constant) \
                and n.args[0].value == "transient_end_time":
            hits.add("transient_end_time")
    return hits


def _allowed(rel: str) -> bool:
    return rel in ALLOWED or rel.split("/")[0] in ALLOWED


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_but_observables_computes_an_observable_from_a_run(path):
    rel = path.relative_to(PACKAGE).as_posix()
    if not _allowed(rel):
        assert not _run_variable_reads(path.read_text()), f"{rel} reads a run's variables: use analysis.observables"


def test_the_one_definition_check_is_not_vacuous(tmp_path):
    copy = tmp_path / "summaries.py"
    shutil.copy(PACKAGE / "summaries.py", copy)
    copy.write_text(copy.read_text() + "\n\ndef f(ds):\n    return ds.clog_exits.values.sum()\n")
    assert _run_variable_reads(copy.read_text()) == {"clog_exits"}
    assert _run_variable_reads("def f(ds):\n    return ds.attrs['transient_end_time']\n")
    assert _run_variable_reads("def f(ds):\n    return len(ds['exit_time'])\n") == {"exit_time"}
    assert not _run_variable_reads("def f(t0):\n    return {'transient_end_time': t0, 'g': p.driving.g}\n")


def test_the_observables_page_is_the_catalogue():
    page = ROOT / "docs" / "generated" / "observables.md"
    assert page.read_text() == obs.catalogue_markdown(), "regenerate it: hopperflow observables -o " + str(page)
    functions = {name for o in obs.CATALOGUE for name in o.function.replace("(", " ").replace(",", " ").split()}
    assert {"p_clog", "exit_intervals", "compliance_flux", "fixed_flux", "avalanche_survival"} <= functions


def test_the_p_clog_page_compares_both_estimates_on_the_same_runs(smoke_dir, tmp_path, capsys):
    from hopperflow import cli

    gravity = smoke_dir / "results/smoke" / "summaries" / "gravity.nc"
    out = tmp_path / "p_clog.md"
    assert cli.main(["observables", "--p-clog", str(gravity), "-o", str(out)]) == 0
    text = out.read_text()
    gr = xr.load_dataset(gravity)
    n_points = int((gr.p_clog_n_runs.values > 0).sum())
    assert text.count("\n| 1.4 |") + text.count("\n| 2 |") == n_points and "Claim 6b" in text
    assert cli.main(["observables", "--p-clog", str(smoke_dir / "results/smoke/summaries/alpha.nc")]) == 2
    assert "is not a gravity summary" in capsys.readouterr().err


def test_positive_quantities_keep_their_intervals_above_zero():
    """A t interval over 2 runs can reach below 0; for a positive quantity the summary clips it there (the same
    positive values, so the same coverage) and says so in the variable's long name; others keep theirs."""
    grid = np.empty(3, object)
    for i, values in enumerate(([1e-3, 5e-3], [2.0e-3, 2.1e-3], [4e-3, 6e-3, 5e-3])):
        grid[i] = ensemble.mean_over_runs(values, rng=np.random.default_rng(i))
    low = {p: summaries._ensemble_vars("q", ("rate",), grid, 3, "q", positive=p)["q_ci_low"] for p in (True, False)}
    raw = low[False][1]
    assert raw[0] < 0 < raw[1]  # 2 runs far apart: t at 1 degree of freedom reaches below 0
    np.testing.assert_array_equal(low[True][1], np.clip(raw, 0.0, None))
    assert "clipped at 0" in low[True][2]["long_name"] and "clipped" not in low[False][2]["long_name"]
