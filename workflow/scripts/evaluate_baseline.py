"""Seeded trials of one controller, to the baseline duration limit (rule evaluate_baseline)."""

import json

from hbc.baselines import evaluate
from hbc.rl import SacSettings

p, w = snakemake.params, snakemake.wildcards  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    evaluate(w.controller, p.model, p.model_path, list(p.seeds), p.duration, json.loads(p.settings),
             snakemake.output[0], policy=getattr(snakemake.input, "policy", None),  # noqa: F821
             sac_settings=SacSettings.from_spec(json.loads(p.sac)), log=log)
