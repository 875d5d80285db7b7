"""Simulated activation of the lower-leg EMG muscles during standing against published EMG."""

import polars as pl

from hbc import analysis, database, figures, muscle_means
from hbc.muscle_means import muscle_groups
from hbc.profile import load_profile_file
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
profile = load_profile_file(p.model)
groups = muscle_groups(file_metadata(i.muscles[0])["muscles"], profile["muscles"],
                       {g: [(g, "left"), (g, "right")] for g in profile["emg_muscles"]})
con = database.connect(i.trials, [], i.muscles)
rows = muscle_means.query(con, i.sql, groups, "standing", p.conditions, stood_only=True)
summary = analysis.emg_summary(rows, groups)
reference = pl.read_csv(i.reference).to_dicts()
write_dataframe(o.data, pl.DataFrame(summary, schema_overrides={"rms_activation_pct": pl.Float64}))
figures.save(figures.emg(summary, reference, list(profile["emg_muscles"])), o.png, o.pdf)
