"""The claims table (rule claims): one row per finding of the paper, tested on this study."""

from hbc.analysis.study_claims import claims_table
from hbc.records.tables import write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
write_dataframe(snakemake.output.table, claims_table(snakemake.input, snakemake.params))
