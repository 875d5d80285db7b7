"""One shard of seeded trials of one condition (rule simulate_shard)."""

import json
import sys
from pathlib import Path

from hbc.config import merged
from hbc.errors import HbcError
from hbc.study import run_shard
from hbc.workflow_script import job_of

snakemake = job_of(globals())
p, w, i, o = snakemake.params, snakemake.wildcards, snakemake.input, snakemake.output
try:
    gains = json.loads(Path(i.gains).read_text()) if "gains" in i.keys() else None
    run_shard(p.model, w.condition, json.loads(p.condition), list(p.seeds), p.duration,
              merged(json.loads(p.settings), {"planner": {"threads": snakemake.threads}}),
              o.trials, o.frames, model_path=p.model_path, tuned_gains=gains, log=sys.stderr,
              metadata={"shard_key": p.key})
except HbcError as e:
    print(f"hbc: error: {e}", file=sys.stderr)
    sys.exit(f"hbc: error: shard {o.trials}: {e}")
