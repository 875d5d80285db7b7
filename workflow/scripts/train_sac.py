"""SAC on the muscle controls within the config's training budget (rule train_sac)."""

import json

from hbc.rl import SacSettings, train_sac
from hbc.trial_setup import prepare

p, o = snakemake.params, snakemake.output  # noqa: F821
setup = prepare(p.model, values=json.loads(p.settings), model_path=p.model_path)
with open(snakemake.log[0], "w") as log:  # noqa: F821
    done = train_sac(setup, SacSettings.from_spec(json.loads(p.sac)), o.policy, o.curve, log=log)
    log.write(f"trained: {done}\n")
