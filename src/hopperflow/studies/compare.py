"""Two result folders of the same points, run for run: is the candidate's ensemble within noise of the reference?

    python -m hopperflow.studies.compare REFERENCE CANDIDATE [--margins mean_g=0.05 ...] [--markdown FILE]

REFERENCE and CANDIDATE are workflow results folders (``results_dir``) that
ran the same points and seeds with different engine settings (for example
fixed against adaptive steps: a config overlay with its own
``results_dir``).  Every run file under ``runs/`` present in both is
matched by name; runs are grouped by point (the name without ``_seed<k>``).
Per point and observable (compliance: ⟨g⟩, flux, α; fixed g: flux,
P_clog; each estimated as the figures publish it, analysis.observables.point_estimate) the test is the scenes study's
equivalence test (studies.scenes.equivalence: the 90% interval of the
difference of the means over runs, Welch, inside the margin stated before
running; relative margins but α's, which is absolute); the distributions of
the steady exit intervals and, under compliance, of g where clogs break are
compared by the run-permutation test (analysis.comparison.two_sample_p).
CPU per point comes from the Snakemake benchmark files of each folder
(``<folder>/benchmarks``, where the workflow writes them; else, for a folder of the earlier layout,
``<folder>/../benchmarks``; or ``--reference-benchmarks`` and
``--candidate-benchmarks``), summed over the seeds both sides have one for.
"""

from __future__ import annotations

import argparse
import math
import re
from pathlib import Path

import numpy as np

from ..analysis.comparison import two_sample_p
from ..analysis.ensemble import keyed_rng
from ..analysis.observables import point_estimate, run_samples
from ..output import write_text_atomic
from ..provenance import module_command
from ..runfile import bench_cpu, open_run
from .scenes import ABSOLUTE, Side, equivalence

MARGINS = {"mean_g": 0.05, "flux": 0.05, "alpha": 0.15, "p_clog": 0.25}
OBSERVABLES = {"compliance": ("mean_g", "flux", "alpha"), "fixed": ("flux", "p_clog")}
SEED = re.compile(r"_seed(\d+)\.nc$")


def matched_runs(ref: Path, cand: Path) -> dict[str, list[str]]:
    """point (relative path without the seed) -> the run files' relative paths present in both folders."""
    out: dict[str, list[str]] = {}
    for f in sorted((ref / "runs").rglob("*_seed*.nc")):
        rel = f.relative_to(ref).as_posix()
        if (cand / rel).exists() and SEED.search(rel):
            out.setdefault(SEED.sub("", rel), []).append(rel)
    return out


def _cpu(folder: Path, bench: Path | None, rel: str) -> float:
    # the workflow keeps benchmark files inside the results folder; a folder of the earlier layout (results/
    # itself, its benchmarks beside it at the repository root) is read too
    base = bench if bench is not None else (
        folder / "benchmarks" if (folder / "benchmarks").is_dir() else folder.parent / "benchmarks")
    tsv = base / "simulate" / Path(rel).relative_to("runs").with_suffix(".tsv")
    return bench_cpu(tsv) if tsv.exists() else math.nan


def _side(folder: Path, bench: Path | None, rels: list[str]):
    runs = [open_run(folder / rel) for rel in rels]
    cpu = np.array([_cpu(folder, bench, rel) for rel in rels])
    return runs, [run_samples(ds) for ds in runs], cpu, runs[0].attrs["driving_mode"]


def compare(ref: Path, cand: Path, margins: dict | None = None, ref_bench: Path | None = None,
            cand_bench: Path | None = None) -> list[dict]:
    """One row per point and observable (and per sample distribution), with the verdict."""
    margins = {**MARGINS, **(margins or {})}
    rows = []
    for point, rels in matched_runs(ref, cand).items():
        ro, rs, rc, mode = _side(ref, ref_bench, rels)
        co, cs, cc, _ = _side(cand, cand_bench, rels)
        both = np.isfinite(rc) & np.isfinite(cc)  # CPU over the seeds both sides have benchmark files for
        common = {"point": point, "n": len(rels), "n_cpu": int(both.sum()),
                  "cost_ratio": float(cc[both].sum() / rc[both].sum()) if both.any() else math.nan}
        for o in OBSERVABLES[mode]:
            f = point_estimate(o, ro, rng=keyed_rng("compare", point, "reference", o))
            c = point_estimate(o, co, rng=keyed_rng("compare", point, "candidate", o))
            fe, ce = Side.of(f), Side.of(c)
            margin = margins[o] if o in ABSOLUTE else margins[o] * abs(fe.estimate)
            eq = equivalence(f, c, margin)
            eq["passes"] = eq["equivalent"]  # shown equivalent: this tool has no fallback for unresolvable rows
            rows.append({**common, "observable": o, "ref_mean": fe.estimate, "ref_se": math.sqrt(fe.var),
                         "cand_mean": ce.estimate, "cand_se": math.sqrt(ce.var), "margin": margin, **eq})
        for kind in ("intervals", "g_break"):
            a, b = [s[kind] for s in rs], [s[kind] for s in cs]
            if sum(x.size for x in a) >= 5:
                rows.append({**common, "observable": f"{kind} (distribution)",
                             "p_same": two_sample_p(a, b)})
    return rows


def markdown(rows: list[dict], title: str, command: str = "") -> str:
    out = [f"# {title}", ""] + ([f"Written by `{command}`.", ""] if command else []) + [
           "Per point and observable: the mean over runs ± its standard error on each side, the difference's 90% "
           "interval (Welch) and whether it lies inside the margin (equivalence, two one-sided tests at 5%); the "
           "distributions by the KS distance with a p-value from permuting whole runs.", "",
           "| point | n | observable | reference ± SE | candidate ± SE | difference, 90% interval | margin "
           "| within | permutation p | CPU candidate/reference (runs) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "p_same" in r:
            out.append(f"| {r['point']} | {r['n']} | {r['observable']} | | | | | | {r['p_same']:.3g} | |")
            continue
        out.append(f"| {r['point']} | {r['n']} | {r['observable']} | {r['ref_mean']:.4g} ± {r['ref_se']:.2g} "
                   f"| {r['cand_mean']:.4g} ± {r['cand_se']:.2g} | {r['diff']:+.3g} [{r['ci_low']:+.3g}, "
                   f"{r['ci_high']:+.3g}] | ±{r['margin']:.3g} | {'yes' if r['passes'] else 'no'} | "
                   f"| {r['cost_ratio']:.3f} ({r['n_cpu']}) |")
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopperflow.studies.compare", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("reference", type=Path)
    ap.add_argument("candidate", type=Path)
    ap.add_argument("--margins", nargs="*", default=[], help="observable=margin (relative; alpha absolute)")
    ap.add_argument("--reference-benchmarks", type=Path, default=None)
    ap.add_argument("--candidate-benchmarks", type=Path, default=None)
    ap.add_argument("--title", default="Candidate against reference, run for run")
    ap.add_argument("--markdown", type=Path, default=None)
    args = ap.parse_args(argv)
    margins = {}
    for kv in args.margins:
        k, _, v = kv.partition("=")
        if k not in MARGINS or not v:
            ap.error(f"--margins {kv!r}: write observable=value, observable one of {', '.join(MARGINS)}")
        margins[k] = float(v)
    for folder in (args.reference, args.candidate):
        if not (folder / "runs").is_dir():
            ap.error(f"{folder}: no runs/ folder (give a workflow results_dir)")
    rows = compare(args.reference, args.candidate, margins, args.reference_benchmarks, args.candidate_benchmarks)
    if not rows:
        ap.error(f"no run files present in both {args.reference}/runs and {args.candidate}/runs")
    text = markdown(rows, args.title, module_command("hopperflow.studies.compare", argv))
    if args.markdown:
        write_text_atomic(text, args.markdown)
    print(text, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
