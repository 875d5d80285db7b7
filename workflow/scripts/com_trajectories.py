"""CoM paths of a few standing trials and a fall over the initial support polygon."""

from hbc.analysis import figures, statistics
from hbc.records import database
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(inputs.frames[0])["forward"]
con = database.connect(inputs.trials, inputs.frames)
rows = database.run_sql_file(con, inputs.sql, {"reference": params.reference, "examples": params.examples})
paths, data = statistics.com_paths(rows, forward)
write_dataframe(outputs.data, data)
figures.save(figures.com_trajectories(paths), outputs.png, outputs.pdf)
