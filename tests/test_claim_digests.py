"""Claims fixed before the data (analysis/claim_digests.py): digests, the published ledger, deviations."""


from conftest import ROOT

from hopperflow.analysis import claim_digests as cd
from hopperflow.analysis import ledger
from hopperflow.analysis.claims import NEGATIVE, POSITIVE, Band, Claim


def _claims():
    return [Claim("6a-w1.4", "gravity (b)", "w/d = 1.4", "rho(g, P_clog)", "P_clog falls as g rises (< 0)", "sign",
                  "a test with | a pipe", NEGATIVE),
            Claim("9x", "gravity", "w/d = 2", "a quantity", "the paper's words", "|rho| <= 0.5", "its test",
                  Band(-0.5, 0.5)),
            Claim("new1", "simpic", "w/d = 1.4", "q", "w", "sign", "t", POSITIVE)]


def test_a_claims_digest_is_read_back_from_the_ledger_page_it_is_printed_on():
    claims = _claims()
    page = ledger.markdown(claims, "cmd", ["a.nc"])
    parsed = cd.parse_ledger(page)
    for c in claims:
        assert parsed[c.claim_id]["definition"] == cd.definition(c)
        assert f"- {c.claim_id} [{cd.digest(cd.definition(c))}]:" in page
    assert f"Claim set digest `{cd.set_digest({c.claim_id: cd.digest(cd.definition(c)) for c in claims})}`" in page
    # every row carries its verdict in the first published ledger and why it moved ("new1" is no claim there)
    assert f"| verdict | verdict at {cd.PUBLISHED_AT} | why it moved |" in page
    row = next(ln for ln in page.splitlines() if ln.startswith("| new1 |"))
    assert row.endswith(f"| — | {cd.NEW_CLAIM}, **undeclared** |")


def test_any_change_to_a_definitions_text_changes_its_digest():
    c = _claims()[1]
    base = cd.digest(cd.definition(c))
    for field, value in (("quantity", "a quantity "), ("paper_value", "other words"), ("test", "its test."),
                         ("tolerance", "|rho| <= 0.4")):
        moved = Claim(**{**{k: getattr(c, k) for k in ("claim_id", "figure", "scene", "quantity", "paper_value",
                                                       "tolerance", "test", "band")}, field: value})
        assert cd.digest(cd.definition(moved)) != base, field
    wider = Claim(c.claim_id, c.figure, c.scene, c.quantity, c.paper_value, c.tolerance, c.test, Band(-0.6, 0.6))
    assert cd.digest(cd.definition(wider)) != base
    # the scene (which may name data, as 9a's matched g) is not part of the definition
    other_scene = Claim(c.claim_id, c.figure, "w/d = 2, g = 0.01", c.quantity, c.paper_value, c.tolerance, c.test,
                        c.band)
    assert cd.digest(cd.definition(other_scene)) == base


def test_a_changed_claim_is_a_deviation_and_an_undeclared_one_is_shown_so():
    claims = _claims()
    first = {c.claim_id: {"definition": cd.definition(c), "verdict": "agrees",
                          "digest": cd.digest(cd.definition(c))} for c in claims[:2]}
    first["9x"]["definition"] = dict(first["9x"]["definition"], quantity="the old quantity")
    first["9x"]["digest"] = cd.digest(first["9x"]["definition"])
    first["gone"] = {"definition": cd.definition(claims[0]), "verdict": "disagrees", "digest": "0" * 12}
    rows = {d["claim_id"]: d for d in cd.deviations(cd.current_from_claims(claims), first)}
    assert rows["9x"]["kind"] == "changed" and rows["9x"]["reason"] is None  # nothing declared for 9x
    assert rows["new1"]["kind"] == "new" and rows["gone"]["kind"] == "removed"
    assert cd.reason("6a-w1.4", cd.EARLIER) is None and "6a-w1.4" not in rows  # unchanged, nothing earlier
    # a claim whose definition stayed but whose verdict moved is listed apart, with both verdicts
    same = {c.claim_id: {"definition": cd.definition(c), "verdict": "unresolved",
                         "digest": cd.digest(cd.definition(c))} for c in claims}
    now = cd.current_from_claims(claims)
    assert cd.verdict_moves(now, same) == []  # every claim unresolved then and now
    same[claims[0].claim_id]["verdict"] = "agrees"
    assert cd.verdict_moves(now, same) == [{"claim_id": claims[0].claim_id, "published_verdict": "agrees",
                                            "verdict": now[claims[0].claim_id]["verdict"]}]
    assert cd.reason("9c-w2", cd.DEVIATIONS) == cd.DEVIATIONS["9c"] and cd.reason("1b", cd.EARLIER) == cd.EARLIER["1"]


def test_every_claims_verdict_then_and_why_it_moved():
    """history(): the verdict in the first published ledger beside why it moved, for every current claim."""
    c0 = _claims()[0]
    claims = _claims() + [Claim("kept", c0.figure, c0.scene, c0.quantity, c0.paper_value, c0.tolerance, c0.test,
                                c0.band)]
    now = cd.current_from_claims(claims)
    first = {c.claim_id: {"definition": cd.definition(c), "verdict": now[c.claim_id]["verdict"],
                          "digest": cd.digest(cd.definition(c))} for c in claims}
    a, b = claims[0].claim_id, claims[1].claim_id
    first[a]["verdict"] = "agrees" if now[a]["verdict"] != "agrees" else "disagrees"
    first[b]["definition"] = dict(first[b]["definition"], quantity="the old quantity")
    first[b]["digest"] = cd.digest(first[b]["definition"])
    gone = claims[2].claim_id
    del first[gone]
    h = cd.history(now, first)
    assert set(h) == set(now)
    assert h[a] == (first[a]["verdict"], cd.SAME_DEFINITION_MOVED)
    assert h[b] == (first[b]["verdict"], f"{cd.CHANGED_DEFINITION}, **undeclared**")  # no reason declared for it
    assert h[gone][0] == "—" and h[gone][1].startswith(cd.NEW_CLAIM)
    assert h["kept"] == (now["kept"]["verdict"], "")  # same definition, same verdict


def test_the_published_ledger_is_f544938s_page_and_every_deviation_of_the_committed_ledger_is_declared():
    published = cd.published()
    assert len(published) == 34 and all(c["digest"] == cd.digest(c["definition"]) for c in published.values())
    committed = cd.parse_ledger((ROOT / "docs/generated/claims.md").read_text())
    rows = cd.deviations(committed)
    assert rows and all(d["reason"] for d in rows), [d["claim_id"] for d in rows if not d["reason"]]
    ids = {d["claim_id"] for d in rows}
    # the ones the verdicts issue names: 9a, 9c, claim 1's runs, and the observables issue's 6a and 6b
    assert {"1a", "1b", "6a-w1.4", "6a-w2", "6b", "9a-w1.4", "9a-w2", "9c-w1.4", "9c-w2"} <= ids
    page = (ROOT / "docs/generated/claims.md").read_text()
    assert "## Deviations from the first published ledger" in page and "**undeclared**" not in page


def beyond_grid_claims(tmp_path):
    """The beyond family formed for config/clogging.yaml's grid, every point with two runs (synthetic clogs, drawn
    as tests/test_clogging_summary.py draws them): the claim set its real runs would form, before them."""
    import numpy as np
    import yaml
    from test_clogging_summary import _run_file

    from hopperflow.analysis import claims_beyond
    from hopperflow.summaries_clogging import summarize_clogging

    sweeps = yaml.safe_load((ROOT / "config/clogging.yaml").read_text())["scenes"]["clogging"]["sweeps"]
    rng = np.random.default_rng(3)
    files = [str(_run_file(tmp_path / f"{name}_w{w}_seed{k}.nc", rng, w, sw["g"], k, droplets=400))
             for name, sw in sweeps.items() for w in sw["exit_width"] for k in (1, 2)]
    return claims_beyond.clogging_claims(summarize_clogging(files, laws_bootstrap=4))


def test_the_beyond_family_is_the_one_frozen_before_the_clogging_scenes_runs(tmp_path):
    """published_beyond.json holds the family's definitions for config/clogging.yaml's grid as they stood before
    its runs (frozen by ``cd.freeze(beyond_grid_claims(tmp), cd.BEYOND_FILE, commit, source)``); a claim whose
    definition moved since needs a declared reason, and the ledger's section lists it."""
    claims = beyond_grid_claims(tmp_path)
    frozen = cd.beyond_published()
    assert all(c["digest"] == cd.digest(c["definition"]) for c in frozen["claims"].values())
    rows = cd.deviations(cd.current_from_claims(claims), frozen["claims"])
    assert all(cd.reason(d["claim_id"], cd.BEYOND_DEVIATIONS) for d in rows), rows
    # 3 B1, 3 B3, B2 at the shared widths (0.9 and 1.0 for g 3e-3 and 1e-2; 1.0 to 2.2 for 1e-3 and 3e-3), B4,
    # B4s, 3 B5
    assert len(frozen["claims"]) == 3 + 3 + 2 + 7 + 2 + 3
    page = "\n".join(ledger.beyond_section(claims, "clogging.nc"))
    # B5's lack-of-fit gate came after the first seeds were seen: its three claims are declared deviations
    assert sorted(d["claim_id"] for d in rows) == ["B5-g0.001", "B5-g0.003", "B5-g0.01"]
    assert f"{len(frozen['claims']) - 3} of its {len(frozen['claims'])} frozen claims" in page
    assert "| B5-g0.01 | changed | a law preferred only where its lack-of-fit F test" in page
    # a summary that lacks points forms fewer claims; the ledger says which, and why
    fewer = [c for c in claims if not c.claim_id.startswith("B3")]
    page = "\n".join(ledger.beyond_section(fewer, "clogging.nc"))
    assert "| B3-g0.001 | removed | not formed from this summary" in page
