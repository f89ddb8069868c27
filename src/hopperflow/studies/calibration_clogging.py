"""The calibration study's rows for the clogging family's tail and law claims (analysis.claims_beyond, B4, B4s
and B5): their asymptotic tests' error rates on synthetic runs shaped like the clogging scene's (its seeds, its
stop rules in clogs, droplets and time, and at each point its <s>, flowing flux and time per clog from the
pilots), at the levels given.  Each row kind has its own stream (the study's seed and its name, a law case its
index too), so adding one moved no other row.

- ``tails``: every point's sizes geometric (the exponential tail is true everywhere): how often B4 would say a
  power law fits better somewhere (one-sided, nominal (1 - level)/2, the ledger's sign convention) and how often
  B4s would find a stretched-exponential departure somewhere (nominal 1 - level).  A point whose form cannot be
  told (too few clogs, every size a few droplets) is left out as the claims leave it out; a sweep with no point
  told is left out of the rate (the shape says how many were).
- ``laws``: <s>(w/d) from a given law with its constants (Thomas & Durian's or the critical one): how often B5
  would prefer the other law (one-sided, nominal (1 - level)/2); the shape also says how often it prefers the
  true one (the test's power there).  Sweeps the laws cannot be fitted to are left out likewise.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis import clogging_laws as laws
from ..analysis import ensemble
from ..analysis.clogging_tests import TailDeparture, VuongChoice, pooled_sizes, synthetic_runs
from ..analysis.coverage import Row
from ..analysis.size_tails import tail_form

TAIL_METHODS = {"power law": "Vuong, Bonferroni over the points (B4)",
                "stretched exponential": "Wilks, Bonferroni over the points (B4s)"}
STOPS = ("seeds", "clogs", "exits", "levels", "ensembles")


def _per_point(spec: dict, key: str, n: int, default: float, where: str) -> list[float]:
    vals = spec.get(key)
    if vals is None:
        return [default] * n
    if len(vals) != n:
        raise ValueError(f"{where}.{key}: one value a point ({n}), got {len(vals)}")
    return [float(v) for v in vals]


def check(spec: dict) -> None:
    """The ``tails`` and ``laws`` sections whole, before any work, one line naming the key: their stop rules,
    per-point lists as long as their points, each law case's law and constants, four widths at the least, and a
    truth defined there (the critical law's w_c past every width)."""
    for name in ("tails", "laws"):
        sec = spec.get(name)
        if not sec:
            continue
        where = f"calibration.{name}"
        for k in STOPS + (("means",) if name == "tails" else ("cases",)):
            if k not in sec:
                raise ValueError(f"{where}: needs {k}")
        if name == "tails":
            for k in ("flux", "clog_time"):
                _per_point(sec, k, len(sec["means"]), 0.0, where)
            continue
        for i, case in enumerate(sec["cases"]):
            at = f"{where}.cases[{i}]"
            if case.get("law") not in laws.LAWS:
                raise ValueError(f"{at}.law: one of {', '.join(laws.LAWS)} (got {case.get('law')!r})")
            at = f"{at} ({case['law']})"
            want = set(laws.LAWS[case["law"]].params) - ({"a"} if case["law"] == "thomas_durian_a2" else set())
            if set(case.get("params") or {}) != want:
                raise ValueError(f"{at}: params must be {sorted(want)}, got {sorted(case.get('params') or {})}")
            if len(case.get("widths") or []) < laws.MIN_WIDTHS:
                raise ValueError(f"{at}: at least {laws.MIN_WIDTHS} widths (a law has three constants)")
            for k in ("flux", "clog_time"):
                _per_point(case, k, len(case["widths"]), 0.0, at)
            try:
                laws.mean_at(case["law"], case["params"], case["widths"])
            except ValueError as err:
                raise ValueError(f"{at}: {err}") from None


def _stop_words(spec) -> str:
    cap = f" or {spec['max_time']:g} time units" if spec.get("max_time") else ""
    return f"{spec['seeds']} runs of {spec['clogs']} clogs or {spec['exits']} droplets{cap}"


def _draws(rng, means, spec, sec, m):
    """Each point's synthetic runs, with its flux and time per clog where given."""
    n = len(means)
    flux = _per_point(sec, "flux", n, math.inf, "")
    hold = _per_point(sec, "clog_time", n, 0.0, "")
    return [synthetic_runs(rng, mu, int(spec["seeds"]), int(spec["clogs"]), int(spec["exits"]), m, flux=q,
                           clog_time=c, max_time=float(spec.get("max_time") or math.inf))
            for mu, q, c in zip(means, flux, hold)]


def tail_rows(spec: dict) -> list[Row]:
    check({"tails": spec})
    rng = ensemble.keyed_rng("calibration", "tails", spec.get("seed", 0))
    means, clogs, m = spec["means"], int(spec["clogs"]), int(spec["ensembles"])
    draws = _draws(rng, means, spec, spec, m)
    p_dis = {a: np.full(m, math.nan) for a in TAIL_METHODS}
    told = 0
    for e in range(m):
        vals = []
        for k, _, sizes in draws:
            tf = tail_form(*pooled_sizes(sizes[e], k[e], clogs))
            if tf["verdict"] != "undecided" and math.isfinite(tf["p_power"]):
                vals.append((tf["R_power"], tf["p_power"], tf["p_stretched"]))
        told += len(vals)
        if vals:
            r, pp, ps = (np.array(v) for v in zip(*vals))
            for against in TAIL_METHODS:
                p_dis[against][e] = TailDeparture(r, pp, ps, against).p_values()[1]
    used = int(np.isfinite(p_dis["power law"]).sum())
    shape = (f"{len(means)} points of geometric sizes, <s> {min(means):g} to {max(means):g}, {_stop_words(spec)}; "
             f"{told / m:.1f} points told a sweep, {m - used} sweeps with none left out")
    return [Row(TAIL_METHODS[a], int(spec["seeds"]), float(v), used,
                int(np.count_nonzero(p_dis[a] <= 1.0 - float(v))), sided=a == "power law", statistic="tail form",
                shape=f"{shape}; a {a} called better")
            for a in TAIL_METHODS for v in spec["levels"]]


def law_rows(spec: dict) -> list[Row]:
    check({"laws": spec})
    m = int(spec["ensembles"])
    out = []
    for i, case in enumerate(spec["cases"]):
        rng = ensemble.keyed_rng("calibration", "laws", spec.get("seed", 0), i)
        widths = [float(w) for w in case["widths"]]
        means = laws.mean_at(case["law"], case["params"], widths)
        draws = _draws(rng, means, spec, case, m)
        true_td = case["law"].startswith("thomas_durian")
        p_right, p_wrong = np.full(m, math.nan), np.full(m, math.nan)
        for e in range(m):
            pts = {w: list(zip(k[e].tolist(), t[e].tolist())) for w, (k, t, _) in zip(widths, draws)}
            if not laws.fittable(pts):
                continue
            fits = laws.compare(pts, ("thomas_durian", "critical"))["fits"]
            d = VuongChoice(laws.run_logliks(fits["thomas_durian"], pts) - laws.run_logliks(fits["critical"], pts))
            if d.defined():
                p_td, p_crit = d.p_values()
                p_right[e], p_wrong[e] = (p_td, p_crit) if true_td else (p_crit, p_td)
        used = int(np.isfinite(p_wrong).sum())
        truth = ", ".join(f"{k} {v:g}" for k, v in case["params"].items())
        for v in spec["levels"]:
            a = 1.0 - float(v)
            power = np.count_nonzero(p_right <= a) / max(used, 1)
            out.append(Row(VuongChoice.method + " (B5)", int(spec["seeds"]), float(v), used,
                           int(np.count_nonzero(p_wrong <= a)), sided=True, statistic="law choice",
                           shape=f"<s> from the {case['law']} law ({truth}) at w/d {min(widths):g} to "
                                 f"{max(widths):g} ({len(widths)} widths, <s> {means.min():.3g} to "
                                 f"{means.max():.3g}), {_stop_words(spec)}; {m - used} sweeps unfittable left "
                                 f"out; the other law preferred (the true one in {power:.1%})"))
    return out
