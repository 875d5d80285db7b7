"""Standing duration per controller: figure and table (rule standing_duration)."""

import polars as pl

from hbc.analysis import figures
from hbc.records.tables import write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
rows = pl.concat([pl.read_parquet(f).select("condition", "seed", "outcome", "standing_time") for f in inputs.trials])
rows = rows.rename({"condition": "controller"})
table = (rows.group_by("controller").agg(trials=pl.len(), mean_s=pl.col("standing_time").mean(),
                                         median_s=pl.col("standing_time").median(),
                                         min_s=pl.col("standing_time").min(), max_s=pl.col("standing_time").max(),
                                         reached_limit=(pl.col("standing_time") >= params.duration - 1e-6).sum())
         .with_columns(pl.col("mean_s", "median_s", "min_s", "max_s").round(3), limit_s=pl.lit(params.duration)))
order = {c: k for k, c in enumerate(params.controllers)}
table = table.sort(pl.col("controller").replace_strict(order, return_dtype=pl.Int64))
write_dataframe(outputs.table, table)
figures.save(figures.standing_durations(rows.to_dicts(), list(params.controllers), params.duration),
             outputs.png, outputs.pdf)
