"""Push-recovery curves: standing against impulse per device and direction, the logistic fit
and its thresholds (rule push_curve; hbc/push_curve.py)."""

import json

import polars as pl

from hbc import database, figures
from hbc.push_curve import fit_curves, level_rates
from hbc.records import write_dataframe
from hbc.workflow_script import job_of

snakemake = job_of(globals())
i, o, p = snakemake.input, snakemake.output, snakemake.params
levels = {r["condition"]: r for r in json.loads(p.levels)}
con = database.connect(i.trials, [])
outcomes = database.run_sql_file(con, i.sql, {"conditions": list(levels)}).to_dicts()
trials = [{**levels[r["condition"]], "seed": r["seed"], "stood": r["outcome"] == "stood"} for r in outcomes]
rates, fits = level_rates(trials), fit_curves(trials)
write_dataframe(o.rates, pl.DataFrame(rates))
write_dataframe(o.fits, pl.DataFrame(fits, schema_overrides={c: pl.Float64 for c in
                                                           ("threshold", "ci_low", "ci_high", "p_value", "slope")}))
figures.save(figures.push_curves(rates, fits), o.png, o.pdf)
