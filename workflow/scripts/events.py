"""The events table and the fall summary per condition (rule events)."""

from hbc.records import database
from hbc.records.tables import write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs, outputs = snakemake.input, snakemake.output
con = database.connect(inputs.trials, inputs.frames)
events = database.run_sql_file(con, inputs.events_sql)
write_dataframe(outputs.events, events)
write_dataframe(outputs.events_csv, events)
write_dataframe(outputs.summary, database.run_sql_file(con, inputs.summary_sql))
