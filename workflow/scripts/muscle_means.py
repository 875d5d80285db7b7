"""Per-trial means of every muscle's force and activation over the analysis periods, for one
shard (rule muscle_means; hbc/records/muscle_means.py)."""

from hbc.records.muscle_means import shard_means
from hbc.records.tables import write_parquet
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs = snakemake.input
write_parquet(snakemake.output[0], shard_means(inputs.trials, inputs.frames, snakemake.params.settle))
