"""Left and right rectus femoris force during standing, per condition."""

import polars as pl

from hbc import analysis, database, figures
from hbc.profile import load_profile_file
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
groups = load_profile_file(p.model)["muscles"]
muscles = file_metadata(i.frames[0])["muscles"]
cols, within = analysis.muscle_selection(
    muscles, groups, {"left": [("rectus_femoris", "left")], "right": [("rectus_femoris", "right")]}
)
con = database.connect(i.trials, i.frames)
rows = database.run_sql_file(con, i.sql, {"columns": cols, "settle": p.settle, "conditions": list(p.conditions)})
table = [
    {"condition": r["condition"], "trial_id": r["trial_id"], "side": r["name"], "mean_force": r["mean"]}
    for r in analysis.per_trial_muscle_means(rows, within, "force")
]
write_dataframe(o.data, pl.DataFrame(table, schema_overrides={"mean_force": pl.Float64}))
figures.save(figures.muscle_forces(table, "rectus_femoris"), o.png, o.pdf)
