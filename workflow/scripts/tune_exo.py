"""Bayesian optimisation of the exoskeleton's gains (rule tune_exo); an interrupted run resumes."""

import sys

from hbc.exo_tuning import tune_study
from hbc.workflow_script import job_of

snakemake = job_of(globals(), append=True)  # a resumed tuning keeps its log
p, o = snakemake.params, snakemake.output
tune_study(p.model, p.model_path, p.tuning, p.settings, o.best, o.history, workers=snakemake.threads, log=sys.stderr)
