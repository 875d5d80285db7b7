# Conda environment of every rule (snakemake --sdm conda). It matches pyproject.toml:
# the simulation dependencies come from conda-forge where they are packaged, the
# MyoFullBody model and hbc itself from pip (hbc from this repository).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - numpy>=2.0
  - pyarrow>=15
  - pyyaml>=6
  - python-duckdb>=2.0
  - polars>=2.0
  - matplotlib-base>=3.8
  - scipy>=1.10
  - statsmodels>=0.14
  - pip:
      - mujoco==4.0.1
      - musclemimic-models==1.0.6
      - -e ..
