"""Exit-interval statistics: intervals, tail fits, model comparison, classification, clogging.

``fit_intervals(x)`` does everything for one sample; ``fit_report`` turns
it into the versioned JSON of ``hopperflow fit`` (schema: fit.schema.json).
The pieces are in ``intervals`` (Delta t, PDFs, windowed counts), ``tails``
(power law, exponential, truncated power law, likelihood ratios,
classification), ``xmin`` (the x_min scan), ``resampling`` (bootstrap,
goodness of fit), ``report``; every published observable of a run, and over
runs, is in ``observables`` (with ``ensemble``, the estimator over runs).
"""

from .intervals import ccdf, cumulative_exits, intervals, log_binned_pdf, windowed_counts
from .report import SCHEMA_VERSION, fit_report, fit_schema, progress_bars
from .tails import (
    CLASS_RULE,
    bootstrap_alpha,
    check_fit_options,
    classify,
    fit_exponential,
    fit_intervals,
    fit_power_law,
    fit_truncated_power_law,
    gof_pvalue,
    likelihood_ratio,
    power_law_alpha,
    power_law_sample,
    truncated_power_law_sample,
)

__all__ = [
    "CLASS_RULE", "SCHEMA_VERSION", "bootstrap_alpha", "ccdf", "check_fit_options", "classify",
    "cumulative_exits", "fit_exponential", "fit_intervals", "fit_power_law", "fit_report", "fit_schema",
    "fit_truncated_power_law", "gof_pvalue", "intervals", "likelihood_ratio", "log_binned_pdf",
    "power_law_alpha", "power_law_sample", "progress_bars", "truncated_power_law_sample", "windowed_counts",
]
