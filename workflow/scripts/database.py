"""results/hbc.duckdb: views trials, frames, events and muscle_means over the shards (rule
database)."""

from hbc import database
from hbc.workflow_script import job_of

snakemake = job_of(globals())
i = snakemake.input
database.write_database(snakemake.output[0], i.trials, i.frames, i.muscles)
