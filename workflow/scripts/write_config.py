# Write one job's engine config (a nested dict from hopperflow.sweeps) as YAML.
from pathlib import Path

import yaml

Path(snakemake.output[0]).write_text(yaml.safe_dump(snakemake.params.cfg, sort_keys=True))  # noqa: F821
