"""Best objective against iteration of the exoskeleton's Bayesian optimisation."""

import polars as pl

from hbc.analysis import figures
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs = snakemake.input, snakemake.output
figures.save(figures.bo_history(pl.read_parquet(inputs.history).to_dicts()), outputs.png, outputs.pdf)
