"""The tests behind the clogging family's tail and law claims (analysis.claims_beyond), and the synthetic runs the
calibration study measures them on (hopperflow.studies.calibration: ``tails`` and ``laws``).

- ``TailDeparture``: the avalanche-size tail at K points, each point's exponential fit compared with a power law
  (Vuong, two-sided p with its sign) and with a stretched exponential (Wilks, beta = 1).  Against the power law
  the exponential can be shown better, point by point: agreement ("exponential, not a power law, at every
  point") is an intersection-union test, its p-value the largest of the points'; disagreement, a power law
  better at some point, is Bonferroni over the K points.  Against the stretched exponential, which nests it,
  the exponential can only be rejected: that claim is decided only by a departure (Bonferroni over K), as the
  ledger's no-trend claims are.
- ``VuongChoice``: two non-nested laws of <s>(w/d) at one g compared by Vuong's test over the runs, each run's
  log-likelihood under each fitted law (clogging_laws.run_logliks) the unit; with the AIC's correction for
  their parameters, its interval is that of the AIC difference.  A law is called preferred only where it also
  fits: its lack-of-fit test (clogging_laws.lack_of_fit) does not reject it at FIT_LEVEL.  AIC ranks two laws
  that both miss the data as readily as two that fit; the gate keeps "preferred" from naming a law the widths'
  own <s> contradict.

Both are asymptotic (normal, chi-square): their error rates at the scene's sizes and the ledger's levels are
measured, not assumed (``synthetic_runs`` draws the runs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats


@dataclass(frozen=True)
class TailDeparture:
    """Per point: ``r_power`` (ln L exponential minus power law: > 0 favours the exponential) with Vuong's
    two-sided ``p_power``, and Wilks' ``p_stretched`` against the stretched exponential.  ``against``: "power law"
    (the agreement band "exponential wins") or "stretched exponential" (only a departure decides)."""

    r_power: np.ndarray = field(repr=False)
    p_power: np.ndarray = field(repr=False)
    p_stretched: np.ndarray = field(repr=False)
    against: str = "power law"

    @property
    def method(self) -> str:
        if self.against == "power law":
            return "Vuong per point; intersection-union (agrees), Bonferroni (disagrees) over the points"
        return "Wilks per point, Bonferroni over the points (only a departure decides)"

    def defined(self) -> bool:
        return self.p_power.size > 0 and bool(np.all(np.isfinite(self.p_power)))

    def p_values(self, low: float = math.nan, high: float = math.nan) -> tuple[float, float]:
        """(p for agreement, p for disagreement), two-sided as the ledger's others (the band is the claim's
        own, fixed by ``against``)."""
        k = self.p_power.size
        if self.against == "power law":
            favour = np.where(self.r_power > 0, self.p_power, 1.0)
            worse = np.where(self.r_power < 0, self.p_power, 1.0)
            return float(favour.max()), float(min(1.0, k * worse.min()))
        return 1.0, float(min(1.0, k * np.min(self.p_stretched)))

    def ppf(self, q: float) -> float:  # no interval: the ledger shows none
        return math.nan


FIT_LEVEL = 0.05  # a law's lack of fit rejected at this level bars it from being called preferred (B5)


@dataclass(frozen=True)
class VuongChoice:
    """Law 1 against law 2 over n units (runs): d the per-unit ln L differences (law 1 minus law 2), k_extra the
    parameters law 2 has beyond law 1 (the AIC's correction).  The statistic is the AIC difference
    AIC(2) - AIC(1) = 2 (sum d + k_extra): > 0 favours law 1."""

    d: np.ndarray = field(repr=False)
    k_extra: int = 0
    # each law's lack-of-fit p (clogging_laws.lack_of_fit): a law rejected at FIT_LEVEL, or whose fit could not
    # be checked (NaN), is never called preferred; the default, 1, checks nothing (a bare Vuong test)
    fit_p: tuple[float, float] = (1.0, 1.0)
    method = (f"Vuong over runs (AIC-corrected); a law preferred only if its lack-of-fit F test (one <s> per width, "
              f"over the runs' scatter) passes at {FIT_LEVEL:g}")

    @property
    def n(self) -> int:
        return int(self.d.size)

    @property
    def scale(self) -> float:
        """The standard error of sum d: sqrt(n) times the units' spread."""
        return float(self.d.std() * math.sqrt(self.n)) if self.n else math.nan

    @property
    def delta_aic(self) -> float:
        return float(2.0 * (self.d.sum() + self.k_extra))

    @property
    def z(self) -> float:
        return float((self.d.sum() + self.k_extra) / self.scale)

    def defined(self) -> bool:
        return self.n >= 2 and self.scale > 0 and math.isfinite(self.scale)

    def fits(self, which: int) -> bool:
        """Whether law ``which`` (0: law 1, 1: law 2) passes its lack-of-fit test at FIT_LEVEL."""
        return bool(self.fit_p[which] > FIT_LEVEL)  # NaN: not checked, so not passed

    def p_values(self, low: float = 0.0, high: float = math.inf) -> tuple[float, float]:
        """(p for law 1, p for law 2), each twice the one-sided normal tail (the band is AIC(2) - AIC(1) > 0); 1
        for a law that fails its lack-of-fit test, which can then never be called preferred."""
        p1 = float(min(1.0, 2.0 * stats.norm.sf(self.z))) if self.fits(0) else 1.0
        p2 = float(min(1.0, 2.0 * stats.norm.cdf(self.z))) if self.fits(1) else 1.0
        return p1, p2

    def ppf(self, q: float) -> float:
        """Quantile q of the AIC difference's normal approximation (its interval)."""
        return self.delta_aic + 2.0 * self.scale * float(stats.norm.ppf(q))


# ---- synthetic runs, for the calibration study ---------------------------------------------------------
def power_law_sizes(mean: float):
    """Avalanche sizes from the power law size_tails fits, S(x) = x^(1 - alpha) on x >= 1 discretised (size s
    with probability S(s) - S(s + 1), the floor of a Pareto draw), alpha set so that the mean, zeta(alpha - 1),
    is ``mean`` (> 1; near 2 for a mean of hundreds): a sampler for synthetic_runs' ``draw``."""
    from scipy import optimize, special

    if not mean > 1.0:
        raise ValueError(f"a power law of sizes >= 1 has a mean above 1, got {mean}")
    k = optimize.brentq(lambda k: special.zeta(k) - float(mean), 1.0 + 1e-9, 60.0)
    return lambda rng, shape: np.floor((1.0 - rng.random(shape)) ** (-1.0 / k))


def lomax_sizes(mean: float, exponent: float = 2.5):
    """Avalanche sizes exponential-like below a crossover and a power law beyond it: the floor of a Lomax
    (Pareto II) draw, P(S >= x) = (1 + x / x_c)^(1 - exponent), x_c = mean (exponent - 2) so that the mean is
    ``mean`` (the floor takes about half a droplet off it): a sampler for synthetic_runs' ``draw``."""
    k = exponent - 1.0
    scale = float(mean) * (k - 1.0)
    return lambda rng, shape: np.floor(scale * ((1.0 - rng.random(shape)) ** (-1.0 / k) - 1.0))


def synthetic_runs(rng, mean: float, seeds: int, clogs: int, exits: int, ensembles: int = 1,
                   flux: float = math.inf, clog_time: float = 0.0, max_time: float = math.inf, draw=None):
    """``ensembles`` sets of ``seeds`` runs at one point: each droplet's turn clogs with probability p =
    1/(1 + mean) (sizes geometric, mean ``mean``), and a run stops at its ``clogs``-th clog, at ``exits``
    droplets (all that pass, the transient's too, as observables.clog_counts counts them) or at ``max_time``,
    whichever comes first, as the clogging scene's stop rules.  Time: the droplets flow at ``flux`` per unit
    time and each clog holds the exit for ``clog_time`` (the pilots' measured flowing flux and fast-forwarded
    time per clog), so the k-th clog comes at cum_k / flux + (k - 1) clog_time; a clog is seen while fewer than
    ``exits`` droplets have passed and before ``max_time``.  Returns (k, t, sizes): clogs and droplets per run,
    shape (ensembles, seeds), and the runs' avalanche sizes, (ensembles, seeds, clogs + 1), NaN where absent,
    the last present one censored unless the run stopped at its clogs.  ``draw(rng, shape)``, if given, draws
    the sizes instead (power_law_sizes: a power-law tail)."""
    if draw is None:
        p = 1.0 / (1.0 + float(mean))
        s = rng.geometric(p, (ensembles, seeds, clogs)).astype(float) - 1.0
    else:
        s = np.asarray(draw(rng, (ensembles, seeds, clogs)), float)
    cum = np.cumsum(s, axis=-1)
    at = cum / flux + np.arange(clogs) * clog_time
    seen = (cum < exits) & (at < max_time)
    seen = np.cumprod(seen, axis=-1).astype(bool)  # a run that stopped sees no later clog
    k = seen.sum(axis=-1)
    full = k == clogs
    before = np.where(seen, s, 0.0).sum(axis=-1)  # droplets up to the last clog seen
    # after it the run flows until exits or max_time (the next clog, had it come first, would have been seen)
    left = np.maximum(0.0, max_time - before / flux - k * clog_time) * flux if math.isfinite(max_time) else math.inf
    t = np.where(full, before, np.minimum(float(exits), before + np.floor(left)))
    sizes = np.full((ensembles, seeds, clogs + 1), math.nan)
    sizes[..., :clogs] = np.where(seen, s, math.nan)
    idx = np.minimum(k, clogs)
    np.put_along_axis(sizes, idx[..., None], np.where(full, math.nan, t - before)[..., None], axis=-1)
    return k, t, sizes


def pooled_sizes(sizes, k, clogs: int):
    """One ensemble's runs as the pooled (sizes, observed) of observables.avalanche_tail_form: every clog's size
    observed, each run's stretch after its last clog censored."""
    out_s, out_o = [], []
    for run, kr in zip(sizes, k):
        kr = int(kr)
        out_s.append(run[:kr])
        out_o.append(np.ones(kr, bool))
        if kr < clogs:
            out_s.append(run[kr:kr + 1])
            out_o.append(np.zeros(1, bool))
    return np.concatenate(out_s), np.concatenate(out_o)
