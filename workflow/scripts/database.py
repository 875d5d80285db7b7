"""results/hbc.duckdb: views trials, frames, events and muscle_means over the shards, and
posturography over its table (rule database)."""

from hbc.records import database
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs = snakemake.input
database.write_database(snakemake.output[0], inputs.trials, inputs.frames, inputs.muscles, inputs.posturography)
