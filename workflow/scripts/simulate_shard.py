"""One shard of seeded trials of one condition (rule simulate_shard)."""

import json
import sys
from pathlib import Path

from hbc.core.config import merged
from hbc.core.errors import HbcError
from hbc.study.design import run_shard
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
params, wildcards, inputs, outputs = snakemake.params, snakemake.wildcards, snakemake.input, snakemake.output
try:
    gains = json.loads(Path(inputs.gains).read_text()) if "gains" in inputs.keys() else None
    run_shard(params.model, wildcards.condition, json.loads(params.condition), list(params.seeds), params.duration,
              merged(json.loads(params.settings), {"planner": {"threads": snakemake.threads}}),
              outputs.trials, outputs.frames, model_path=params.model_path, tuned_gains=gains, log=sys.stderr,
              metadata={"shard_key": params.key})
except HbcError as e:
    print(f"hbc: error: {e}", file=sys.stderr)
    sys.exit(f"hbc: error: shard {outputs.trials}: {e}")
