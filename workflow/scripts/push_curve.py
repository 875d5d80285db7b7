"""Push-recovery curves: standing against impulse per device and direction, the logistic fit
and its thresholds, and the glutei with and without the device (rule push_curve;
hbc/analysis/push_curve.py)."""

import json

import polars as pl

from hbc.analysis import figures
from hbc.analysis.push_curve import GLUTEI_COLUMNS, fit_curves, glutei_pairs, level_rates
from hbc.model.profile import load_profile_file
from hbc.records import database, muscle_means
from hbc.records.muscle_means import group_means, muscle_groups
from hbc.records.tables import STOOD, file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
levels = {r["condition"]: r for r in json.loads(params.levels)}
con = database.connect(inputs.trials, [], inputs.muscles)
outcomes = database.run_sql_file(con, inputs.sql, {"conditions": list(levels)}).to_dicts()
trials = [{**levels[r["condition"]], "seed": r["seed"], "stood": r["outcome"] in STOOD} for r in outcomes]
rates, fits = level_rates(trials), fit_curves(trials)
write_dataframe(outputs.rates, pl.DataFrame(rates))
write_dataframe(outputs.fits, pl.DataFrame(fits, schema_overrides={c: pl.Float64 for c in
                                                           ("threshold", "ci_low", "ci_high", "p_value", "device_terms_p_value", "slope")}))
figures.save(figures.push_curves(rates, fits), outputs.png, outputs.pdf)

groups = muscle_groups(file_metadata(inputs.muscles[0])["muscles"], load_profile_file(params.model)["muscles"],
                       {"glutei": [(g, side) for g in muscle_means.GLUTEI for side in ("left", "right")]})
rows = []
for period in muscle_means.PUSH_PERIODS:
    found = muscle_means.query(con, inputs.muscles_sql, groups, period, list(levels), stood_only=False)
    rows += [{**levels[r["condition"]], "seed": int(r["trial_id"].rsplit("/", 1)[1]), "period": period,
              "glutei": r["mean"]} for r in group_means(found, groups, "mean_activation")]
types = {"str": pl.String, "float": pl.Float64, "int": pl.Int64}
write_dataframe(outputs.glutei,
                pl.DataFrame(glutei_pairs(rows), schema={c: types[t] for c, t in GLUTEI_COLUMNS.items()}))
