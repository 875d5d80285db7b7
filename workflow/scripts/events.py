"""The events table and the fall summary per condition (rule events)."""

from hbc import database
from hbc.records import write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())
i, o = snakemake.input, snakemake.output
con = database.connect(i.trials, i.frames)
events = database.run_sql_file(con, i.events_sql)
write_dataframe(o.events, events)
write_dataframe(o.events_csv, events)
write_dataframe(o.summary, database.run_sql_file(con, i.summary_sql))
