"""Balance region: the densest CoM region of standing trials, per condition."""

import polars as pl

from hbc import analysis, database, figures
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(i.frames[0])["forward"]
con = database.connect(i.trials, i.frames)
rows = database.run_sql_file(con, i.sql, {"settle": p.settle, "conditions": list(p.conditions)})
starts = analysis.start_centroids(database.run_sql_file(con, i.start_sql, {"conditions": list(p.conditions)}))
regions, table = analysis.balance_regions(rows, starts, forward, p.mass, p.bin)
write_dataframe(o.table, pl.DataFrame(table))
write_dataframe(o.data, pl.DataFrame(analysis.region_grid(regions)))
figures.save(figures.balance_regions(regions, p.reference, p.mass), o.png, o.pdf)
