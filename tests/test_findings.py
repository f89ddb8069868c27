"""One verdict per finding of the paper (analysis/findings.py)."""

import yaml
from conftest import ROOT

from hopperflow.analysis import claim_digests, findings
from hopperflow.analysis.claims import AGREES, DISAGREES, UNRESOLVED


def test_the_finding_rule_stated_in_advance():
    v = findings.verdict
    assert v([AGREES, UNRESOLVED, AGREES]) == AGREES
    assert v([DISAGREES, UNRESOLVED]) == DISAGREES
    assert v([AGREES, DISAGREES, UNRESOLVED]) == findings.MIXED
    assert v([UNRESOLVED, UNRESOLVED]) == UNRESOLVED
    assert v([]) == findings.UNTESTED


def test_stems_hold_their_rows_and_only_theirs():
    f = findings.Finding("X", "gravity", "words", ("4b", "1"))
    assert f.members(["4b-w1.4-r0.03", "4b-w2-r0.1", "4a-w1.4", "1", "1a", "10-w2"]) == [
        "4b-w1.4-r0.03", "4b-w2-r0.1", "1"]


def test_every_claim_of_the_ledger_sits_under_exactly_one_finding_and_the_page_leads_with_the_findings():
    page = (ROOT / "docs/generated/claims.md").read_text()
    ids = list(claim_digests.parse_ledger(page))
    # the calibration study's surrogate ledger is this ledger's shape: its claims and its permutation trends
    surrogate = yaml.safe_load((ROOT / "config/paper.yaml").read_text())["calibration"]["ledger"]
    assert len(ids) == len(set(ids)) and "could be tested" in page
    assert f"; {surrogate['claims']} could be tested" in page  # Holm's m
    assert page.count("| permutation test |") == len(surrogate["trends"])
    for cid in ids:
        holders = [f.finding_id for f in findings.FINDINGS if f.members([cid])]
        assert len(holders) == 1, (cid, holders)
    untested = [f for f in findings.FINDINGS if not f.claims]
    assert untested and all(f.note.startswith("untested:") for f in untested)
    assert page.index("## Findings") < page.index("## Claims") < page.index("| claim | figure |")
    assert f"{len(findings.FINDINGS)} findings of the paper:" in page
    assert "decided claims, by interval method and what the calibration study" in page
    assert findings.calibration_of("permutation test").startswith("exact for exchangeable points")
    assert findings.calibration_of("Student t").startswith("delivers for symmetric runs")
