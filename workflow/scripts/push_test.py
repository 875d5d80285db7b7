"""Push test: success rate and gluteal activation with and without the exoskeleton."""

import polars as pl

from hbc import analysis, database, figures, muscle_means
from hbc.muscle_means import group_means, muscle_groups
from hbc.profile import load_profile_file
from hbc.records import file_metadata, write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())

i, o, p = snakemake.input, snakemake.output, snakemake.params
names = {"without": p.without, "with_exo": p.with_exo}
con = database.connect(i.trials, [], i.muscles)
outcomes = database.run_sql_file(con, i.outcomes_sql, names).to_dicts()
success = analysis.success_rates(outcomes, p.without)
write_dataframe(o.success, pl.DataFrame(success))
pairs = database.run_sql_file(con, i.pairs_sql, names).to_dicts()
paired = analysis.paired_outcomes(pairs)
write_dataframe(o.paired, pl.DataFrame([paired]))
figures.save(figures.push_success(success, pairs, paired), o.success_png, o.success_pdf)

glutei = list(muscle_means.GLUTEI)
groups = muscle_groups(file_metadata(i.muscles[0])["muscles"], load_profile_file(p.model)["muscles"],
                       {g: [(g, "left"), (g, "right")] for g in glutei})
rows = muscle_means.query(con, i.muscles_sql, groups, "before_fall", [p.without, p.with_exo], stood_only=False)
table = group_means(rows, groups, "mean_activation")
write_dataframe(o.glutei, pl.DataFrame(table, schema_overrides={"mean": pl.Float64}))
figures.save(figures.muscle_activation_bars(table, [p.without, p.with_exo], glutei), o.glutei_png, o.glutei_pdf)
