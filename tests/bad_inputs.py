"""Bad inputs to the ``hopperflow`` command line: each case, the files it needs, and what it must answer.

The data of tests/test_bad_inputs.py, and the generator of docs/generated/bad_inputs.md:

    python tests/bad_inputs.py --markdown docs/generated/bad_inputs.md

A case runs in a folder of its own holding ``c.yaml`` (a good tiny engine
config, TINY), ``packing.nc`` (a packing made from it) and ``run.nc`` (a run
of it), both made once per session, plus the files the case names: text
(YAML, CSV), bytes, an empty directory (DIR).  Its command is run there.
A refusal (CASES) must end with its exit code and one ``hopperflow...``
line per problem on stderr, one of them holding its message, no traceback,
and the folder as it was: no output, no temporary file.  The cases of
ACCEPTED are not refusals but must not crash: exit 0 and the message in
what they print.  tests/bad_input_runner.py runs and judges them.
"""

from __future__ import annotations

import os
import shlex
import sys
from dataclasses import dataclass, field
from pathlib import Path

DIR = "<directory>"  # a file of a case that is an empty directory
LIMIT_S = 5.0  # every case is answered within this


def config_text(changes: dict[str, str] | None = None) -> str:
    """TINY with ``{"section.key": "YAML value"}`` changed or added."""
    sections = {s: dict(keys) for s, keys in TINY.items()}
    for dotted, value in (changes or {}).items():
        sec, key = dotted.split(".", 1)
        sections.setdefault(sec, {})[key] = value
    return "".join(f"{s}: {{{', '.join(f'{k}: {v}' for k, v in keys.items())}}}\n" for s, keys in sections.items())


# 20 droplets, a few hundred steps: section -> key -> YAML text of the value
TINY = {
    "droplets": {"n": "20"},
    "hopper": {"exit_width": "1.4", "channel_width": "5.0"},
    "integrator": {"viscous": "lagged"},
    "packing": {"max_time": "300.0"},
    "run": {"max_time": "50.0", "exits": "1000", "transient_exits": "0", "sample_dt": "1.0"},
}
WORKFLOW = "engine:\n" + "".join(f"  {line}\n" for line in config_text().splitlines())


@dataclass(frozen=True)
class Case:
    id: str
    what: str  # the input, in words
    argv: tuple[str, ...]
    message: str  # a substring of what it prints (stderr for a refusal, stdout for an accepted case)
    files: dict[str, str | bytes] = field(default_factory=dict)  # name in the folder -> text, bytes or DIR
    code: int = 2
    lines: int = 1  # of stderr, for a refusal: one per problem
    known_bug: str | None = None  # why the answer is not yet as it should be (the test expects it to fail)

    @property
    def command(self) -> str:
        return shlex.join(["hopperflow", *self.argv])

    @property
    def outputs(self) -> list[str]:
        """The files the command was told to write (-o, --output, --csv)."""
        a = self.argv
        return [a[i + 1] for i, x in enumerate(a[:-1]) if x in ("-o", "--output", "--csv")]


def C(id: str, what: str, command: str, message: str, files=None, code: int = 2, lines=1, known_bug=None) -> Case:
    return Case(id, what, tuple(shlex.split(command)), message, dict(files or {}), code, lines, known_bug)


def sim(id: str, what: str, text: str | bytes, message: str, lines=1) -> Case:
    """``simulate`` on the config file bad.yaml holding ``text``."""
    return C(id, what, "simulate bad.yaml -o out.nc --quiet", message, {"bad.yaml": text}, lines=lines)


def key(id: str, dotted: str, value: str, message: str) -> Case:
    """``simulate`` on TINY with one key set to the YAML text ``value``."""
    return sim(id, f"config with {dotted}: {value}", config_text({dotted: value}), message)


CSV_NO_COLUMN = "time\n1.0\n2.0\n3.0\n"
BINARY = bytes(range(256)) * 4
OUTPUTS = [
    C("simulate-o-directory", "simulate -o an existing directory", "simulate c.yaml -o outdir --quiet",
      "output outdir is a directory", {"outdir": DIR}),
    C("pack-o-directory", "pack -o an existing directory", "pack c.yaml -o outdir --quiet",
      "output outdir is a directory", {"outdir": DIR}),
    C("simulate-o-proc", "simulate -o in /proc (not writable)", "simulate c.yaml -o /proc/run.nc --quiet",
      "cannot write in /proc"),
    C("pack-o-proc", "pack -o in /proc (not writable)", "pack c.yaml -o /proc/packing.nc --quiet",
      "cannot write in /proc"),
    C("simulate-o-under-file", "simulate -o below a file", "simulate c.yaml -o c.yaml/run.nc --quiet",
      "c.yaml is a file, not a folder"),
    C("pack-o-under-file", "pack -o below a file", "pack c.yaml -o c.yaml/packing.nc --quiet",
      "c.yaml is a file, not a folder"),
    C("simulate-o-deep-under-file", "simulate -o two folders below a file",
      "simulate c.yaml -o c.yaml/a/b/run.nc --quiet", "c.yaml is a file, not a folder"),
    C("summarize-o-under-file", "summarize -o below a file", "summarize gravity run.nc -o c.yaml/s.nc",
      "c.yaml is a file, not a folder"),
]
PACKINGS = [
    C("packing-is-yaml", "--packing a YAML file", "simulate c.yaml -o out.nc --packing c.yaml --quiet",
      "packing file c.yaml is not a NetCDF file"),
    C("packing-is-run", "--packing a run file", "simulate c.yaml -o out.nc --packing run.nc --quiet",
      "packing file run.nc is a run file, not a packing file"),
    C("packing-missing", "--packing a missing file", "simulate c.yaml -o out.nc --packing none.nc --quiet",
      "packing file none.nc does not exist"),
    C("packing-directory", "--packing a directory", "simulate c.yaml -o out.nc --packing outdir --quiet",
      "packing file outdir is not a file", {"outdir": DIR}),
    C("packing-other-width", "--packing made for another channel width",
      "simulate c.yaml -o out.nc --packing packing.nc --set hopper.channel_width=6.0 --quiet",
      "was made for other parameters", lines=2),
    C("packing-other-n-and-radius", "--packing made for other n and polydispersity",
      "simulate c.yaml -o out.nc --packing packing.nc --set droplets.n=21 --set droplets.polydispersity=0.2 "
      "--quiet", "droplets.n: packing has 20, run wants 21", lines=3),
    C("packing-text-nc", "--packing a text file named .nc", "simulate c.yaml -o out.nc --packing fake.nc --quiet",
      "fake.nc is not a NetCDF file", {"fake.nc": "not a packing\n"}),
]
CONFIG_FILES = [
    C("config-missing", "a config file that does not exist", "simulate none.yaml -o out.nc --quiet",
      "config file none.yaml does not exist"),
    C("config-directory", "a directory as config file", "simulate outdir -o out.nc --quiet",
      "config file outdir is a directory", {"outdir": DIR}),
    sim("config-empty", "an empty config file", "", "bad.yaml is empty"),
    sim("config-comments-only", "a config file of comments only", "# nothing here\n", "bad.yaml is empty"),
    sim("config-binary", "a binary file as config", BINARY, "bad.yaml cannot be read"),
    sim("config-duplicate-key", "a key given twice", "droplets: {n: 20, n: 30}\n", "the key 'n' appears twice"),
    sim("config-duplicate-section", "a section given twice", config_text() + "droplets: {n: 30}\n",
        "the key 'droplets' appears twice (first on line 1)"),
    sim("config-unclosed-brace", "invalid YAML: an unclosed brace", "droplets: {n: 20\n", "not valid YAML"),
    sim("config-tab-indent", "invalid YAML: a tab as indentation", "droplets:\n\tn: 20\n", "not valid YAML"),
    sim("config-unhashable-key", "invalid YAML: a list as key", "? [a, b]\n: 1\n", "not valid YAML"),
    sim("config-list", "a list instead of a mapping", "- droplets\n- hopper\n", "config must be a mapping"),
    sim("config-scalar", "a number instead of a mapping", "42\n", "config must be a mapping"),
    sim("config-workflow", "a workflow config given to simulate", WORKFLOW, "bad.yaml is a workflow config"),
    C("config-workflow-validate", "a workflow config given to validate", "validate wf.yaml",
      "wf.yaml is a workflow config", {"wf.yaml": WORKFLOW}),
    C("config-workflow-pack", "a workflow config given to pack", "pack wf.yaml -o p.nc --quiet",
      "wf.yaml is a workflow config", {"wf.yaml": WORKFLOW}),
    sim("config-unknown-section", "an unknown section", config_text() + "pump: {rate: 1}\n",
        "pump: unknown section"),
    key("config-unknown-key", "driving.speed", "1", "driving.speed: unknown key"),
    sim("config-section-not-mapping", "a section that is a number", "droplets: 20\n",
        "droplets = 20: must be a mapping of keys"),
    sim("config-three-problems", "three bad keys at once",
        config_text({"droplets.n": "0", "driving.rate": "-1", "integrator.method": "rk5"}),
        "droplets.n = 0: out of range", lines=3),
]
TYPES = [
    key("type-n-word", "droplets.n", "many", "droplets.n = 'many': must be an integer"),
    key("type-n-fraction", "droplets.n", "20.5", "droplets.n = 20.5: must be an integer"),
    key("type-bool-as-number", "hopper.exit_blocked", "1", "hopper.exit_blocked = 1: must be true or false"),
    key("type-unknown-choice", "integrator.method", "rk5", "must be one of rk4, rk2, euler"),
    key("type-list-as-number", "driving.rate", "[1, 2]", "driving.rate = [1, 2]: must be a number"),
    key("type-true-as-number", "driving.rate", "true", "driving.rate = True: must be a number"),
    key("type-null", "driving.rate", "null", "driving.rate = None: must be a number"),
    key("type-quoted-number", "driving.rate", "'1e-2'", "driving.rate = '1e-2': must be a number"),
    key("type-exits-word", "run.exits", "all", "run.exits = 'all': must be an integer"),
    key("type-snapshots-scalar", "run.snapshot_times", "5", "run.snapshot_times = 5: must be a list of times"),
    key("type-mode-number", "driving.mode", "1", "driving.mode = 1: must be one of compliance, fixed"),
]
RANGES = [
    key("range-n-zero", "droplets.n", "0", "droplets.n = 0: out of range: allowed >= 1"),
    key("range-polydispersity", "droplets.polydispersity", "0.5", "out of range: allowed in [0, 0.3]"),
    key("range-angle-90", "hopper.angle_deg", "90", "hopper.angle_deg = 90.0: out of range"),
    key("range-rate-negative", "driving.rate", "-1e-3", "driving.rate = -0.001: out of range: allowed > 0"),
    key("range-tol", "integrator.tol", "0.1", "integrator.tol = 0.1: out of range"),
    key("range-skin-zero", "integrator.skin", "0", "integrator.skin = 0.0: out of range"),
    key("range-g-start", "driving.g_start", "2", "driving.g_start = 2.0: out of range"),
    key("range-transient-window", "run.transient_window", "1", "run.transient_window = 1: out of range"),
    key("range-snapshot-negative", "run.snapshot_times", "[-1.0]", "must be a list of times >= 0"),
    key("range-seed-negative", "run.seed", "-1", "run.seed = -1: out of range"),
]
INFINITE = [
    key("inf-radius-mean", "droplets.radius_mean", ".inf", "droplets.radius_mean = inf: must be finite"),
    key("inf-channel-width", "hopper.channel_width", ".inf", "hopper.channel_width = inf: must be finite"),
    key("inf-packing-max-time", "packing.max_time", ".inf", "packing.max_time = inf: must be finite"),
    key("inf-sample-dt", "run.sample_dt", ".inf", "run.sample_dt = inf: must be finite"),
    key("inf-driving-g", "driving.g", ".inf", "driving.g = inf: must be finite"),
    key("inf-driving-rate", "driving.rate", ".inf", "driving.rate = inf: must be finite"),
    key("inf-stiffness-negative", "driving.stiffness", "-.inf", "driving.stiffness = -inf: must be finite"),
    key("inf-dt", "integrator.dt", ".inf", "integrator.dt = inf: must be finite"),
    key("nan-rate", "driving.rate", ".nan", "driving.rate = nan: must be a number"),
    key("nan-max-time", "run.max_time", ".nan", "run.max_time = nan: must be a number"),
    key("nan-exits", "run.exits", ".nan", "run.exits = nan: must be an integer"),
    key("nan-dt", "integrator.dt", ".nan", "integrator.dt = nan: must be a number"),
    key("nan-snapshot-time", "run.snapshot_times", "[1.0, .nan]", "must be a list of times >= 0"),
]
RUNS = [
    key("size-n-10-million", "droplets.n", "10000000", "droplets.n = 10000000: needs about"),
    key("size-n-1-billion", "droplets.n", "1000000000", "more than this machine can hold"),
    sim("size-snapshots", "a million droplets with 10000 snapshots",
        config_text({"droplets.n": "1000000", "run.transient_snapshots": "10000"}), "more than this machine"),
    key("dt-unstable-rk4", "integrator.dt", "1.0", "integrator.dt = 1 is above the rk4 stability limit"),
    sim("dt-unstable-inverse", "config with dt 0.8 and inverse walls (stable with linear ones)",
        config_text({"integrator.dt": "0.8", "hopper.wall_force": "inverse"}), "above the rk4 stability limit 0.6"),
    C("dt-unstable-validate", "validate with --set integrator.dt=5.0", "validate c.yaml --set integrator.dt=5.0 "
      "--set run.sample_dt=5.0",
      "integrator.dt = 5 is above the rk4 stability limit"),
    C("dt-unstable-pack", "pack with integrator.dt 2.0", "pack bad.yaml -o p.nc --quiet",
      "above the rk4 stability limit", {"bad.yaml": config_text({"integrator.dt": "2.0", "run.sample_dt": "2.0"})}),
    sim("channel-equals-exit", "config with channel_width = exit_width",
        config_text({"hopper.channel_width": "1.4"}), "must be > hopper.exit_width"),
    sim("channel-below-exit", "config with channel_width < exit_width",
        config_text({"hopper.channel_width": "2.0", "hopper.exit_width": "3.0"}), "must be > hopper.exit_width"),
    sim("channel-too-narrow", "a channel narrower than the largest droplet",
        config_text({"hopper.channel_width": "1.2", "hopper.exit_width": "0.8"}), "too narrow for the largest"),
    sim("never-stops", "config with every stop rule .inf", config_text({"run.exits": ".inf", "run.max_time": ".inf"}),
        "would never stop"),
    key("clogs-with-compliance", "run.clogs", "5", "clog counting applies to driving.mode fixed only"),
    sim("min-jump-above-max", "fastforward.min_jump > max_jump",
        config_text({"fastforward.min_jump": "100", "fastforward.max_jump": "10"}), "must be <= fastforward.max_jump"),
    key("sample-dt-below-dt", "run.sample_dt", "0.05", "run.sample_dt = 0.05: must be >= integrator.dt"),
]
# what tests/test_config_properties.py found running (a crash, a hang or a failed run before the bound)
FOUND = [
    key("steps-max-time", "run.max_time", "1e308", "run.max_time = 1e+308: inf steps of integrator.dt"),
    key("steps-snapshot-time", "run.snapshot_times", "[1.0, 1e308]", "run.snapshot_times = 1e+308: inf steps"),
    sim("steps-tiny-dt", "config with integrator.dt 1e-300", config_text({"integrator.dt": "1e-300"}),
        "packing.max_time = 300.0: 3e+302 steps of integrator.dt = 1e-300, more than 1e+15", lines=3),
    key("seed-above-int64", "run.seed", str(2**64), "stored as a 64-bit integer"),
    key("stiffness-s-a0", "driving.stiffness", "1000", "driving.stiffness = 1000.0: s a0 = 3.17e+03"),
    key("packing-g-runaway", "packing.g", "20", "packing.g = 20.0: a free droplet moves g dt = 2 per step"),
    sim("fixed-g-runaway", "config with fixed driving.g 10", config_text({"driving.mode": "fixed", "driving.g": "10"}),
        "driving.g = 10.0: a free droplet moves g dt = 1 per step"),
    key("skin-tiny", "integrator.skin", "1e-9", "integrator.skin = 1e-09: out of range: allowed in [1e-3, 5]"),
    key("max-iter-1", "integrator.max_iter", "1", "integrator.max_iter = 1: out of range: allowed in [100, 1e6]"),
    key("max-iter-huge", "integrator.max_iter", "1" + "0" * 300, "out of range: allowed in [100, 1e6]"),
    key("tol-tiny", "integrator.tol", "1e-20", "integrator.tol = 1e-20: out of range: allowed in [1e-14, 1e-2]"),
    key("radius-huge", "droplets.radius_mean", "1e200", "out of range: allowed in [1e-3, 1e3]"),
    key("channel-huge", "hopper.channel_width", "1e308", "out of range: allowed in (0, 1e6]"),
    key("snapshots-many", "run.transient_snapshots", "1000000000", "out of range: allowed in [0, 1e5]"),
    key("rate-above-1", "driving.rate", "100", "driving.rate = 100.0: out of range: allowed > 0 and <= 1"),
]
OVERRIDES = [
    C("set-no-equals", "--set without =", "simulate c.yaml -o out.nc --set driving.rate --quiet",
      "override 'driving.rate' must look like section.key=value"),
    C("set-unknown-section", "--set unknown.key=1", "simulate c.yaml -o out.nc --set unknown.key=1 --quiet",
      "unknown: unknown section"),
    C("set-unknown-key", "--set driving.speed=1", "simulate c.yaml -o out.nc --set driving.speed=1 --quiet",
      "driving.speed: unknown key"),
    C("set-not-a-number", "--set driving.rate=abc", "simulate c.yaml -o out.nc --set driving.rate=abc --quiet",
      "driving.rate = 'abc': must be a number"),
    C("set-no-section", "--set rate=1", "simulate c.yaml -o out.nc --set rate=1 --quiet",
      "override 'rate' must be section.key=value"),
    C("set-invalid-yaml", "--set driving.rate=[1", "simulate c.yaml -o out.nc --set driving.rate=[1 --quiet",
      "not valid YAML"),
    C("set-inf", "--set droplets.radius_mean=.inf", "validate c.yaml --set droplets.radius_mean=.inf",
      "must be finite"),
    C("validate-nan", "validate a config with run.max_time .nan", "validate bad.yaml",
      "run.max_time = nan: must be a number", {"bad.yaml": config_text({"run.max_time": ".nan"})}),
    C("pack-never-settles-inf", "pack with packing.max_time .inf", "pack c.yaml -o p.nc --set packing.max_time=.inf",
      "packing.max_time = inf: must be finite"),
]
FIGURES = [
    C("figure-unknown", "figure: an unknown name", "figure nosuch run.nc -o f.pdf", "invalid choice: 'nosuch'"),
    C("figure-packing", "figure: a packing as summary", "figure simpdf packing.nc -o f.pdf",
      "packing.nc is a packing file, not a summary file"),
    C("figure-yaml", "figure: a YAML file as summary", "figure simpdf c.yaml -o f.pdf",
      "c.yaml is not a NetCDF file"),
    C("figure-missing", "figure: a missing summary", "figure simpdf none.nc -o f.pdf", "none.nc does not exist"),
    C("figure-study-yaml", "figure of a study: a YAML file", "figure stability c.yaml -o f.pdf",
      "c.yaml is not a NetCDF file (expected the study's output)"),
    C("figure-study-run", "figure of a study: a run file", "figure stability run.nc -o f.pdf",
      "figure stability cannot be drawn from run.nc"),
    C("figure-o-proc", "figure -o in /proc", "figure stability run.nc -o /proc/f.pdf", "cannot write in /proc"),
]
SUMMARIES = [
    C("summarize-unknown", "summarize: an unknown summary", "summarize nosuch run.nc -o s.nc",
      "invalid choice: 'nosuch'"),
    C("summarize-packing-as-run", "summarize runs: a packing", "summarize simpdf packing.nc -o s.nc",
      "packing.nc is a packing file, not a run file"),
    C("summarize-run-as-packing", "summarize chamber: a run", "summarize chamber run.nc -o s.nc",
      "run.nc is a run file, not a packing file"),
    C("summarize-yaml", "summarize: a YAML file", "summarize gravity c.yaml -o s.nc", "c.yaml is not a NetCDF file"),
    C("summarize-missing", "summarize: a missing run", "summarize gravity run.nc none.nc -o s.nc",
      "none.nc does not exist"),
    C("summarize-experiments-missing", "summarize experiments: a missing file",
      "summarize experiments none.csv -o s.nc", "none.csv does not exist or is not a file"),
    C("summarize-alpha-no-rate", "summarize alpha without --rate", "summarize alpha run.nc -o s.nc",
      "alpha needs --rate and --stiffness"),
    C("summarize-alpha-no-stiffness", "summarize alpha without --stiffness",
      "summarize alpha run.nc -o s.nc --rate 1e-3", "hopperflow: alpha needs --stiffness\n"),
    C("summarize-chamber-two", "summarize chamber with two inputs", "summarize chamber packing.nc packing.nc -o s.nc",
      "chamber takes exactly one input file"),
    C("summarize-o-directory", "summarize -o an existing directory", "summarize gravity run.nc -o outdir",
      "output outdir is a directory", {"outdir": DIR}),
    C("summarize-no-inputs", "summarize without inputs", "summarize gravity -o s.nc",
      "the following arguments are required: inputs"),
    C("summarize-rate-word", "summarize alpha --rate abc", "summarize alpha run.nc -o s.nc --rate abc",
      "argument --rate: invalid float value: 'abc'"),
]
COSTS = [
    C("cost-missing", "estimate-cost: a missing config", "estimate-cost none.yaml",
      "workflow config none.yaml does not exist"),
    C("cost-engine-config", "estimate-cost: an engine config", "estimate-cost c.yaml",
      "c.yaml has no engine: section"),
    C("cost-list", "estimate-cost: a list", "estimate-cost l.yaml", "has no engine: section",
      {"l.yaml": "- engine\n"}),
    C("cost-invalid-yaml", "estimate-cost: invalid YAML", "estimate-cost wf.yaml", "not valid YAML",
      {"wf.yaml": "engine: {droplets: \n"}),
    C("cost-no-runs", "estimate-cost with empty benchmark and run folders",
      "estimate-cost wf.yaml --benchmarks bench --runs runs", "no finished runs",
      {"wf.yaml": WORKFLOW, "bench": DIR, "runs": DIR}),
    C("cost-no-folders", "estimate-cost with no benchmark or run folders", "estimate-cost wf.yaml",
      "no finished runs", {"wf.yaml": WORKFLOW}),
    C("cost-factor-word", "estimate-cost --viscous-factor abc", "estimate-cost wf.yaml --viscous-factor abc",
      "invalid float value: 'abc'", {"wf.yaml": WORKFLOW}),
]
STUDIES = [
    C("study-window-no-config", "study accuracy-window without --config", "study accuracy-window -o w.nc",
      "study accuracy-window needs --config, --scene, --seed, --packing"),
    C("study-window-no-seed", "study accuracy-window without --seed and --packing",
      "study accuracy-window -o w.nc --config wf.yaml --scene r0.01", "needs --seed, --packing",
      {"wf.yaml": WORKFLOW}),
    C("study-config-no-candidate", "study accuracy-config without --candidate",
      "study accuracy-config -o c.out --config wf.yaml --scene r0.01 --seed 1", "needs --candidate",
      {"wf.yaml": WORKFLOW}),
    C("study-table-no-results", "study accuracy-table without --results", "study accuracy-table -o t.nc",
      "needs --config, --results, --benchmarks"),
    C("study-config-missing", "study accuracy-config with a missing config",
      "study accuracy-config -o c.out --config none.yaml --scene r0.01 --seed 1 --candidate rk4",
      "workflow config none.yaml does not exist"),
    C("study-calibration-no-config", "study calibration without --config", "study calibration -o c.csv",
      "needs --config"),
    C("study-calibration-no-section", "study calibration with a config that has no calibration: section",
      "study calibration -o c.csv --config wf.yaml", "no calibration: section", {"wf.yaml": WORKFLOW}),
    C("study-calibration-critical-wc", "study calibration with a critical-law truth whose w_c lies inside its "
      "widths", "study calibration -o c.csv --config cal.yaml",
      "calibration.laws.cases[0] (critical): critical law: w_c = 1.5 must exceed every width",
      {"cal.yaml": "calibration:\n  mean: {}\n  rank: {}\n  laws:\n    seeds: 8\n    clogs: 20\n    exits: 3100\n"
                   "    levels: [0.95]\n    ensembles: 10\n    cases: [{law: critical, params: {ln_A: 1.0, "
                   "w_c: 1.5, gamma: 2.0}, widths: [1.2, 1.4, 1.6, 1.8]}]\n"}),
    C("study-stability-o-proc", "study stability -o in /proc", "study stability -o /proc/x",
      "cannot write in /proc"),
    C("study-window-o-proc", "study accuracy-window -o in /proc", "study accuracy-window -o /proc/x",
      "cannot write in /proc"),
    C("study-csv-proc", "study stability --csv in /proc", "study stability -o s.nc --csv /proc/x.csv",
      "cannot write in /proc"),
    C("study-unknown", "study: an unknown study", "study nosuch -o x.nc", "invalid choice: 'nosuch'"),
    C("study-seed-word", "study --seed abc", "study accuracy-window -o w.nc --seed abc", "invalid int value"),
]
TIMES = {"t.csv": "exit_time\n1.0\n2.5\n3.0\n4.5\n"}
FITS = [
    C("fit-packing", "fit a packing", "fit packing.nc", "packing.nc is a packing file, not a run file"),
    C("fit-missing", "fit a missing file", "fit none.csv", "fit input file none.csv does not exist"),
    C("fit-directory", "fit a directory", "fit outdir", "outdir is not a file", {"outdir": DIR}),
    C("fit-no-exit-time", "fit a CSV without exit_time", "fit d.csv", "missing column 'exit_time'",
      {"d.csv": CSV_NO_COLUMN}),
    C("fit-decreasing", "fit decreasing exit times", "fit d.csv", "exit times are not in increasing order",
      {"d.csv": "exit_time\n3.0\n2.0\n1.0\n"}),
    C("fit-nan", "fit NaN exit times", "fit d.csv", "exit time 2 is not a finite number",
      {"d.csv": "exit_time\n1.0\nnan\n3.0\n"}),
    C("fit-inf", "fit an infinite exit time", "fit d.csv", "is not a finite number", {"d.csv": "exit_time\n1\ninf\n"}),
    C("fit-binary", "fit a binary file named .csv", "fit d.csv", "not a text CSV file", {"d.csv": BINARY}),
    C("fit-not-csv", "fit a file that is not CSV or NetCDF", "fit d.txt", "unknown kind of file",
      {"d.txt": "exit_time\n1\n2\n"}),
    C("fit-yaml", "fit a YAML file", "fit c.yaml", "unknown kind of file"),
    C("fit-fake-nc", "fit a text file named .nc", "fit fake.nc", "fake.nc is not a NetCDF file",
      {"fake.nc": "exit_time\n1\n2\n"}),
    C("fit-empty", "fit an empty CSV", "fit d.csv", "d.csv: empty file", {"d.csv": ""}),
    C("fit-header-only", "fit a CSV with a header only", "fit d.csv", "header only", {"d.csv": "exit_time\n"}),
    C("fit-word", "fit a CSV with a word as time", "fit d.csv", "'abc' is not a number",
      {"d.csv": "exit_time\n1\nabc\n"}),
    C("fit-one-exit", "fit a single exit", "fit d.csv", "fewer than 2 exits", {"d.csv": "exit_time\n1.0\n"}),
    C("fit-bootstrap-negative", "fit --bootstrap -5", "fit t.csv --bootstrap -5",
      "bootstrap (--bootstrap) must be an integer >= 0", TIMES),
    C("fit-gof-negative", "fit --gof -1", "fit t.csv --gof -1", "gof (--gof) must be an integer >= 0", TIMES),
    C("fit-max-candidates-1", "fit --max-candidates 1", "fit t.csv --max-candidates 1",
      "max_candidates (--max-candidates) must be an integer >= 2", TIMES),
    C("fit-seed-negative", "fit --seed -1", "fit t.csv --seed -1", "seed (--seed) must be an integer >= 0", TIMES),
    C("fit-bootstrap-word", "fit --bootstrap abc", "fit t.csv --bootstrap abc", "invalid int value: 'abc'", TIMES),
    C("fit-tracks-no-sidecar", "fit trajectories without a sidecar", "fit d.csv", "need 'frame_rate' in the sidecar",
      {"d.csv": "frame,particle,x,y\n0,0,-1.0,0.0\n1,0,1.0,0.0\n"}),
    C("fit-sidecar-units", "fit with a sidecar in milliseconds", "fit t.csv",
      "time_units = 'ms': exit times must be in seconds", {**TIMES, "t.yaml": "time_units: ms\n"}),
    C("fit-sidecar-invalid", "fit with an invalid sidecar", "fit t.csv", "not valid YAML",
      {**TIMES, "t.yaml": "id: [\n"}),
]
EXPORTS = [
    C("export-packing", "export a packing", "export packing.nc -o e.csv",
      "packing.nc is a packing file, not a run file"),
    C("export-tracks-no-snapshots", "export --tracks of a run without snapshots", "export run.nc -o e.csv --tracks",
      "needs snapshots"),
    C("export-o-directory", "export -o an existing directory", "export run.nc -o outdir",
      "output outdir is a directory", {"outdir": DIR}),
    C("export-o-proc", "export -o in /proc", "export run.nc -o /proc/e.csv", "cannot write in /proc"),
    C("export-missing", "export a missing run", "export none.nc -o e.csv", "none.nc does not exist"),
    C("export-yaml", "export a YAML file", "export c.yaml -o e.csv", "c.yaml is not a NetCDF file"),
]
TABLES = [
    C("table-unknown", "table: an unknown study", "table nosuch run.nc -o t.md", "invalid choice: 'nosuch'"),
    C("table-missing", "table: a missing input", "table stability none.nc -o t.md", "none.nc does not exist"),
    C("table-yaml", "table: a YAML file as study output", "table stability c.yaml -o t.md",
      "stability study output c.yaml is not a NetCDF file"),
    C("table-run", "table: a run as study output", "table stability run.nc -o t.md",
      "run.nc is a simulation run file, not the stability study output"),
    C("table-config-missing", "table --config a missing file", "table stability run.nc -o t.md --config none.yaml",
      "stability study config file none.yaml does not exist"),
    C("table-o-directory", "table -o an existing directory", "table stability run.nc -o outdir",
      "output outdir is a directory", {"outdir": DIR}),
]
USAGE = [
    C("no-command", "no subcommand", "", "the following arguments are required: COMMAND"),
    C("unknown-command", "an unknown subcommand", "frobnicate c.yaml", "invalid choice: 'frobnicate'"),
    C("simulate-no-output", "simulate without -o", "simulate c.yaml", "the following arguments are required: -o"),
    C("simulate-no-config", "simulate without a config", "simulate -o out.nc", "required: config"),
    C("fit-no-file", "fit without a file", "fit", "the following arguments are required: file"),
    C("unknown-option", "an unknown option", "simulate c.yaml -o out.nc --frobnicate", "unrecognized arguments"),
    C("debug-bad-input", "--debug with a bad config", "--debug simulate bad.yaml -o out.nc",
      "driving.rate = nan: must be a number", {"bad.yaml": config_text({"driving.rate": ".nan"})}),
]
CASES = (OUTPUTS + PACKINGS + CONFIG_FILES + TYPES + RANGES + INFINITE + RUNS + FOUND + OVERRIDES + FIGURES + SUMMARIES
         + COSTS + STUDIES + FITS + EXPORTS + TABLES + USAGE)

# not refusals, but nothing to fit: exit 0 and a report that says so
ACCEPTED = [
    C("fit-one-interval", "fit two exits (one interval)", "fit d.csv --bootstrap 5 --gof 5", '"class": "unfit"',
      {"d.csv": "exit_time\n1.0\n2.0\n"}, code=0),
    C("fit-equal-intervals", "fit equal intervals", "fit d.csv --bootstrap 5 --gof 5", '"class": "unfit"',
      {"d.csv": "exit_time\n" + "".join(f"{k}.0\n" for k in range(60))}, code=0),
    C("fit-simultaneous-exits", "fit exits all at one time", "fit d.csv", '"class": "unfit"',
      {"d.csv": "exit_time\n" + "5.0\n" * 30}, code=0),
    C("fit-three-intervals", "fit three intervals", "fit d.csv", '"class": "unfit"',
      {"d.csv": "exit_time\n1.0\n2.0\n4.0\n7.0\n"}, code=0),
]


def main(argv=None) -> int:
    import argparse
    import tempfile

    ap = argparse.ArgumentParser(description="Run every bad-input case in-process; write the Markdown table.")
    ap.add_argument("--markdown", help="write the table here")
    args = ap.parse_args(argv)
    from bad_input_runner import markdown, run_all

    os.environ["HOPPERFLOW_NO_PROGRESS"] = "1"
    with tempfile.TemporaryDirectory() as tmp:
        results = run_all(CASES + ACCEPTED, Path(tmp))
    timed = [(o.seconds, c.id) for c, o, _ in results if o]
    s, slowest = max(timed)
    wrong = [c.id for c, o, bad in results if o and bad and not c.known_bug]
    known = [c.id for c, o, bad in results if o and bad and c.known_bug]
    print(f"{len(CASES)} refusals and {len(ACCEPTED)} accepted cases; slowest {slowest} in {s:.3f} s; "
          f"{len(wrong)} not as expected{': ' + ', '.join(wrong) if wrong else ''}; "
          f"{len(known)} known bugs{': ' + ', '.join(known) if known else ''}")
    if args.markdown:
        command = shlex.join(["python", "tests/bad_inputs.py", *(argv if argv is not None else sys.argv[1:])])
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text(markdown(results, command))
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
