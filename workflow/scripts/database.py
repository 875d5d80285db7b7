"""results/hbc.duckdb: views trials, frames, events over the shards (rule database)."""

from hbc import database
from hbc.workflow_script import job_of

snakemake = job_of(globals())

database.write_database(snakemake.output[0], snakemake.input.trials, snakemake.input.frames)
