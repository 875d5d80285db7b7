"""One shard of seeded trials of one condition (rule simulate_shard)."""

import json
import sys

from hbc.config import merged
from hbc.errors import HbcError
from hbc.study import condition_from_spec, run_shard

p, w, o = snakemake.params, snakemake.wildcards, snakemake.output  # noqa: F821 (set by Snakemake)
changes = json.loads(p.condition)
if changes.get("exo") == "optimised":  # the device of the config with the tuned gains
    with open(snakemake.input.gains) as fh:  # noqa: F821
        changes["exo"] = json.load(fh)
with open(snakemake.log[0], "w") as log:  # noqa: F821
    try:
        run_shard(
            p.model,
            condition_from_spec(w.condition, changes),
            list(p.seeds),
            p.duration,
            merged(json.loads(p.settings), {"planner": {"threads": snakemake.threads}}),  # noqa: F821
            o.trials,
            o.frames,
            model_path=p.model_path,
            log=log,
        )
    except HbcError as e:
        log.write(f"hbc: error: {e}\n")
        sys.exit(f"hbc: error: shard {o.trials}: {e}")
