"""SAC, or DynSyn on its muscle groups, within the config's training budget (rule train_policy).
A job stopped part way (a cluster's time limit, say) goes on from its checkpoint, beside the
policy's path, when the rule runs again."""

import json
import sys
from pathlib import Path

from hbc.dynsyn import DynSynSettings, read_groups
from hbc.rl import SacSettings, train_sac
from hbc.trial_setup import prepare
from hbc.workflow_script import job_of

snakemake = job_of(globals())
p, i, o = snakemake.params, snakemake.input, snakemake.output
setup = prepare(p.model, values=json.loads(p.settings), model_path=p.model_path)
dynsyn = snakemake.wildcards.agent == "dynsyn"
options = {"groups": read_groups(i.groups, setup.model),
           "dynsyn": DynSynSettings.from_spec(json.loads(p.dynsyn))} if dynsyn else {}
done = train_sac(setup, SacSettings.from_spec(json.loads(p.sac)), o.policy, o.curve, log=sys.stderr,
                 checkpoint=Path(o.policy).with_suffix(".checkpoint"), **options)
print(f"trained: {done}", file=sys.stderr)
