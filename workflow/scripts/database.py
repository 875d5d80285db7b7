"""results/hbc.duckdb: views trials, frames, events over the shards (rule database)."""

from hbc import database

database.write_database(snakemake.output[0], snakemake.input.trials, snakemake.input.frames)  # noqa: F821
