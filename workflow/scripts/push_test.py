"""Push test: success rate and gluteal activation with and without the exoskeleton."""

import polars as pl

from hbc.analysis import figures, statistics
from hbc.model.profile import load_profile_file
from hbc.records import database, muscle_means
from hbc.records.muscle_means import group_means, muscle_groups
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
names = {"without": params.without, "with_exo": params.with_exo}
con = database.connect(inputs.trials, [], inputs.muscles)
outcomes = database.run_sql_file(con, inputs.outcomes_sql, names).to_dicts()
success = statistics.success_rates(outcomes, params.without)
write_dataframe(outputs.success, pl.DataFrame(success))
pairs = database.run_sql_file(con, inputs.pairs_sql, names).to_dicts()
paired = statistics.paired_outcomes(pairs)
write_dataframe(outputs.paired, pl.DataFrame([paired]))
figures.save(figures.push_success(success, pairs, paired), outputs.success_png, outputs.success_pdf)

glutei = list(muscle_means.GLUTEI)
groups = muscle_groups(file_metadata(inputs.muscles[0])["muscles"], load_profile_file(params.model)["muscles"],
                       {g: [(g, "left"), (g, "right")] for g in glutei})
rows = muscle_means.query(con, inputs.muscles_sql, groups, "before_fall", [params.without, params.with_exo],
                          stood_only=False)
table = group_means(rows, groups, "mean_activation")
write_dataframe(outputs.glutei, pl.DataFrame(table, schema_overrides={"mean": pl.Float64}))
figures.save(figures.muscle_activation_bars(table, [params.without, params.with_exo], glutei), outputs.glutei_png,
             outputs.glutei_pdf)
