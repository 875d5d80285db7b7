"""SAC's training curve (rule sac_training)."""

import polars as pl

from hbc import figures
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o = snakemake.input, snakemake.output
figures.save(figures.training_curve(pl.read_csv(i.curve).to_dicts()), o.png, o.pdf)
