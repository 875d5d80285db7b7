"""SAC on the muscle controls within the config's training budget (rule train_sac)."""

import json

from hbc.config import effective_config
from hbc.model import build
from hbc.rl import SacSettings, train_sac

p, o = snakemake.params, snakemake.output  # noqa: F821
model, profile, _ = build(p.model, p.model_path)
config = effective_config(profile.raw.get("settings"), json.loads(p.settings))
with open(snakemake.log[0], "w") as log:  # noqa: F821
    done = train_sac(model, profile, config, SacSettings.from_spec(json.loads(p.sac)), o.policy, o.curve, log=log)
    log.write(f"trained: {done}\n")
