"""Per-trial means of every muscle's force and activation over the analysis periods, for one
shard (rule muscle_means; hbc/muscle_means.py)."""

from hbc.muscle_means import shard_means
from hbc.records import write_parquet
from hbc.workflow_script import job_of

snakemake = job_of(globals())
i = snakemake.input
write_parquet(snakemake.output[0], shard_means(i.trials, i.frames, snakemake.params.settle))
