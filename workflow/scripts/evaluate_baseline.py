"""Seeded trials of one controller, to the baseline duration limit (rule evaluate_baseline)."""

import json
import sys

from hbc.baselines import evaluate
from hbc.rl import SacSettings
from hbc.workflow_script import job_of

snakemake = job_of(globals())
p, w = snakemake.params, snakemake.wildcards
evaluate(w.controller, p.model, p.model_path, list(p.seeds), p.duration, json.loads(p.settings), snakemake.output[0],
         policy=getattr(snakemake.input, "policy", None), sac_settings=SacSettings.from_spec(json.loads(p.sac)),
         log=sys.stderr)
