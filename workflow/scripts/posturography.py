"""Posturography: the sway measures of every trial's standing stretch, per-condition summaries
and paired comparisons by seed (rule posturography)."""

import sys

import polars as pl

from hbc.analysis import posturography
from hbc.records import database
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(inputs.frames[0])["forward"]
con = database.connect(inputs.trials, inputs.frames)
table = posturography.study_posturography(con, inputs.sql, params.settle, forward)
rows = table.to_dicts()
write_dataframe(outputs.table, table)
write_dataframe(outputs.summary, pl.DataFrame(posturography.condition_summaries(rows)))
pairs = [tuple(p) for p in params.pairs]
write_dataframe(outputs.paired, pl.DataFrame(posturography.paired_comparisons(rows, pairs),
                                             schema_overrides=posturography.PAIRED_TYPES))
print(f"posturography: {len(rows)} trials, {sum(r['frames'] > 0 for r in rows)} with a standing stretch",
      file=sys.stderr)
