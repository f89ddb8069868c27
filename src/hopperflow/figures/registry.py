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
    # the scenes whose runs (or packing) it reads, any one of which configures it; () for the experiments'
    # summary, configured by user data or by the scenes its default data come from (sweeps.experiment_points)
    scenes: tuple[str, ...] = ()
    # what it needs of its scenes' sweeps, checked before any job (sweeps.check_sweeps); None: nothing
    reads: sweeps.Reads | None = None

    def configured(self, cfg: dict) -> bool:
        """Whether this config makes the summary: one of its scenes is there (or its user data)."""
        if not self.scenes:
            return bool((cfg.get("experiments") or {}).get("data_dir")) or bool(sweeps.experiment_points(cfg))
        return any(s in sweeps.scenes(cfg) for s in self.scenes)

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

    def configured(self, cfg: dict) -> bool:
        """Whether this config draws it: its study configured, or the scene(s) its summary reads present."""
        return self.reads.configured(cfg)

    def render_caption(self, cfg: dict) -> str:
        return self.caption.format_map(caption_context(cfg))


def caption_context(cfg: dict) -> dict:
    """What captions may name: the workflow config, its engine section in full (defaults filled in), the values
    each scene's points take on each axis (``axes[scene][axis]``, and per sweep ``sweep_axes[scene][sweep][axis]``:
    one number, or the sorted list), and where the experimental figures' data come from."""
    from ..params import load_params

    data_dir = cfg["experiments"]["data_dir"]
    data = (f"user data in {data_dir}" if data_dir
            else "the compliance runs of the gravity and alpha scenes, with those scenes' engine settings "
                 "(each run one experiment; labelled simulation)")
    run = sweeps.run_scenes(cfg)
    axes = {sc: {a: sweeps.scene_axis(cfg, sc, a) for a in sweeps.AXES} for sc in run}
    sweep_axes = {sc: {sw: {a: sweeps.scene_axis(cfg, sc, a, sw) for a in sweeps.AXES}
                       for sw in cfg["scenes"][sc]["sweeps"]} for sc in run}
    chamber = ({"chamber_engine": load_params(sweeps.scene_engine(cfg, "chamber")).as_dict()}  # its own override
               if "chamber" in sweeps.scenes(cfg) else {})
    return {**cfg, "engine": load_params(cfg["engine"]).as_dict(), "experiment_data": data, "axes": axes,
            "sweep_axes": sweep_axes, **chamber}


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
ALPHA_OPTIONS = (Option("rate", float, "the fixed r of panel (b)",
                        lambda cfg: sweeps.scene_axis(cfg, "alpha", "rate", "stiffnesses")),
                 Option("stiffness", float, "the fixed s of panel (a)",
                        lambda cfg: sweeps.scene_axis(cfg, "alpha", "stiffness", "rates")),
                 BOOTSTRAP)

# the clogging laws' refits are dear: 200 resamples of whole runs, fixed before the runs
LAWS_BOOTSTRAP = Option("laws_bootstrap", int, "resamples of whole runs for the clogging laws' constants",
                        lambda cfg: 200, default=200)

_COMPLIANCE = frozenset({"compliance"})


def _alpha_panels(cfg: dict, scene: str) -> list[str]:
    """alpha's two panels: its rate sweep at one stiffness, its stiffness sweep at one rate."""
    missing = [sw for sw in ("rates", "stiffnesses") if sw not in cfg["scenes"][scene]["sweeps"]]
    if missing:
        return [f"scenes.{scene}.sweeps: its two panels read the sweeps rates and stiffnesses (missing "
                f"{', '.join(missing)})"]
    return [f"scenes.{scene}.sweeps.{sweep}.{axis}: one value (the panel's fixed {axis})"
            for sweep, axis in (("rates", "stiffness"), ("stiffnesses", "rate"))
            if isinstance(sweeps.scene_axis(cfg, scene, axis, sweep), list)]


SUMMARIES = {s.name: s for s in (
    Summary("chamber", _chamber_packing, one_input=True, input_kind="packing", scenes=("chamber",)),
    Summary("simpic", _scene_runs("simpic"), scenes=("simpic",), reads=sweeps.Reads(_COMPLIANCE, one_point=True)),
    Summary("intervala", _scene_runs("intervala"), one_input=True, scenes=("intervala",),
            reads=sweeps.Reads(_COMPLIANCE, one_point=True, one_run=True)),
    Summary("gravtime", _scene_runs("gravtime"), scenes=("gravtime",), reads=sweeps.Reads(_COMPLIANCE)),
    Summary("simpdf", _scene_runs("simpdf"), options=(BOOTSTRAP,), scenes=("simpdf",),
            reads=sweeps.Reads(_COMPLIANCE)),
    Summary("gravity", _scene_runs("gravity"), scenes=("gravity",),
            reads=sweeps.Reads(frozenset({"compliance", "fixed"}))),
    Summary("alpha", _scene_runs("alpha"), options=ALPHA_OPTIONS, scenes=("alpha",),
            reads=sweeps.Reads(_COMPLIANCE, extra=_alpha_panels)),
    # beyond the paper: clogging against exit width and g (hopperflow.summaries_clogging)
    Summary("clogging", _scene_runs("clogging"), options=(LAWS_BOOTSTRAP,), module="hopperflow.summaries_clogging",
            scenes=("clogging",), reads=sweeps.Reads(frozenset({"fixed"}))),
    # the experimental-analysis figures: user data if configured, else every compliance run of the sweeps
    Summary("experiments", sweeps.experiment_inputs, options=(BOOTSTRAP,), input_kind=None,
            module="hopperflow.experiment_summary"),
)}


def scene_reads() -> dict:
    """Each scene's sweeps contract (sweeps.Reads) from the summary that reads it: what sweeps.check_sweeps and
    validate_points check before any job."""
    return {scene: s.reads for s in SUMMARIES.values() if s.reads is not None for scene in s.scenes}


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
by the time (times r) after which each exits: w/d = {axes[simpic][exit_width]},
r = {axes[simpic][rate]},
s = {axes[simpic][stiffness]}. The power-law exponent
α of the run's exit-interval distribution is in the panel title. Counterpart of the
paper's Fig. simpic (α ≈ 1.7 there)."""),
    Figure("intervala", SUMMARIES["intervala"], """\
The definition of Δt: two snapshots of one run, each just before one of two
successive exits, the exiting droplet in red
(r = {axes[intervala][rate]},
s = {axes[intervala][stiffness]}). Counterpart of the
paper's Δt schematic."""),
    Figure("gravtime", SUMMARIES["gravtime"], """\
The driving g against normalised time r t for r = {axes[gravtime][rate]}
at s = {axes[gravtime][stiffness]}, w/d =
{axes[gravtime][exit_width]} (first seed; the legend gives the largest g of
every seed's run, mean ± standard deviation). Rising
stretches are clogs. Counterpart of the paper's Fig. gravtime."""),
    Figure("simpdf", SUMMARIES["simpdf"], """\
P(Δt) with Δt normalised by r, for r = {axes[simpdf][rate]}
at s = {axes[simpdf][stiffness]} (seeds pooled), with the
maximum-likelihood power-law tail fit (x_min by KS distance; with several seeds
its 95% bootstrap interval over runs in the legend) and an exponential
fit. Counterpart of the paper's Fig. simpdf (exponential / intermediate /
power law, α = 6.5 and 2.1 there)."""),
    Figure("gravity", SUMMARIES["gravity"], """\
(a) Symbols: time-averaged g against the imposed flux r (s =
{axes[gravity][stiffness]}) with bars from the 10th to the
90th percentile of g; lines: the mean flux of fixed-g runs (flowing time only), drawn
between the measured g only (claim 4a of the ledger extends the lowest segment below them).
(b) Clogging probability per droplet from the fixed-g runs, P_clog = clogs /
droplets passed over every seed (the droplets after a run's last clog
counted: censored data), with its exact 95% Poisson interval (open
triangles: the 95% upper bound where no clog was seen). Exit widths
{axes[gravity][exit_width]}. Counterpart of the paper's Fig. gravity."""),
    Figure("alpha", SUMMARIES["alpha"], """\
Power-law exponent α of P(Δt): (a) against r at s =
{sweep_axes[alpha][rates][stiffness]}, (b) against s at r =
{sweep_axes[alpha][stiffnesses][rate]}, for exit widths
{axes[alpha][exit_width]}. Error bars: the larger of
the fit's standard error and the spread over seeds. Counterpart of the paper's
Fig. alpha."""),
    Figure("clogsurvival", SUMMARIES["clogging"], """\
Beyond the paper. Kaplan–Meier survival P(S ≥ s) of the avalanche sizes
(droplets between clogs, the stretch after a run's last clog censored), every
run of a point pooled, one panel per fixed g = {axes[clogging][g]}; the legend
gives each tail's form by likelihood ratio (exponential unless a power law or
a stretched exponential fits better at p < 0.05). A straight line on these
axes is the exponential tail of Zuriguel et al. (PRE 71, 051303, 2005) and
Janda et al. (EPL 84, 44002, 2008)."""),
    Figure("clogmean", SUMMARIES["clogging"], """\
Beyond the paper. Mean avalanche size ⟨s⟩ (droplets passed over clogs,
every run summed) against exit width w/d = {axes[clogging][exit_width]} at
each g, with its 95% interval over runs; lines: the Thomas–Durian law ln ⟨s⟩ =
ln s1 + C((w/d)^a − 1) (PRL 114, 178001, 2015; a free and a = 2) and a
critical outlet ⟨s⟩ = A/(w_c − w)^γ (Zuriguel et al. 2005), each fitted by
likelihood on the clogs themselves and compared by AIC in the summary."""),
    Figure("clogcollapse", SUMMARIES["clogging"], """\
Beyond the paper. (a) ⟨s⟩ against w/d over w*, the width where each g's
Thomas–Durian fit (a = 2) reaches ⟨s⟩ = 100: curves that fall on one another
say the force enters only through w*. (b) w* against the deformation δ = g R²/F0,
the fraction by which one droplet pressed on a wall by its own driving force is
deformed, the softness variable of Hong et al. (PRE 96, 062605, 2017), with
its 95% bootstrap interval over runs (w* of each resample's own fit)."""),
    Figure("clogarch", SUMMARIES["clogging"], """\
Beyond the paper. Droplets in the arch that blocks the exit at each clog,
the mean over each run's clogs averaged over runs, with its 95% interval,
against w/d at each g. The mean arch grows with the exit in To, Lai & Pak's
2D hopper of disks (PRL 86, 71, 2001)."""),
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
    """The figures a workflow config can draw: those whose scene (or study) it configures."""
    return [f for f in FIGURES.values() if f.configured(cfg)]


def scenes_without_figure(cfg: dict) -> list[str]:
    """The config's run scenes that no summary reads (a user's own): their runs are targets by themselves."""
    read = {sc for s in SUMMARIES.values() for sc in s.scenes}
    return [sc for sc in sweeps.run_scenes(cfg) if sc not in read]


def configured_studies(cfg: dict) -> list[Study]:
    return [s for s in STUDIES.values() if s.configured(cfg)]


def figures_of(group: str, cfg: dict | None = None) -> list[str]:
    """Names of the figures a target draws ("all" or "study_<study>"), under ``cfg`` those it configures."""
    return [f.name for f in FIGURES.values() if f.group == group and (cfg is None or f.configured(cfg))]


def summary_options() -> list[Option]:
    """Every option of ``hopperflow summarize``, once each (summaries sharing an option share its Option)."""
    out: dict[str, Option] = {}
    for s in SUMMARIES.values():
        for o in s.options:
            out.setdefault(o.name, o)
    return list(out.values())
