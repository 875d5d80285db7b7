"""Simulated activation of the lower-leg EMG muscles during standing against published EMG."""

import polars as pl

from hbc.analysis import figures, statistics
from hbc.model.profile import load_profile_file
from hbc.records import database, muscle_means
from hbc.records.muscle_means import muscle_groups
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
profile = load_profile_file(params.model)
groups = muscle_groups(file_metadata(inputs.muscles[0])["muscles"], profile["muscles"],
                       {g: [(g, "left"), (g, "right")] for g in profile["emg_muscles"]})
con = database.connect(inputs.trials, [], inputs.muscles)
rows = muscle_means.query(con, inputs.sql, groups, "standing", params.conditions, stood_only=True)
summary = statistics.emg_summary(rows, groups)
reference = pl.read_csv(inputs.reference).to_dicts()
write_dataframe(outputs.data, pl.DataFrame(summary, schema_overrides={"rms_activation_pct": pl.Float64}))
figures.save(figures.emg(summary, reference, list(profile["emg_muscles"])), outputs.png, outputs.pdf)
