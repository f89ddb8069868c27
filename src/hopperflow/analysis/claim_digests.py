"""Claims fixed before the data: each claim's definition, its digest, and the deviations from the first
published ledger.

A claim's definition is what the ledger prints of it before any number: its figure, quantity, interval
method, the paper's words, the band it is judged by (``agrees if``) and how the quantity is measured
(``test``).  Its digest is a hash of those six texts; the claim set's digest a hash of every claim's.  The
definitions come from the code (claims.py); the first published ledger's are read back from its page
(``parse_ledger``) and kept in ``published_claims.json``: the committed ``docs/generated/claims.md`` of
f544938, the ledger as it stood when the verdicts issue was filed.

A claim whose digest differs from its published one is a deviation: the ledger lists it with the reason
declared here (``DEVIATIONS``) and its verdict under both definitions (the published verdict on the data of
then, the new one on the data of now).  A test refuses a changed claim with no declared reason.  Some rules
were changed after verdicts were seen but before that ledger was published; they are declared too, marked
as earlier (``EARLIER``), so that the list is whole.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

FIELDS = ("figure", "quantity", "method", "paper", "agrees_if", "test")
PUBLISHED_FILE = Path(__file__).with_name("published_claims.json")
PUBLISHED_AT = "f544938"  # the commit whose docs/generated/claims.md is the first published ledger
# The family beyond the paper (claims_beyond), frozen before config/clogging.yaml's runs: its definitions for that
# config's grid, every point with runs (docs/clogging.md).  A claim that moves from it needs a reason here.
BEYOND_FILE = Path(__file__).with_name("published_beyond.json")
BEYOND_DEVIATIONS: dict[str, str] = {
    "B5": ("a law preferred only where its lack-of-fit F test against one <s> per width, over the runs' scatter, "
           "passes at 0.05 (clogging_laws.lack_of_fit): added after the first four seeds of config/clogging.yaml's "
           "run were seen, where at g 1e-2 neither law came near the widths' own <s> (ln L -1553 and -1575 "
           "against -1479) while AIC still ranked them; the gate can only withhold a verdict, never make one "
           "(the issue after the paper, session 12)"),
}

# Reasons for the claims whose definition moved after the first published ledger, by claim id or by the id's
# stem (before its -w/-r suffix).  Each names the change and the issue that made it.
_CENSORED = ("P_clog per point is the censored estimate, clogs over every droplet passed (the droplets after a run's "
             "last clog counted), not clogs over the exits before the last clog (the observables issue)")
_FLOWING = ("fixed-g likelihood ratios from flowing intervals only (an interval spanning a clog and its arch "
            "reset left out)")
_PERMUTATION = ("the sign of the rank correlation decided by an exact permutation test of the points' estimates, not "
                "by the percentile bootstrap over runs, which the calibration study shows deciding a sign 1.3-1.9 "
                "times as often as its level allows over 6 points, and decided only where the points' standard "
                "errors differ at most 5-fold (P_clog's relative errors, for 6a), where the study measured that rule "
                "delivering (the "
                "verdicts issue)")
_PER_RUN = ("alpha as the mean over runs of each run's own fit with a Student t interval, not the pooled fit with a "
            "percentile bootstrap over runs, which the calibration study shows missing 3.2-3.9 times as often as "
            "nominal at 0.99 (the verdicts issue)")
DEVIATIONS: dict[str, str] = {
    "1a": f"{_PER_RUN}; its band the fit systematic measured over the cuts a reader could choose, not 0.3 asserted",
    "1b": ("the spread of the model's window ratio over runs against the paper's one window 0.096 short, not the "
           "mean ratio against 0.90 +- 0.1, whose edge compliance holds the mean at (the verdicts issue)"),
    "2a": ("the lowest rate's relative spread of g over the highest rate's (> 2, Student t on the log), not the "
           "sign of a rank correlation over the scene's 4 rates, which no calibrated test can decide at 95% (the "
           "permutation test's smallest p-value over 4 points is 2/24) (the verdicts issue)"),
    "3a": f"{_PER_RUN}; its band the fit systematic measured over the cuts a reader could choose, not 0.3 asserted",
    "3b": (f"{_PER_RUN}; the paper's 6.5 within the fit systematic measured over the cuts a reader could choose, not "
           "alpha > 3, which read 'a bit hard to characterize' as a crossover sign"),
    "3c": ("the likelihood ratio as the mean over runs of each run's own, Student t, not the pooled ratio with a "
           "percentile bootstrap (the verdicts issue)"),
    "6a": f"{_CENSORED}; {_PERMUTATION}",
    "5": ("the spread of g on the log axis the paper's figure draws it on, ln(p90/p10), not p90 - p10 (the "
          "verdicts issue)"),
    "6b": "the same censored P_clog in both sums (the observables issue)",
    "7a": _PERMUTATION,
    "7b": ("a one-run fit's error bar on alpha, (alpha - 1)/sqrt(n_tail), mean over runs, as the paper's error bars "
           "are its fits', not the spread of alpha over seeds with its F interval (the verdicts issue)"),
    "7c": ("new: the size of the rise of alpha from the sweep's smallest to its largest rate, Welch t on per-run "
           "fits, beside the rank correlation's sign, which orders the points but says nothing of how far alpha "
           "rises (the verdicts issue)"),
    "8a": _PERMUTATION,
    "8b": _PER_RUN,
    "8c": ("new: the rise of alpha from the sweep's smallest to its largest stiffness, Welch t on per-run fits "
           "(the verdicts issue)"),
    "9a": (f"{_FLOWING} (the observables issue); the difference of the means over runs of each run's ratio, Welch "
           "t, not of the pooled ratios with a bootstrap (the verdicts issue)"),
    "9b": _PERMUTATION,
    "9c": (f"{_FLOWING} (the observables issue); by permutation, which can only detect a trend (then it "
           "disagrees): no calibrated method shows |rho| <= 0.5, so it cannot agree (the verdicts issue)"),
    "10": _PERMUTATION,
    "10b": ("new: the model's prediction for the experiments' positive skewness, against the skewness Poisson "
            "counts of mean 10 a window already have (0.32), not against 0 (the verdicts issue)"),
    "4a": ("new: the low-r side of Fig. gravity (a) at every rate up to 1e-3, where the first ledger read the "
           "lowest rate only (the verdicts issue)"),
    "11": "new: a simulation finding of the paper the first ledger did not test, g ~ 1e-4 - 1e-1 (the verdicts issue)",
    "12": ("new: a simulation finding of the paper the first ledger did not test, the outflow around r a0 after the "
           "transient (the verdicts issue)"),
    "14": ("new: a simulation finding of the paper the first ledger did not test, g at a clog's break larger than "
           "the flux needs (the verdicts issue)"),
    "14b": ("new: a simulation finding of the paper the first ledger did not test, the unclogging g varying from "
            "clog to clog (the verdicts issue)"),
    "15": ("new: a simulation finding of the paper the first ledger did not test, no clogs at fast rates (the "
           "verdicts issue)"),
    "13": ("new: a simulation finding of the paper the first ledger did not test, fluctuations of g larger at small "
           "r (the verdicts issue)"),
}
# Rules changed after verdicts were seen, before the first published ledger: declared, not detected.
EARLIER: dict[str, str] = {
    "9a": "the matched fixed-g flux must lie within a factor 2 of the rate (else unresolved), added at 300eece "
          "after a ledger had compared r = 1e-4 with a fixed-g flux ten times higher (9a-w2 disagreed there)",
    "9c": "the fixed g whose runs give no likelihood ratio (too few steady intervals) are skipped, added at "
          "89bebf1 after a ledger had shown 9c-w1.4 undefined",
    "1": "claims 1a and 1b read the simpic scene's own runs, every seed, to 600 steady exits (300eece), where "
         "earlier ledgers had read other runs",
}
# Changes after the data that touch every claim of a kind, not one definition.
GENERAL: tuple[str, ...] = (
    "No claim is decided by a bootstrap (the verdicts issue): every claim has a method the calibration study "
    "measured (Student t, on the log for ratios, F for a spread ratio, the permutation test for a trend), and a "
    "claim whose method cannot apply to its data (fewer than 2 runs with a value) is unresolved.",
    "Every bootstrap claim's replicates: the resampling streams are keyed by the point's parameter values and "
    "the claim's id, where they followed a point's index in its grid and the claims' order (the observables "
    "issue); on the same runs the claims that read no P_clog and no fixed-g interval kept their estimates, and "
    "their intervals moved in the third digit at most.",
)


def digest(definition: Mapping[str, str]) -> str:
    """12 hex digits of SHA-256 over the definition's texts, in FIELDS order."""
    text = json.dumps([str(definition[k]) for k in FIELDS], ensure_ascii=False)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def set_digest(digests: Mapping[str, str]) -> str:
    """The claim set's digest: over every (claim id, digest), sorted by id."""
    return hashlib.sha256(json.dumps(sorted(digests.items())).encode()).hexdigest()[:12]


def definition(claim) -> dict[str, str]:
    """A Claim's definition, the texts the ledger page prints for it."""
    return {"figure": claim.figure, "quantity": claim.quantity, "method": claim.measured.method,
            "paper": claim.paper_value, "agrees_if": f"{claim.tolerance} {claim.band.text()}", "test": claim.test}


def _cells(row: str) -> list[str]:
    """A Markdown table row's cells, escaped pipes restored."""
    parts = re.split(r"(?<!\\)\|", row.strip())[1:-1]
    return [p.strip().replace("\\|", "|") for p in parts]


TEST_LINE = re.compile(r"^- (?P<id>[^:\s]+)(?: \[[0-9a-f]{12}\])?: (?P<test>.*)$")


def parse_ledger(md: str) -> dict[str, dict]:
    """Claim id -> {"definition": ..., "verdict": ...} from a ledger page (ledger.markdown)."""
    lines = md.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("| claim |"))
    cols = _cells(lines[head])
    out: dict[str, dict] = {}
    for ln in lines[head + 2:]:
        if not ln.startswith("|"):
            break
        row = dict(zip(cols, _cells(ln), strict=True))
        out[row["claim"]] = {"definition": {"figure": row["figure"], "quantity": row["quantity"],
                                            "method": row["method"], "paper": row["paper"],
                                            "agrees_if": row["agrees if"]},
                             "verdict": row["verdict"].strip("*")}
    for ln in lines:
        m = TEST_LINE.match(ln)
        if m and m["id"] in out:
            out[m["id"]]["definition"]["test"] = m["test"]
    return out


def published() -> dict[str, dict]:
    """The first published ledger's claims: id -> definition, verdict and digest."""
    return json.loads(PUBLISHED_FILE.read_text())["claims"]


def reason(claim_id: str, table: Mapping[str, str]) -> str | None:
    """The declared reason for ``claim_id``: its own entry, else its stem's (1a -> 1, 9c-w2 -> 9c)."""
    stem = claim_id.split("-")[0]
    for key in (claim_id, stem, re.sub(r"[a-z]+$", "", stem)):
        if key in table:
            return table[key]
    return None


def deviations(current: Mapping[str, dict], first: Mapping[str, dict] | None = None) -> list[dict]:
    """Every claim whose definition moved since the first published ledger, or that a declared earlier change
    touched: id, what happened (changed, new, removed, earlier), the reason, both verdicts and digests."""
    first = published() if first is None else first
    out = []
    for cid in sorted(set(current) | set(first)):
        now, then = current.get(cid), first.get(cid)
        d_now = digest(now["definition"]) if now else None
        d_then = then["digest"] if then else None
        kind = ("new" if then is None else "removed" if now is None else "changed" if d_now != d_then
                else "earlier" if reason(cid, EARLIER) else None)
        if kind is None:
            continue
        why = reason(cid, EARLIER) if kind == "earlier" else reason(cid, DEVIATIONS)
        if kind == "changed" and reason(cid, EARLIER):
            why = f"{why}; earlier: {reason(cid, EARLIER)}" if why else None
        out.append({"claim_id": cid, "kind": kind, "reason": why,
                    "published_verdict": then["verdict"] if then else "—",
                    "verdict": now["verdict"] if now else "—", "published_digest": d_then or "—",
                    "digest": d_now or "—"})
    return out


def verdict_moves(current: Mapping[str, dict], first: Mapping[str, dict] | None = None) -> list[dict]:
    """Claims whose definition is the published one but whose verdict moved: their interval's level moves
    with the family (Holm), and their data with the runs."""
    first = published() if first is None else first
    return [{"claim_id": cid, "published_verdict": first[cid]["verdict"], "verdict": now["verdict"]}
            for cid, now in sorted(current.items()) if cid in first
            and digest(now["definition"]) == first[cid]["digest"] and now["verdict"] != first[cid]["verdict"]]


SAME_DEFINITION_MOVED = "same definition; its Holm level and its runs moved"
NEW_CLAIM = "new claim (Deviations)"
CHANGED_DEFINITION = "definition changed (Deviations)"


def history(current: Mapping[str, dict], first: Mapping[str, dict] | None = None) -> dict[str, tuple[str, str]]:
    """Per current claim: (its verdict in the first published ledger, why it moved since): NEW_CLAIM or
    CHANGED_DEFINITION, whose declared reasons the Deviations table gives (a claim whose reason is not declared
    says so), SAME_DEFINITION_MOVED for an unchanged definition whose verdict moved, "" for one that did not
    move."""
    first = published() if first is None else first
    rows = {d["claim_id"]: d for d in deviations(current, first)}
    out = {}
    for cid, now in current.items():
        then, d = first.get(cid), rows.get(cid)
        if then is None:
            out[cid] = ("—", NEW_CLAIM if d["reason"] else f"{NEW_CLAIM}, **undeclared**")
        elif d is not None and d["kind"] == "changed":
            out[cid] = (then["verdict"], CHANGED_DEFINITION if d["reason"] else f"{CHANGED_DEFINITION}, **undeclared**")
        elif now["verdict"] != then["verdict"]:
            out[cid] = (then["verdict"], SAME_DEFINITION_MOVED)
        else:
            out[cid] = (then["verdict"], "")
    return out


def beyond_published() -> dict:
    """The family beyond the paper as frozen before the clogging scene's runs: commit, source and claims."""
    return json.loads(BEYOND_FILE.read_text())


def freeze(claims: Sequence, path: Path, commit: str, source: str) -> None:
    """Freeze claims' definitions before their data: no verdict, their digests (the beyond family's, from a
    summary shaped like its config's grid; tests/test_claim_digests.py writes and checks it)."""
    frozen = {c.claim_id: {"definition": definition(c), "verdict": "—", "digest": digest(definition(c))}
              for c in claims}
    path.write_text(json.dumps({"commit": commit, "source": source, "claims": frozen}, indent=1,
                               ensure_ascii=False) + "\n")


def write_published(md: str, path: Path = PUBLISHED_FILE) -> None:
    """Freeze a ledger page as the published claims (done once, from ``git show f544938:docs/generated/claims.md``)."""
    claims = {cid: dict(c, digest=digest(c["definition"])) for cid, c in parse_ledger(md).items()}
    path.write_text(json.dumps({"commit": PUBLISHED_AT, "source": "docs/generated/claims.md", "claims": claims},
                               indent=1, ensure_ascii=False) + "\n")


def current_from_claims(claims: Sequence) -> dict[str, dict]:
    """Claims (claims.Claim) as deviations() reads them."""
    return {c.claim_id: {"definition": definition(c), "verdict": c.verdict} for c in claims}
