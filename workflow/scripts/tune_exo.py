"""Bayesian optimisation of the exoskeleton's gains (rule tune_exo); an interrupted run resumes."""

import sys

from hbc.study.workflow_script import job_of
from hbc.tuning.exo import tune_study

snakemake = job_of(globals(), append=True)  # a resumed tuning keeps its log
params, outputs = snakemake.params, snakemake.output
tune_study(params.model, params.model_path, params.tuning, params.settings, outputs.best, outputs.history,
           workers=snakemake.threads, log=sys.stderr)
