"""Seeded trials of one controller, to the baseline duration limit (rule evaluate_baseline)."""

import json
import sys

from hbc.baselines.sac_settings import SacSettings
from hbc.study.baselines import evaluate
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
params, wildcards = snakemake.params, snakemake.wildcards
evaluate(wildcards.controller, params.model, params.model_path, list(params.seeds), params.duration,
         json.loads(params.settings), snakemake.output[0],
         policy=getattr(snakemake.input, "policy", None), sac_settings=SacSettings.from_spec(json.loads(params.sac)),
         log=sys.stderr)
