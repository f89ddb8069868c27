"""Running the cases of tests/bad_inputs.py in-process and judging the answers; the Markdown table of them.

Shared by tests/test_bad_inputs.py and the generator (``python tests/bad_inputs.py --markdown FILE``).
"""

from __future__ import annotations

import contextlib
import datetime
import io
import math
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

from bad_inputs import DIR, LIMIT_S, Case, config_text


def make_templates(folder: Path) -> Path:
    """The session's files in ``folder``: c.yaml (TINY), packing.nc (packed from it) and run.nc (a run of it)."""
    from hopperflow import cli

    folder.mkdir(parents=True, exist_ok=True)
    (folder / "c.yaml").write_text(config_text())
    with contextlib.redirect_stderr(io.StringIO()):
        for argv in (["pack", "c.yaml", "-o", "packing.nc", "--quiet"],
                     ["simulate", "c.yaml", "--packing", "packing.nc", "-o", "run.nc", "--quiet"]):
            with contextlib.chdir(folder):
                if cli.main(argv) != 0:
                    raise RuntimeError(f"hopperflow {' '.join(argv)} failed in {folder}")
    return folder


def set_up(case: Case, templates: Path, folder: Path) -> Path:
    """``folder`` with the session's files and the case's own."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("c.yaml", "packing.nc", "run.nc"):
        shutil.copy(templates / name, folder / name)
    for name, content in case.files.items():
        path = folder / name
        if content == DIR:
            path.mkdir()
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
    return folder


def listing(folder: Path) -> dict[str, str]:
    """Every file and folder below ``folder``: relative path -> "dir" or the file's size and modification time."""
    return {str(p.relative_to(folder)): "dir" if p.is_dir() else f"{p.stat().st_size} {p.stat().st_mtime_ns}"
            for p in sorted(folder.rglob("*"))}


@dataclass
class Outcome:
    code: int
    stdout: str
    stderr: str
    seconds: float = math.nan
    before: dict | None = None  # the folder's listing before and after the command
    after: dict | None = None


def exit_code(exc: SystemExit) -> int:
    return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)


def run_case(case: Case, folder: Path) -> Outcome:
    """Run the case's command in-process in ``folder`` (set up already)."""
    from hopperflow import cli

    before = listing(folder)
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with contextlib.chdir(folder), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(list(case.argv))
        except SystemExit as exc:
            code = exit_code(exc)
    return Outcome(code, out.getvalue(), err.getvalue(), time.perf_counter() - t0, before, listing(folder))


def problems(case: Case, o: Outcome, folder: Path) -> list[str]:
    """What is wrong with this answer to the case (empty: it is right)."""
    bad = [] if o.code == case.code else [f"exit code {o.code}, expected {case.code}"]
    if case.message not in (o.stdout if case.code == 0 else o.stderr):
        bad.append(f"message {case.message!r} not in the output")
    lines = o.stderr.splitlines()
    bad += [f"stderr line not from hopperflow: {line!r}" for line in lines if not line.startswith("hopperflow")]
    if "Traceback" in o.stderr + o.stdout:
        bad.append("a traceback")
    if case.code != 0 and len(lines) != case.lines:
        bad.append(f"{len(lines)} stderr lines, expected {case.lines}")
    if o.before is not None and o.after != o.before:
        changed = sorted(set(o.before) ^ set(o.after) | {k for k, v in o.before.items() if o.after.get(k) != v})
        bad.append(f"the folder changed: {', '.join(changed)}")
    bad += [f"output {out} left behind" for out in case.outputs
            if (folder / out).exists() and out not in (o.before or {})]
    return bad


def skip_reason(case: Case) -> str | None:
    """Why a case cannot be run here (a machine large enough to hold what it asks for)."""
    from hopperflow import preflight

    if case.id == "size-n-10-million" and preflight.MEMORY_FRACTION * preflight.machine_memory() > 10**7 * 4096:
        return "this machine can hold 10 million droplets"
    return None


# ---- the Markdown table ---------------------------------------------------------------------
def _cell(text: str, code: bool = False) -> str:
    """``text`` as one table cell: lines joined by <br>, | escaped, and < and > unless it is code (in backticks)."""
    if code:
        return "`" + text.replace("|", "\\|") + "`"
    lines = (line.replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;") for line in text.strip().splitlines())
    return "<br>".join(lines) or "—"


def markdown(results: list[tuple[Case, Outcome | None, list[str]]], command: str) -> str:
    from hopperflow.provenance import provenance

    prov = provenance()
    today = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    slowest = max((o.seconds for _, o, _ in results if o), default=math.nan)
    wrong = sum(bool(b) and not c.known_bug for c, _, b in results)
    known = sum(bool(b) and bool(c.known_bug) for c, _, b in results)
    lines = ["# Bad input: what the command line answers (generated)", "",
             f"Generated by `{command}` on {today}, hopperflow {prov['hopperflow_version']} (git "
             f"{prov['git_commit']}, Python {prov['python_version']}); regenerate it rather than editing it.", "",
             "Each command ran in-process in a folder of its own holding `c.yaml` (a good engine config of "
             "20 droplets), `packing.nc` (a packing made from it), `run.nc` (a run of it) and the files the case "
             "names. Exit status 2: bad input, refused before any work; 1: a failed run or write; 0: done. "
             "Nothing is written by a refused command.", "",
             f"{len(results)} cases; slowest {slowest:.3g} s (limit {LIMIT_S:g} s); "
             f"{wrong} not as expected; {known} known bugs (marked).", "",
             "| case | input | command | exit | message | s |", "|---|---|---|---|---|---|"]
    for case, o, bad in results:
        if o is None:
            lines.append(f"| `{case.id}` | {_cell(case.what)} | {_cell(case.command, True)} | — | skipped: "
                         f"{_cell(bad[0])} | — |")
            continue
        msg = _cell(o.stderr) if case.code else f"prints {_cell(case.message)}"
        flag = "" if not bad else " **NOT AS EXPECTED: " + _cell("; ".join(bad)) + "**"
        if case.known_bug and bad:
            flag = f" **known bug: {_cell(case.known_bug)}**"
        lines.append(f"| `{case.id}` | {_cell(case.what)} | {_cell(case.command, True)} | {o.code} | "
                     f"{msg}{flag} | {o.seconds:.3f} |")
    return "\n".join(lines) + "\n"


def run_all(cases: list[Case], work: Path) -> list[tuple[Case, Outcome | None, list[str]]]:
    templates = make_templates(work / "templates")
    results = []
    for k, case in enumerate(cases):
        reason = skip_reason(case)
        if reason:
            results.append((case, None, [reason]))
            continue
        folder = set_up(case, templates, work / f"case{k}")
        o = run_case(case, folder)
        bad = problems(case, o, folder)
        if o.seconds > LIMIT_S:
            bad.append(f"took {o.seconds:.3g} s, more than {LIMIT_S:g} s")
        if case.known_bug and not bad:
            bad.append(f"answered as expected, though marked as a known bug ({case.known_bug}): unmark it")
        results.append((case, o, bad))
        flag = f"  KNOWN BUG: {case.known_bug}" if case.known_bug and bad else f"  WRONG: {'; '.join(bad)}"
        print(f"{o.seconds:7.3f} s  exit {o.code}  {case.id}" + (flag if bad else ""))
    return results


