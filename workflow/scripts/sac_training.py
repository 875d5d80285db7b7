"""The learned baselines' training curves, SAC's and DynSyn's (rule sac_training)."""

import polars as pl

from hbc.analysis import figures
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs = snakemake.input, snakemake.output
curves = {agent: pl.read_csv(path).to_dicts() for agent, path in inputs.items()}
figures.save(figures.training_curve(curves), outputs.png, outputs.pdf)
