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
  With ``power_points`` (indices into ``means``), one more row each: that point's sizes from a power law
  (POWER_TRUTHS: the power law B4 fits, from 1, its exponent set by the point's mean, or a Lomax tail, a power
  law beyond a crossover at about half the mean), every other point's the geometric ones above:
  how often B4 would agree (the exponential better at every point told) although one point's tail is a power
  law (one-sided, nominal at most (1 - level)/2 for the power law B4 fits; for the Lomax tail the rate is not a
  level's miss, since Vuong's test asks which law is nearer the sizes seen, and it says how often a tail that
  turns to a power law only beyond the sizes a run reaches reads as exponential).  And ``ratio`` rows for B2:
  at every point a second, independent set of runs with the same <s>: how often the ratio of the two P_clog
  (Student t on the log) would be called below 1 (one-sided at the band's edge, nominal (1 - level)/2), each
  (sweep, point) a trial.
- ``laws``: <s>(w/d) from a given law with its constants (Thomas & Durian's or the critical one): how often B5
  would prefer the other law (one-sided, nominal (1 - level)/2), its lack-of-fit gate included; the shape also
  says how often it prefers the true one (the test's power there).  And one row per case for the gate itself:
  how often the true law's lack-of-fit test rejects it at FIT_LEVEL (nominal FIT_LEVEL), which would withhold a
  right verdict.  Sweeps the laws cannot be fitted to are left out likewise.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis import clogging_laws as laws
from ..analysis import ensemble
from ..analysis import observables as obs
from ..analysis.claim_rules import band_p_values
from ..analysis.claims_beyond import RATIO_BELOW_1
from ..analysis.clogging_tests import (
    FIT_LEVEL,
    TailDeparture,
    VuongChoice,
    lomax_sizes,
    pooled_sizes,
    power_law_sizes,
    synthetic_runs,
)
from ..analysis.coverage import Row
from ..analysis.size_tails import tail_form

TAIL_METHODS = {"power law": "Vuong, Bonferroni over the points (B4)",
                "stretched exponential": "Wilks, Bonferroni over the points (B4s)"}
# the power-law truths of the B4 agreement rows: size_tails' own alternative, and a tail that is exponential-like
# below a crossover at about half the mean and a power law beyond it
POWER_TRUTHS = (("power", power_law_sizes, "size_tails' power law from 1"),
                ("lomax", lomax_sizes, "Lomax: a power law of exponent 2.5 beyond x_c = <s>/2"))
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
            bad = [j for j in sec.get("power_points") or [] if not 0 <= int(j) < len(sec["means"])
                   or not float(sec["means"][int(j)]) > 1.0]
            if bad:
                raise ValueError(f"{where}.power_points: indices into means (0 to {len(sec['means']) - 1}) "
                                 "whose mean is above 1 "
                                 "(a power law from 1), "
                                 f"got {bad}")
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


def _draws(rng, means, spec, sec, m, draw=None, only=None):
    """Each point's synthetic runs (of the points ``only``, if given), with its flux and time per clog where
    given, sizes geometric unless ``draw(mean)`` gives a sampler."""
    n = len(means)
    flux = _per_point(sec, "flux", n, math.inf, "")
    hold = _per_point(sec, "clog_time", n, 0.0, "")
    return [synthetic_runs(rng, mu, int(spec["seeds"]), int(spec["clogs"]), int(spec["exits"]), m, flux=q,
                           clog_time=c, max_time=float(spec.get("max_time") or math.inf),
                           draw=None if draw is None else draw(mu))
            for j, (mu, q, c) in enumerate(zip(means, flux, hold)) if only is None or j in only]


def _told(k, sizes, clogs: int):
    """One point's (R_power, p_power, p_stretched) from one ensemble's runs, None if its form cannot be told."""
    tf = tail_form(*pooled_sizes(sizes, k, clogs))
    if tf["verdict"] == "undecided" or not math.isfinite(tf["p_power"]):
        return None
    return tf["R_power"], tf["p_power"], tf["p_stretched"]


def _p(vals, against: str, which: int) -> float:
    """B4's (which 0: agreement, 1: disagreement) p over the told points' values, NaN with none told."""
    vals = [v for v in vals if v is not None]
    if not vals:
        return math.nan
    r, pp, ps = (np.array(v) for v in zip(*vals))
    return TailDeparture(r, pp, ps, against).p_values()[which]


def _p_clog_t(k, t):
    """Per ensemble, P_clog over its runs as observables.p_clog gives it (the censored ratio, its standard error
    from the runs, t at n - 1), as ensemble.StudentT; None where no run clogged."""
    out = []
    for ke, te in zip(k, t):
        e = obs.p_clog(np.stack([ke, te], axis=-1), replicates=0)
        out.append(ensemble.StudentT(e.estimate, e.se, e.t_dof) if e.estimate > 0 else None)
    return out


def tail_rows(spec: dict) -> list[Row]:
    check({"tails": spec})
    rng = ensemble.keyed_rng("calibration", "tails", spec.get("seed", 0))
    means, clogs, m = spec["means"], int(spec["clogs"]), int(spec["ensembles"])
    draws = _draws(rng, means, spec, spec, m)
    vals = [[_told(k[e], sizes[e], clogs) for k, _, sizes in draws] for e in range(m)]
    p_dis = {a: np.array([_p(v, a, 1) for v in vals]) for a in TAIL_METHODS}
    told = sum(v is not None for ve in vals for v in ve)
    used = int(np.isfinite(p_dis["power law"]).sum())
    shape = (f"{len(means)} points of geometric sizes, <s> {min(means):g} to {max(means):g}, {_stop_words(spec)}; "
             f"{told / m:.1f} points told a sweep, {m - used} sweeps with none left out")
    rows = [Row(TAIL_METHODS[a], int(spec["seeds"]), float(v), used,
                int(np.count_nonzero(p_dis[a] <= 1.0 - float(v))), sided=a == "power law", statistic="tail form",
                shape=f"{shape}; a {a} called better")
            for a in TAIL_METHODS for v in spec["levels"]]
    for (j, (law, draw, words)) in ((j, x) for j in spec.get("power_points") or [] for x in POWER_TRUTHS):
        # B4 agreeing although one point's tail is a power law
        prng = ensemble.keyed_rng("calibration", "tails", spec.get("seed", 0), law, int(j))
        ((k, _, sizes),) = _draws(prng, means, spec, spec, m, draw=draw, only={int(j)})
        swapped = [[_told(k[e], sizes[e], clogs) if i == int(j) else v for i, v in enumerate(ve)]
                   for e, ve in enumerate(vals)]
        p_agree = np.array([_p(v, "power law", 0) for v in swapped])
        hidden = sum(v[int(j)] is None for v in swapped)
        ok = int(np.isfinite(p_agree).sum())
        rows += [Row(TAIL_METHODS["power law"], int(spec["seeds"]), float(v), ok,
                     int(np.count_nonzero(p_agree <= 1.0 - float(v))), sided=True, statistic="tail form",
                     shape=f"{len(means)} points, geometric sizes but at <s> = {means[int(j)]:g} a power law "
                           f"({words}), {_stop_words(spec)}; that point's form not told in {hidden} of {m} "
                           "sweeps; the exponential called better at every told point (B4 agreeing)")
                 for v in spec["levels"]]
    if spec.get("ratio"):  # B2 at the band's edge: two independent sets of runs at each point's <s>
        rrng = ensemble.keyed_rng("calibration", "tails", spec.get("seed", 0), "ratio")
        again = _draws(rrng, means, spec, spec, m)
        p_below = []
        for (ka, ta, _), (kb, tb, _) in zip(draws, again):
            for a, b in zip(_p_clog_t(ka, ta), _p_clog_t(kb, tb)):
                lr = ensemble.log_ratio_t(a, b) if a is not None and b is not None else None
                p_below.append(band_p_values(lr, RATIO_BELOW_1)[0] if lr is not None and lr.defined() else math.nan)
        p_below = np.array(p_below)
        ok = int(np.isfinite(p_below).sum())
        rows += [Row(ensemble.LogStudentT.method + " (B2)", int(spec["seeds"]), float(v), ok,
                     int(np.count_nonzero(p_below <= 1.0 - float(v))), sided=True, statistic="ratio",
                     shape=f"P_clog(g2)/P_clog(g1) at equal <s>, each of the {len(means)} points ({min(means):g} to "
                           f"{max(means):g}) in each sweep a trial, {_stop_words(spec)}; {p_below.size - ok} "
                           "trials with a point without clogs left out; the ratio called below 1")
                 for v in spec["levels"]]
    return rows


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
        lof_true = np.full(m, math.nan)  # the lack-of-fit p of the law the runs came from (its own form fitted)
        for e in range(m):
            pts = {w: list(zip(k[e].tolist(), t[e].tolist())) for w, (k, t, _) in zip(widths, draws)}
            if not laws.fittable(pts):
                continue
            fits = laws.compare(pts, ("thomas_durian", "critical"))["fits"]
            lof = [laws.lack_of_fit(fits[n], pts)["p"] for n in ("thomas_durian", "critical")]
            lof_true[e] = lof[0] if true_td else lof[1]
            d = VuongChoice(laws.run_logliks(fits["thomas_durian"], pts) - laws.run_logliks(fits["critical"], pts),
                            fit_p=tuple(lof))
            if d.defined():
                p_td, p_crit = d.p_values()
                p_right[e], p_wrong[e] = (p_td, p_crit) if true_td else (p_crit, p_td)
        used = int(np.isfinite(p_wrong).sum())
        truth = ", ".join(f"{k} {v:g}" for k, v in case["params"].items())
        where = (f"<s> from the {case['law']} law ({truth}) at w/d {min(widths):g} to {max(widths):g} "
                 f"({len(widths)} widths, <s> {means.min():.3g} to {means.max():.3g}), {_stop_words(spec)}; "
                 f"{m - used} sweeps unfittable left out")
        for v in spec["levels"]:
            a = 1.0 - float(v)
            power = np.count_nonzero(p_right <= a) / max(used, 1)
            out.append(Row(VuongChoice.method + " (B5)", int(spec["seeds"]), float(v), used,
                           int(np.count_nonzero(p_wrong <= a)), sided=True, statistic="law choice",
                           shape=f"{where}; the other law preferred (the true one in {power:.1%})"))
        # the gate's own error: how often the true law's lack-of-fit test rejects it (B5 then withholds it)
        checked = np.isfinite(lof_true)
        out.append(Row("lack-of-fit F test (B5's gate)", int(spec["seeds"]), 1.0 - FIT_LEVEL, int(checked.sum()),
                       int(np.count_nonzero(lof_true[checked] <= FIT_LEVEL)), statistic="law fit",
                       shape=f"{where}; the true law (the {'thomas_durian' if true_td else 'critical'} form) "
                             "rejected as not fitting"))
    return out
