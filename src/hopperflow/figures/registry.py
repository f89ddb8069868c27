"""Every figure of the study, what it reads and how that is made: the one list the workflow, the CLI and the tests read.

A figure (module ``hopperflow.figures.<name>``, ``draw(dataset) -> Figure``)
reads one NetCDF: either a summary, which ``summaries.summarize_<summary>``
makes from simulation runs, a packing or experiment data (the workflow's
``summary`` rule, ``hopperflow summarize``), or the output of a numerical
study, which the study's own rules make (workflow/rules/studies.smk).

Adding a figure: write its module and add one ``Figure`` entry to FIGURES.
The workflow then has a rule ``fig_<name>`` (in ``all`` unless it reads a
study, then in ``study_<study>``), ``hopperflow figure`` accepts the name,
and the tests check both.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .. import sweeps


@dataclass(frozen=True)
class Option:
    """A keyword of one summarize_<summary> function: given as --<name> on the command line, taken from the config."""

    name: str
    type: type
    help: str
    from_config: Callable[[dict], Any]
    default: Any = None  # None: no default, the command refuses to run without it

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass(frozen=True)
class Summary:
    """A summary NetCDF (results/<config>/summaries/<name>.nc) and how it is made."""

    name: str
    inputs: Callable[[dict, str], list[str]]  # (workflow config, results dir) -> the files it reduces
    one_input: bool = False  # summarize_<name> takes a single file, not a list
    options: tuple[Option, ...] = ()
    input_kind: str | None = "run"  # what its inputs are (preflight.TITLES); None: any experiment data
    module: str = "hopperflow.summaries"  # where summarize_<name> is

    @property
    def path(self) -> str:
        return f"summaries/{self.name}.nc"

    def command_options(self, cfg: dict) -> str:
        """The options of ``hopperflow summarize`` for this summary under a workflow config."""
        return " ".join(f"--{o.name} {o.from_config(cfg)}" for o in self.options)

    def summarize(self, inputs: list[str], **options):
        if self.one_input and len(inputs) != 1:
            raise ValueError(f"{self.name} takes exactly one input file")
        fn = getattr(importlib.import_module(self.module), f"summarize_{self.name}")
        return fn(inputs[0] if self.one_input else inputs, **options)


@dataclass(frozen=True)
class Study:
    """A numerical study's output (results/<config>/studies/<name>.nc), made by the study's own workflow rules."""

    name: str
    section: str | None = None  # the config section that defines the study; None: always defined
    config_file: str | None = None  # the config the study ran with, written beside its results

    @property
    def path(self) -> str:
        return f"studies/{self.name}.nc"

    def configured(self, cfg: dict) -> bool:
        return self.section is None or bool(cfg.get(self.section))


@dataclass(frozen=True)
class Figure:
    name: str
    reads: Summary | Study
    # reST for the Snakemake report; {placeholders} are filled from caption_context (the config, mostly)
    caption: str = field(repr=False)

    @property
    def group(self) -> str:
        """The target that draws it: "all", or the study's target study_<name>."""
        return f"study_{self.reads.name}" if isinstance(self.reads, Study) else "all"

    @property
    def report_categories(self) -> tuple[str, str]:
        """Report categories of its PDF and PNG."""
        return ("Studies", "Studies") if isinstance(self.reads, Study) else ("Figures", "Figures (PNG)")

    def render_caption(self, cfg: dict) -> str:
        return self.caption.format_map(caption_context(cfg))


def caption_context(cfg: dict) -> dict:
    """What captions may name: the workflow config, its engine section in full (defaults filled in),
    and where the experimental figures' data come from."""
    from ..params import load_params

    data_dir = cfg["experiments"]["data_dir"]
    data = (f"user data in {data_dir}" if data_dir
            else "the compliance runs of the gravity and alpha scenes, with those scenes' engine settings "
                 "(each run one experiment; labelled simulation)")
    return {**cfg, "engine": load_params(cfg["engine"]).as_dict(), "experiment_data": data,
            "chamber_engine": load_params(sweeps.scene_engine(cfg, "chamber")).as_dict()}  # with its own override


# ---- summaries --------------------------------------------------------------------------
def _scene_runs(scene: str):
    def inputs(cfg: dict, results: str) -> list[str]:
        return [sweeps.run_file(results, p) for p in sweeps.scene_points(cfg, scene)]
    return inputs


def _chamber_packing(cfg: dict, results: str) -> list[str]:
    """The packing the runs at the chamber scene's exit width start from (first seed)."""
    return [sweeps.packing_file(results, sweeps.chamber_packing(cfg))]


BOOTSTRAP = Option("bootstrap", int, "resamples for alpha's spread over the x_min choice",
                   lambda cfg: cfg["experiments"]["bootstrap"], default=50)
ALPHA_OPTIONS = (Option("rate", float, "the fixed r of panel (b)", lambda cfg: cfg["scenes"]["alpha"]["rate"]),
                 Option("stiffness", float, "the fixed s of panel (a)",
                        lambda cfg: cfg["scenes"]["alpha"]["stiffness"]),
                 BOOTSTRAP)

SUMMARIES = {s.name: s for s in (
    Summary("chamber", _chamber_packing, one_input=True, input_kind="packing"),
    Summary("simpic", _scene_runs("simpic")),
    Summary("intervala", _scene_runs("intervala"), one_input=True),
    Summary("gravtime", _scene_runs("gravtime")),
    Summary("simpdf", _scene_runs("simpdf"), options=(BOOTSTRAP,)),
    Summary("gravity", _scene_runs("gravity")),
    Summary("alpha", _scene_runs("alpha"), options=ALPHA_OPTIONS),
    # the experimental-analysis figures: user data if configured, else every compliance run of the sweeps
    Summary("experiments", sweeps.experiment_inputs, options=(BOOTSTRAP,), input_kind=None,
            module="hopperflow.experiment_summary"),
)}

STUDIES = {s.name: s for s in (
    Study("stability"),
    Study("accuracy", section="accuracy", config_file="studies/accuracy/config.yaml"),
    Study("scenes", section="scenes_study", config_file="studies/scenes/config.yaml"),
)}


# ---- figures ------------------------------------------------------------------------------
FIGURES = {f.name: f for f in (
    Figure("chamber", SUMMARIES["chamber"], """\
The simulated hopper, drawn from the configuration: funnel walls at
{chamber_engine[hopper][angle_deg]:g}° to the flow axis, exit width
w/d = {scenes[chamber][exit_width]}, channel width
W/d = {chamber_engine[hopper][channel_width]:g}, with the settled packing
(exit closed) that the runs at this width start from. Counterpart of the paper's
sample-chamber schematic (Methods)."""),
    Figure("simpic", SUMMARIES["simpic"], """\
Droplets at the end of the initial transient (the first seed's run), coloured
by the time (times r) after which each exits: w/d = {scenes[simpic][exit_width]},
r = {scenes[simpic][rate]},
s = {scenes[simpic][stiffness]}. The power-law exponent
α of the run's exit-interval distribution is in the panel title. Counterpart of the
paper's Fig. simpic (α ≈ 1.7 there)."""),
    Figure("intervala", SUMMARIES["intervala"], """\
The definition of Δt: two snapshots of one run, each just before one of two
successive exits, the exiting droplet in red
(r = {scenes[intervala][rate]},
s = {scenes[intervala][stiffness]}). Counterpart of the
paper's Δt schematic."""),
    Figure("gravtime", SUMMARIES["gravtime"], """\
The driving g against normalised time r t for r = {scenes[gravtime][rates]}
at s = {scenes[gravtime][stiffness]}, w/d =
{scenes[gravtime][exit_width]} (first seed; the legend gives the largest g of
every seed's run, mean ± standard deviation). Rising
stretches are clogs. Counterpart of the paper's Fig. gravtime."""),
    Figure("simpdf", SUMMARIES["simpdf"], """\
P(Δt) with Δt normalised by r, for r = {scenes[simpdf][rates]}
at s = {scenes[simpdf][stiffness]} (seeds pooled), with the
maximum-likelihood power-law tail fit (x_min by KS distance; with several seeds
its 95% bootstrap interval over runs in the legend) and an exponential
fit. Counterpart of the paper's Fig. simpdf (exponential / intermediate /
power law, α = 6.5 and 2.1 there)."""),
    Figure("gravity", SUMMARIES["gravity"], """\
(a) Symbols: time-averaged g against the imposed flux r (s =
{scenes[gravity][stiffness]}) with bars from the 10th to the
90th percentile of g; lines: the mean flux of fixed-g runs (flowing time only), drawn
between the measured g only (claim 4a of the ledger extends the lowest segment below them).
(b) Clogging probability per droplet from the fixed-g runs, P_clog = clogs /
droplets passed over every seed (the droplets after a run's last clog
counted: censored data), with its exact 95% Poisson interval (open
triangles: the 95% upper bound where no clog was seen). Exit widths
{scenes[gravity][exit_widths]}. Counterpart of the paper's Fig. gravity."""),
    Figure("alpha", SUMMARIES["alpha"], """\
Power-law exponent α of P(Δt): (a) against r at s =
{scenes[alpha][stiffness]}, (b) against s at r =
{scenes[alpha][rate]}, for exit widths
{scenes[alpha][exit_widths]}. Error bars: the larger of
the fit's standard error and the spread over seeds. Counterpart of the paper's
Fig. alpha."""),
    Figure("ava", SUMMARIES["experiments"], """\
Cumulative exits against time (top) and histograms of exits per window,
the window holding 10 exits on average, with their skewness (bottom), for
three experiments: the one with most exits in each flow class (smooth =
exponential, intermediate, avalanche = power law). Data: {experiment_data}.
Counterpart of the paper's experimental Fig. ava."""),
    Figure("intervalhist", SUMMARIES["experiments"], """\
P(Δt), Δt in units of its mean, for the smooth, intermediate and avalanche
examples of fig_ava, with the power-law tail (x_min by KS distance) and the
exponential fitted to the same tail. Counterpart of the paper's Fig.
intervalhist."""),
    Figure("phase", SUMMARIES["experiments"], """\
The flow class of every experiment (rule in hopperflow.analysis.classify;
thresholds stored in the summary) against its flux and the area fraction φ
near the exit. For simulations φ is the droplets' disk area within 2 d
behind the exit over that region's area, averaged over the steady state; the
soft disks overlap, so φ can exceed 1 (docs/limitations.md). The legend
counts the experiments of each class; experiments at the same point are
drawn over each other. Data: {experiment_data}. Counterpart of the paper's
Fig. phase."""),
    Figure("intervalfitting", SUMMARIES["experiments"], """\
The power-law exponent α of every experiment against its flux; error bars
are the bootstrap spread of α with x_min re-chosen on each resample
({experiments[bootstrap]} resamples). The dashed
line is α = 3. Counterpart of the paper's Fig. intervalfitting. Data: {experiment_data}."""),
    Figure("stability", STUDIES["stability"], """\
Largest stable and accurate time step against the smallest droplet radius.
Symbols: measured (hopperflow.studies.stability): a lone droplet pushed onto a
wall must settle within 1e-6 R of its exact rest position; a jammed packing
compacting under g = 0.01 must stay within 1e-2 of a dt = 0.005 run.
Lines: the analytic bound, stability interval / relaxation rate with
rate F0/(b_plate R^3) (linear wall law) or F0/(b_plate R^4) (inverse)."""),
    Figure("accuracy", STUDIES["accuracy"], """\
Speed versus accuracy. Top: deterministic errors of every candidate (method x dt x viscous x tol) after a short
window from one flowing state, against the cost per simulated time unit. Bottom: statistical errors of full runs
(mean g, alpha, flux, P_clog) relative to the reference, against the CPU time of a run; grey bars are twice the
combined standard error over seeds, filled symbols are within it. Lines join the Pareto front."""),
    Figure("scenes", STUDIES["scenes"], """\
Per-scene fidelity: for each scene, every cheaper model's CPU (over the scene's
probe runs) relative to the full model's, against its worst difference from the
full model over the scene's observables and probes, in units of each
observable's margin (the far end of the 90% interval). Filled: every interval
inside its margin (the model passes); the chosen model, the cheapest that
passes, is ringed."""),
)}


def configured_figures(cfg: dict) -> list[Figure]:
    """The figures a workflow config can draw: all but those of studies it does not configure."""
    return [f for f in FIGURES.values() if not isinstance(f.reads, Study) or f.reads.configured(cfg)]


def configured_studies(cfg: dict) -> list[Study]:
    return [s for s in STUDIES.values() if s.configured(cfg)]


def figures_of(group: str) -> list[str]:
    """Names of the figures a target draws ("all" or "study_<study>")."""
    return [f.name for f in FIGURES.values() if f.group == group]


def summary_options() -> list[Option]:
    """Every option of ``hopperflow summarize``, once each (summaries sharing an option share its Option)."""
    out: dict[str, Option] = {}
    for s in SUMMARIES.values():
        for o in s.options:
            out.setdefault(o.name, o)
    return list(out.values())
