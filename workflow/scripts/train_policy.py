"""SAC, or DynSyn on its muscle groups, within the config's training budget (rule train_policy).
A job stopped part way (a cluster's time limit, say) goes on from its checkpoint, beside the
policy's path, when the rule runs again."""

import json
import sys
from pathlib import Path

from hbc.baselines.dynsyn import DynSynSettings, read_groups
from hbc.baselines.sac_settings import SacSettings
from hbc.baselines.training import train_sac
from hbc.study.workflow_script import job_of
from hbc.trial.setup import prepare

snakemake = job_of(globals())
params, inputs, outputs = snakemake.params, snakemake.input, snakemake.output
setup = prepare(params.model, values=json.loads(params.settings), model_path=params.model_path)
dynsyn = snakemake.wildcards.agent == "dynsyn"
options = {"groups": read_groups(inputs.groups, setup.model),
           "dynsyn": DynSynSettings.from_spec(json.loads(params.dynsyn))} if dynsyn else {}
done = train_sac(setup, SacSettings.from_spec(json.loads(params.sac)), outputs.policy, outputs.curve, log=sys.stderr,
                 checkpoint=Path(outputs.policy).with_suffix(".checkpoint"), **options)
print(f"trained: {done}", file=sys.stderr)
