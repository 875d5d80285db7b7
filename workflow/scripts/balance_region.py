"""Balance region: the densest CoM region of standing trials, per condition."""

import polars as pl

from hbc import analysis, database, figures
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(i.frames[0])["forward"]
con = database.connect(i.trials, i.frames)
com = analysis.standing_com(con, i.sql, i.start_sql, p.settle, list(p.conditions), forward)
regions, table = analysis.balance_regions(*com, p.mass, p.bin)
write_dataframe(o.table, pl.DataFrame(table))
write_dataframe(o.data, pl.DataFrame(analysis.region_grid(regions)))
figures.save(figures.balance_regions(regions, p.reference, p.mass), o.png, o.pdf)
