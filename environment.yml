# conda env create -f environment.yml && conda activate hopperflow && pip install -e . --no-deps
# The same dependencies as pyproject.toml (runtime + workflow + test).
name: hopperflow
channels:
  - conda-forge
  - bioconda
  - nodefaults
dependencies:
  - python>=3.11
  - numpy>=1.26
  - scipy>=1.11
  - numba>=0.59
  - xarray>=2024.1
  - netcdf4>=1.6
  - pyyaml>=6
  - tqdm>=4.66
  - matplotlib>=3.8
  - snakemake>=8.0
  - snakemake-executor-plugin-slurm>=1.0
  - pytest>=8
  - powerlaw>=1.5
  - import-linter>=2.1
  - compliance-checker>=5
  - jsonschema>=4
  - hypothesis>=6
  - pip
