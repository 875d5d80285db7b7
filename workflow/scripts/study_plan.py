"""The study plan of the results folder: every shard file and the key it must carry, and the
command that rebuilds it (rule study_plan; hbc/records/manifest.py)."""

import json

from hbc.records.manifest import write_plan
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
write_plan(snakemake.output[0], json.loads(snakemake.params.files), snakemake.params.command)
