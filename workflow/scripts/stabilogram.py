"""Stabilograms: each condition's representative trial, its centre of pressure and CoM over time
and its statokinesigram, with its sway measures (rule stabilogram)."""

import polars as pl

from hbc.analysis import figures, posturography
from hbc.records import database
from hbc.records.tables import file_metadata
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
forward = file_metadata(inputs.frames[0])["forward"]
con = database.connect(inputs.trials, inputs.frames)
rows = pl.read_parquet(inputs.table).to_dicts()
examples = posturography.examples(con, inputs.sql, params.settle, forward, rows)
figures.save(figures.stabilograms(examples), outputs.png, outputs.pdf)
