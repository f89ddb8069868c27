"""The paper's simulation findings, each quoted with its figure, with the ledger's claims nested under it, and one
verdict per finding by a rule stated before the data.

Rule (``verdict``): a finding agrees when at least one of its claims is decided and every decided one agrees;
disagrees when every decided one disagrees; is mixed when decided claims differ; and is unresolved when none
is decided.  A finding with no claim is untested, with the reason.  The headline of the ledger counts
findings, not claims: claim 4b alone has four rows for one sentence of the paper.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .claims import AGREES, DISAGREES, UNRESOLVED

MIXED = "mixed"
UNTESTED = "untested"

# What the calibration study (hopperflow.studies.calibration, docs/generated/calibration.md) measured of each
# interval method the ledger uses, at the ledger's levels: whether its verdicts can be read at their level.
CALIBRATION = {
    "Student t": "delivers for symmetric runs (means of 6 or 8, to 0.999); misses up to 1.5x nominal at skewness "
                 "0.5 and 4.5x at 0.95; on per-run alpha fits delivers at 0.99 (0.3-0.5% misses)",
    "chi-square": "delivers for normal runs (8 of them, to 0.999); misses 1.3-2.4x nominal at skewness 0.5 and "
                  "1.6-4x at 0.95",
    "Student t on the log": "delivers at 0.998 and 0.999 (ratios of means of 6 or 8 lognormal runs, log-spread to "
                            "0.6); up to 1.26x nominal at 0.99 and 0.95 at log-spread 0.6",
    "permutation test": "exact for exchangeable points; measured within Monte Carlo error of nominal over 6 to 9 "
                        "points with no trend, to 0.999; with the runs' spread rising 3- to 30-fold across the "
                        "points the test alone misses up to 2x nominal at 0.95 and 3x at 0.999, the ledger's rule "
                        "(decided within a 5-fold spread of the points' errors) delivers everywhere, deciding "
                        "in 99% of even sweeps and 26-39% at 5-fold",
    "exact Poisson and t": "conservative for Poisson counts (8 runs of 300 droplets at the band's edge: 0.2-0.45x "
                           "nominal, 0.95 to 0.999); counts in bursts, over-dispersed 2- or 4-fold, miss 1.2-15x "
                           "nominal",
}


def calibration_of(method: str) -> str:
    return CALIBRATION.get(method, "not measured")


@dataclass(frozen=True)
class Finding:
    finding_id: str
    figure: str
    quote: str  # the paper's words
    claims: tuple[str, ...]  # claim ids or their stems (4b: 4b-w1.4-r0.03, 4b-w2-r0.1, ...)
    note: str = ""  # why untested, or how a claim reads the finding

    def members(self, claim_ids: Sequence[str]) -> list[str]:
        return [c for c in claim_ids if any(c == s or c.startswith(s + "-") for s in self.claims)]


FINDINGS: tuple[Finding, ...] = (
    Finding("F1", "simpic", "The exit time distribution appears power law with exponent α = 1.7.", ("1a",)),
    Finding("F2", "simpic", "given r = 10^-3 we'd expect 553 droplets to flow out; only 500 droplets flow out for "
            "this particular time interval.", ("1b",)),
    Finding("F3", "gravtime", "a repeated cycle where g is small enough to cause clogging, then gradually A_excess "
            "and thus g build up until the clog is disrupted and an avalanche occurs", ("2a",),
            "read as: the relative spread of g falls as r rises (a sawtooth at r = 1e-3, nearly steady at the "
            "highest rates)"),
    Finding("F4", "gravtime", "the two lowest rates r have similar maximal values of g", ("2b",)),
    Finding("F5", "simpdf", "The largest flow rate corresponds to an exponential distribution, the slowest flow rate "
            "corresponds to a power law distribution, and the intermediate flow rate is a bit hard to "
            "characterize.", ("3a", "3b", "3c")),
    Finding("F6", "gravity (a)", "for the simulations with compliance, the mean value of g is higher than we would "
            "expect for a given desired flux rate r based on the no-compliance simulations", ("4a",)),
    Finding("F7", "gravity (a)", "For r > 10^-2 at the right side of the graph, we get the same results whether we "
            "fix g or fix r.", ("4b",)),
    Finding("F8", "gravity (a)", "the height of the thin vertical lines is nearly constant for low values of r",
            ("5",)),
    Finding("F9", "gravity (b)", "For smaller values of g, clogging is easier.", ("6a",)),
    Finding("F10", "gravity (b)", "Additionally, for smaller opening size w/d, clogging is easier", ("6b",)),
    Finding("F11", "alpha (a)", "how the measured power law exponent α varies with the flux rate r at fixed "
            "stiffness s", ("7a", "7c"),
            "read as: α rises with r (the crossover to exponential as the flow speeds up)"),
    Finding("F12", "alpha (a)", "The larger uncertainties at r ~ 10^-2 [...] indicate that the power law fits become "
            "dubious", ("7b",), "read as a one-run fit's error bar, (alpha - 1)/sqrt(n_tail): it grows with alpha, "
            "so it follows 7c in part"),
    Finding("F13", "alpha (b)", "and how α varies with s at fixed r [...] The larger uncertainties at [...] "
            "s ≥ 10^-3 indicate that the power law fits become dubious, signalling the crossover to exponential "
            "distributions.", ("8a", "8c", "8b")),
    Finding("F14", "gravity, simpdf, alpha", "it is the experimental compliance that allows for us to observe the "
            "flow rate dependent crossover from avalanche behavior to continuous flow", ("9a", "9b", "9c")),
    Finding("F15", "ava (g-i)", "avalanche cases have distributions with positive skewness and there is a trend "
            "toward more symmetric distributions with skewness ≈ 0 as the mean flux rate r_expt increases",
            ("10", "10b"), "a finding about the experiments; its claims are the model's prediction for it, the "
            "positive skewness against Poisson counting noise (0.32 for 10 exits a window), not against 0"),
    Finding("F18", "model", "in practice this equation will lead to values of g in the range g ~ 10^-4 - 10^-1",
            ("11",), "read at the gravity sweep's lowest and highest rates, at each width"),
    Finding("F19", "model", "the initial transient is discarded, such that for the remaining data dA_out/dt indeed "
            "fluctuates around r a0", ("12",), "read at the alpha sweep's lowest rate, where clogs make it hardest; "
            "largely by construction (A_out = r a0 t - A_excess, so a bounded A_excess gives it): a check of the "
            "runs' windows more than a test of the model"),
    Finding("F20", "gravity (a)", "The thin vertical lines in Fig. gravity (a) show the variability of g, "
            "highlighting that the fluctuations are more significant when the desired flux rate r is small",
            ("13",), "read as the relative spread of g, lowest rate over highest"),
    Finding("F21", "gravity (a)", "Due to the logarithm in Eqn. gravity, the mean value of g is higher than "
            "\"expected\"", (), "untested: Jensen's bound <g> <= ln(1 + s <A_excess>) holds in every run by "
            "construction (g is ln(1 + s A_excess) sample by sample), so it cannot fail; what the paper's words "
            "add, <g> above the fixed-g curve at low r, is claim 4a (F6)"),
    Finding("F22", "gravtime", "Thus g rises until the clog breaks, although at that point g is larger than needed "
            "for the desired flux rate r [...] the particular yielding point (value of g for which the system "
            "unclogs) varies from clog to clog, given that the arch structure is variable.", ("14", "14b"),
            "at the slowest rate nearly every exit ends a clog (an interval longer than clog.quiet_time), so claim "
            "14's ratio is close to claim 4a's"),
    Finding("F23", "conclusions", "For fast flow rates, the driving pressure is such that the sample never clogs, "
            "so the flow rate is steadier.", ("15",), "read at the gravity sweep's fastest rate"),
    Finding("F16", "alpha (b), conclusions", "even for a quite stiff system there is still some hypothetical quite "
            "slow flux rate that would lead to avalanches", (), "untested: the stiffness sweep runs at r = 1e-3 "
            "only, so no stiff system is run at a slower rate"),
    Finding("F17", "alpha, intervalfitting", "The values of α we see in the simulation are comparable with the "
            "experimental values at the low end", (),
            "untested: it needs the experiments' α (a user's data folder), which the workflow does not have"),
)


def verdict(verdicts: Sequence[str]) -> str:
    """One finding's verdict from its claims' verdicts, by the rule above."""
    if not verdicts:
        return UNTESTED
    decided = [v for v in verdicts if v in (AGREES, DISAGREES)]
    if not decided:
        return UNRESOLVED
    if all(v == AGREES for v in decided):
        return AGREES
    if all(v == DISAGREES for v in decided):
        return DISAGREES
    return MIXED


def judge(claims) -> list[tuple[Finding, list, str]]:
    """(finding, its claims, its verdict) for every finding, from the ledger's judged claims."""
    by_id = {c.claim_id: c for c in claims}
    out = []
    for f in FINDINGS:
        mine = [by_id[i] for i in f.members(list(by_id))]
        out.append((f, mine, verdict([c.verdict for c in mine])))
    return out


def unclaimed(claims) -> list[str]:
    """Claim ids no finding holds (a test keeps this empty)."""
    return [c.claim_id for c in claims if not any(f.members([c.claim_id]) for f in FINDINGS)]
