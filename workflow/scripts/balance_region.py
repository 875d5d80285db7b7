"""Balance region: the densest CoM region of standing trials, per condition."""

import polars as pl

from hbc.analysis import figures, statistics
from hbc.records import database
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(inputs.frames[0])["forward"]
con = database.connect(inputs.trials, inputs.frames)
com = statistics.standing_com(con, inputs.sql, inputs.start_sql, params.settle, list(params.conditions), forward)
regions, table = statistics.balance_regions(*com, params.mass, params.bin)
write_dataframe(outputs.table, pl.DataFrame(table))
write_dataframe(outputs.data, pl.DataFrame(statistics.region_grid(regions)))
figures.save(figures.balance_regions(regions, params.reference, params.mass), outputs.png, outputs.pdf)
