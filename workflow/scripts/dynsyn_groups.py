"""DynSyn's muscle groups from random-motion rollouts (rule dynsyn_groups)."""

import json
import sys

from hbc.baselines.dynsyn import DynSynSettings, build_groups
from hbc.study.workflow_script import job_of
from hbc.trial.setup import prepare

snakemake = job_of(globals())
params = snakemake.params
setup = prepare(params.model, values=json.loads(params.settings), model_path=params.model_path)
record = build_groups(setup, DynSynSettings.from_spec(json.loads(params.dynsyn)), snakemake.output[0], log=sys.stderr)
print(f"{len(record['groups'])} groups of {record['muscles']} muscles, loss {record['loss']:.3f}", file=sys.stderr)
