"""The `snakemake` object of a workflow script, whether Snakemake runs it or a person does.

Under Snakemake, a script gets its job's `snakemake` object; run by hand from the workflow's
folder, for debugging, it builds the same object from the Snakefile:

    python workflow/scripts/simulate_shard.py condition=healthy shard=0 [study=config/tiny.yaml]

(wildcards as name=value; `study=` picks the study config as `--config study=` does). Either
way the script's stderr goes to the job's log, and by hand to the terminal as well.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


class _Tee:
    def __init__(self, *streams):
        self.streams = streams

    def write(self, text):
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self):
        for s in self.streams:
            s.flush()


def job_of(namespace: dict, append: bool = False, argv: list[str] | None = None):
    """namespace: the script's globals() (its rule is the script's name). Returns the job's
    `snakemake` object with its log open as sys.stderr (appended to, if asked: a resumable job)."""
    by_hand = "snakemake" not in namespace
    if by_hand:
        snakemake = mock_job(Path(namespace["__file__"]).stem, sys.argv[1:] if argv is None else argv)
    else:
        snakemake = namespace["snakemake"]
    Path(snakemake.log[0]).parent.mkdir(parents=True, exist_ok=True)
    log = open(snakemake.log[0], "a" if append else "w", buffering=1)
    sys.stderr = _Tee(log, sys.__stderr__) if by_hand else log
    return snakemake


def mock_job(rule: str, argv: list[str]):
    """The job of `rule` with the wildcards given as name=value, from ./Snakefile."""
    from snakemake.api import Workflow  # first: snakemake.dag and .workflow import each other
    from snakemake.dag import DAG
    from snakemake.jobs import Job
    from snakemake.logging import LoggerManager, logger
    from snakemake.script import Snakemake
    from snakemake.settings.types import (
        ConfigSettings,
        DAGSettings,
        OutputSettings,
        ResourceSettings,
        StorageSettings,
        WorkflowSettings,
    )

    pairs = dict(a.split("=", 1) for a in argv if "=" in a)
    extra = [a for a in argv if "=" not in a]
    if extra or not Path("Snakefile").exists():
        sys.exit(f"run from the workflow's folder: python workflow/scripts/<script>.py [name=value ...] "
                 f"(wildcards, and study=<config>), not {' '.join(extra) or 'here'}")
    config = {"study": pairs.pop("study")} if "study" in pairs else {}
    workflow = Workflow(config_settings=ConfigSettings(config=config), resource_settings=ResourceSettings(),
                        workflow_settings=WorkflowSettings(), logger_manager=LoggerManager(logger, OutputSettings()),
                        storage_settings=StorageSettings(), dag_settings=DAGSettings(rerun_triggers=[]),
                        storage_provider_settings={})
    workflow.include(os.path.abspath("Snakefile"))
    workflow.global_resources = {}
    job = Job(workflow.get_rule(rule), DAG(workflow, rules=[workflow.get_rule(rule)]), pairs)
    for io in (job.input, job.output, job.log):
        for i, path in enumerate(io):
            io[i] = os.path.abspath(path)
    return Snakemake(job.input, job.output, job.params, job.wildcards, job.threads, job.resources, job.log,
                     workflow.config, job.rule.name, None)
