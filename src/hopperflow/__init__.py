"""hopperflow: soft droplets flowing, clogging and avalanching through a 2D hopper.

The Durian bubble model in a hopper, driven by a fixed force g or through a
compliant chamber g(t) = ln(1 + s A_excess(t)).  See MODEL.md in the study's
shared folder and README.md.
"""

__version__ = "0.2.0"
