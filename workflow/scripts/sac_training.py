"""SAC's training curve (rule sac_training)."""

import polars as pl

from hbc import figures

i, o = snakemake.input, snakemake.output  # noqa: F821
figures.save(figures.training_curve(pl.read_csv(i.curve).to_dicts()), o.png, o.pdf)
