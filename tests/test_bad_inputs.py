"""Every bad input of tests/bad_inputs.py gets its exit code and message, one ``hopperflow`` line per
problem, no traceback and no file left behind; a few of them checked again from outside, as real commands."""

import os
import subprocess
import sys
from collections import Counter

import bad_input_runner as run
import bad_inputs as b
import pytest

# run as `python -m hopperflow ...` too: one of each kind of check
FROM_OUTSIDE = ("simulate-o-proc", "packing-is-run", "config-duplicate-key", "inf-driving-rate", "set-no-equals",
                "fit-nan", "table-run", "no-command", "fit-one-interval")


@pytest.fixture(scope="module")
def templates(tmp_path_factory):
    return run.make_templates(tmp_path_factory.mktemp("bad_input_templates"))


def _params(cases):
    return [pytest.param(c, id=c.id, marks=[pytest.mark.xfail(reason=c.known_bug, strict=True)] if c.known_bug
                         else []) for c in cases]


def _case(case_id):
    return next(c for c in b.CASES + b.ACCEPTED if c.id == case_id)


def test_the_cases_are_many_and_named_once():
    assert len(b.CASES) >= 70
    ids = Counter(c.id for c in b.CASES + b.ACCEPTED)
    assert [i for i, n in ids.items() if n > 1] == []
    assert all(c.code == 0 for c in b.ACCEPTED) and all(c.code != 0 for c in b.CASES)


@pytest.mark.parametrize("case", _params(b.CASES + b.ACCEPTED))
def test_a_bad_input_is_answered_in_one_line_per_problem(case, templates, tmp_path, monkeypatch):
    reason = run.skip_reason(case)
    if reason:
        pytest.skip(reason)
    monkeypatch.setenv("HOPPERFLOW_NO_PROGRESS", "1")
    folder = run.set_up(case, templates, tmp_path / "case")
    outcome = run.run_case(case, folder)
    assert run.problems(case, outcome, folder) == [], outcome.stderr


@pytest.mark.parametrize("case", _params(_case(i) for i in FROM_OUTSIDE))
def test_the_same_from_outside(case, templates, tmp_path):
    folder = run.set_up(case, templates, tmp_path / "case")
    before = run.listing(folder)
    env = {**os.environ, "HOPPERFLOW_NO_PROGRESS": "1"}
    r = subprocess.run([sys.executable, "-m", "hopperflow", *case.argv], cwd=folder, env=env, capture_output=True,
                       text=True, timeout=120)
    outcome = run.Outcome(r.returncode, r.stdout, r.stderr, before=before, after=run.listing(folder))
    assert run.problems(case, outcome, folder) == [], r.stderr
