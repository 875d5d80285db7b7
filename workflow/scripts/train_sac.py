"""SAC on the muscle controls within the config's training budget (rule train_sac)."""

import json
import sys

from hbc.rl import SacSettings, train_sac
from hbc.trial_setup import prepare
from hbc.workflow_script import job_of

snakemake = job_of(globals())
p, o = snakemake.params, snakemake.output
setup = prepare(p.model, values=json.loads(p.settings), model_path=p.model_path)
done = train_sac(setup, SacSettings.from_spec(json.loads(p.sac)), o.policy, o.curve, log=sys.stderr)
print(f"trained: {done}", file=sys.stderr)
