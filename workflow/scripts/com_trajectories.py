"""CoM paths of a few standing trials and a fall over the initial support polygon."""

from hbc import analysis, database, figures
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(i.frames[0])["forward"]
con = database.connect(i.trials, i.frames)
rows = database.run_sql_file(con, i.sql, {"reference": p.reference, "examples": p.examples})
paths, data = analysis.com_paths(rows, forward)
write_dataframe(o.data, data)
figures.save(figures.com_trajectories(paths), o.png, o.pdf)
