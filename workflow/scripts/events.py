"""The events table and the fall summary per condition (rule events)."""

from hbc import database
from hbc.records import write_frame_atomic

i, o = snakemake.input, snakemake.output  # noqa: F821
con = database.connect(i.trials, i.frames)
events = database.run_sql_file(con, i.events_sql)
write_frame_atomic(events, o.events)
write_frame_atomic(events, o.events_csv)
write_frame_atomic(database.run_sql_file(con, i.summary_sql), o.summary)
