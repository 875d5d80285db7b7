"""Left and right rectus femoris force during standing, per condition."""

import polars as pl

from hbc.analysis import figures
from hbc.model.profile import load_profile_file
from hbc.records import database, muscle_means
from hbc.records.muscle_means import group_means, muscle_groups
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
groups = muscle_groups(file_metadata(inputs.muscles[0])["muscles"], load_profile_file(params.model)["muscles"],
                       {"left": [("rectus_femoris", "left")], "right": [("rectus_femoris", "right")]})
con = database.connect(inputs.trials, [], inputs.muscles)
rows = muscle_means.query(con, inputs.sql, groups, "standing", params.conditions, stood_only=True)
table = [
    {"condition": r["condition"], "trial_id": r["trial_id"], "side": r["name"], "mean_force": r["mean"]}
    for r in group_means(rows, groups, "mean_force")
]
write_dataframe(outputs.data, pl.DataFrame(table, schema_overrides={"mean_force": pl.Float64}))
figures.save(figures.muscle_forces(table, "rectus_femoris"), outputs.png, outputs.pdf)
