"""CoM paths of a few standing trials and a fall over the initial support polygon."""

from hbc import analysis, database, figures
from hbc.records import file_metadata, write_frame_atomic

i, o, p = snakemake.input, snakemake.output, snakemake.params  # noqa: F821
forward = file_metadata(i.frames[0])["forward"]
con = database.connect(i.trials, i.frames)
rows = database.run_sql_file(con, i.sql, {"reference": p.reference, "examples": p.examples})
paths, data = analysis.com_paths(rows, forward)
write_frame_atomic(data, o.data)
figures.save(figures.com_trajectories(paths), o.png, o.pdf)
