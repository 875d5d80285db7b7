"""One shard of seeded trials of one condition (rule simulate_shard)."""

import json
import sys

from hbc.config import merged
from hbc.errors import HbcError
from hbc.study import run_shard

p, w, i, o = snakemake.params, snakemake.wildcards, snakemake.input, snakemake.output  # noqa: F821 (set by Snakemake)
with open(snakemake.log[0], "w") as log:  # noqa: F821
    try:
        gains = json.loads(open(i.gains).read()) if "gains" in i.keys() else None
        run_shard(p.model, w.condition, json.loads(p.condition), list(p.seeds), p.duration,
                  merged(json.loads(p.settings), {"planner": {"threads": snakemake.threads}}),  # noqa: F821
                  o.trials, o.frames, model_path=p.model_path, tuned_gains=gains, log=log)
    except HbcError as e:
        log.write(f"hbc: error: {e}\n")
        sys.exit(f"hbc: error: shard {o.trials}: {e}")
