"""The calibration study's rows for the clogging family's tail and law claims (analysis.claims_beyond, B4, B4s
and B5): their asymptotic tests' error rates on synthetic runs shaped like the clogging scene's (its seeds and
count stop rules, clogs or droplets, and <s> at its points), at the levels given.  Each has its own stream
(the study's seed and its name), so adding them moved no other row.

- ``tails``: every point's sizes geometric (the exponential tail is true everywhere): how often B4 would say a
  power law fits better somewhere (one-sided, nominal (1 - level)/2, the ledger's sign convention) and how often
  B4s would find a stretched-exponential departure somewhere (nominal 1 - level).  The point with every size a
  few droplets or too few clogs is left out as the claims leave it out.
- ``laws``: <s>(w/d) from a given law with its constants (Thomas & Durian's or the critical one): how often B5
  would prefer the other law (one-sided, nominal (1 - level)/2); the shape also says how often it prefers the
  true one (the test's power there).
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


def check_laws(spec: dict) -> None:
    """Each ``laws`` case's constants name its law's, and its truth is defined at its widths (the critical law's
    w_c past every width): one line naming the case, before any work."""
    for i, case in enumerate(spec.get("cases", [])):
        want = set(laws.LAWS[case["law"]].params) - ({"a"} if case["law"] == "thomas_durian_a2" else set())
        where = f"calibration.laws.cases[{i}] ({case['law']})"
        if set(case["params"]) != want:
            raise ValueError(f"{where}: params must be {sorted(want)}, got {sorted(case['params'])}")
        try:
            laws.mean_at(case["law"], case["params"], case["widths"])
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None


def _stop_words(spec) -> str:
    return f"{spec['seeds']} runs of {spec['clogs']} clogs or {spec['exits']} droplets"


def tail_rows(spec: dict) -> list[Row]:
    rng = ensemble.keyed_rng("calibration", "tails", spec.get("seed", 0))
    means, n, clogs, exits, m = spec["means"], int(spec["seeds"]), int(spec["clogs"]), int(spec["exits"]), \
        int(spec["ensembles"])
    draws = [synthetic_runs(rng, mu, n, clogs, exits, m) for mu in means]
    p_dis = {a: np.ones(m) for a in TAIL_METHODS}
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
    shape = (f"{len(means)} points of geometric sizes, <s> {min(means):g} to {max(means):g}, {_stop_words(spec)}; "
             f"{told / m:.1f} points told a sweep")
    return [Row(TAIL_METHODS[a], n, float(v), m, int(np.count_nonzero(p_dis[a] <= 1.0 - float(v))),
                sided=a == "power law", statistic="tail form",
                shape=f"{shape}; a {'power law' if a == 'power law' else 'stretched exponential'} called better")
            for a in TAIL_METHODS for v in spec["levels"]]


def law_rows(spec: dict) -> list[Row]:
    rng = ensemble.keyed_rng("calibration", "laws", spec.get("seed", 0))
    n, clogs, exits, m = int(spec["seeds"]), int(spec["clogs"]), int(spec["exits"]), int(spec["ensembles"])
    out = []
    for case in spec["cases"]:
        widths = [float(w) for w in case["widths"]]
        means = laws.mean_at(case["law"], case["params"], widths)
        draws = [synthetic_runs(rng, mu, n, clogs, exits, m) for mu in means]
        true_td = case["law"].startswith("thomas_durian")
        p_right, p_wrong = np.ones(m), np.ones(m)
        for e in range(m):
            pts = {w: list(zip(k[e].tolist(), t[e].tolist())) for w, (k, t, _) in zip(widths, draws)}
            if not laws.fittable(pts):
                continue
            fits = laws.compare(pts, ("thomas_durian", "critical"))["fits"]
            d = VuongChoice(laws.run_logliks(fits["thomas_durian"], pts) - laws.run_logliks(fits["critical"], pts))
            if d.defined():
                p_td, p_crit = d.p_values()
                p_right[e], p_wrong[e] = (p_td, p_crit) if true_td else (p_crit, p_td)
        truth = ", ".join(f"{k} {v:g}" for k, v in case["params"].items())
        for v in spec["levels"]:
            a = 1.0 - float(v)
            power = np.count_nonzero(p_right <= a) / m
            out.append(Row(VuongChoice.method + " (B5)", n, float(v), m, int(np.count_nonzero(p_wrong <= a)),
                           sided=True, statistic="law choice",
                           shape=f"<s> from the {case['law']} law ({truth}) at w/d {min(widths):g} to "
                                 f"{max(widths):g} ({len(widths)} widths, <s> {means.min():.3g} to "
                                 f"{means.max():.3g}), {_stop_words(spec)}; the other law preferred (the true one "
                                 f"in {power:.1%})"))
    return out
