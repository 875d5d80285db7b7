"""Best objective against iteration of the exoskeleton's Bayesian optimisation."""

import polars as pl

from hbc import figures

i, o = snakemake.input, snakemake.output  # noqa: F821
figures.save(figures.bo_history(pl.read_parquet(i.history).to_dicts()), o.png, o.pdf)
