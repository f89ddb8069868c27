"""hopperflow: soft droplets flowing, clogging and avalanching through a 2D hopper.

The Durian bubble model in a hopper, driven by a fixed force g or through a
compliant chamber g(t) = ln(1 + s A_excess(t)), after Hong, Desmond, Chen &
Weeks, "Clogging and avalanches in quasi-2D emulsion hopper flow".  The model
as implemented: docs/model.md.
"""

from pathlib import Path

from .kernel_cache import use_source_keyed_cache

__version__ = "0.2.0"

# before any kernel module is imported (kernel_cache.py: why)
use_source_keyed_cache(Path(__file__).parent)
