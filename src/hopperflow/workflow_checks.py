"""Checks of a workflow config that need the engine's rules, made before any job (workflow/rules/common.smk).

Kept apart from sweeps and workflow_config, which the figures' registry imports: the stability limit is the
engine's (hopperflow.stability), and figures never load the engine.
"""

from __future__ import annotations

from .errors import ConfigError
from .params import load_params
from .stability import check_dt
from .sweeps import all_points, engine_config


def check_time_steps(cfg: dict) -> None:
    """Every simulation point's time step against the stability limit of its smallest droplet, with the one
    line pack and simulate would give (sweeps.validate_points has checked the keys)."""
    for p in all_points(cfg):
        try:
            check_dt(load_params(engine_config(cfg, p)), ())
        except ConfigError as exc:
            raise ConfigError(f"simulation point {p.name}: {exc}") from None
