"""DynSyn's muscle groups from random-motion rollouts (rule dynsyn_groups)."""

import json
import sys

from hbc.dynsyn import DynSynSettings, build_groups
from hbc.trial_setup import prepare
from hbc.workflow_script import job_of

snakemake = job_of(globals())
p = snakemake.params
setup = prepare(p.model, values=json.loads(p.settings), model_path=p.model_path)
record = build_groups(setup, DynSynSettings.from_spec(json.loads(p.dynsyn)), snakemake.output[0], log=sys.stderr)
print(f"{len(record['groups'])} groups of {record['muscles']} muscles, loss {record['loss']:.3f}", file=sys.stderr)
