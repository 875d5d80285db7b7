# Wiring only: what each rule gets from the study config is computed in hbc/study/plan.py.
from snakemake.utils import min_version
from snakemake.exceptions import WorkflowError

from hbc.study.code_version import code_version
from hbc.core.errors import HbcError
from hbc.study.plan import StudyPlan, run_command

min_version("9.0")

# the command the hints print (a damaged shard's, `hbc query`'s): this run's own options
RUN_COMMAND = run_command(
    workflow.config_settings.configfiles, workflow.config_settings.config
)

try:  # everything that would fail only at job time fails now, in one line
    PLAN = StudyPlan(config, workflow.configfiles, command=RUN_COMMAND)
except HbcError as e:
    raise WorkflowError(f"hbc: error: {e}") from None

ANALYSIS = PLAN.analysis
EXO = PLAN.exo
BASELINES = PLAN.baselines


def hbc_code(script):
    """A version of the hbc code a rule's script runs (hbc/study/code_version.py): as a param, a
    change to that code reruns the rule and what depends on it."""
    return code_version(f"{workflow.basedir}/workflow/scripts/{script}")


def exo_outputs():
    if not EXO:
        return []
    return [rules.exo_bo_figure.output, rules.push_test.output]


def push_curve_outputs():
    return [rules.push_curve.output] if PLAN.config.get("push_curve") else []


def baseline_outputs():
    if not BASELINES:
        return []
    sac = ["results/figures/sac_training.png"] if PLAN.training_curves() else []
    return [rules.standing_duration.output, *sac]


wildcard_constraints:
    condition="[A-Za-z0-9_-]+",
    shard=r"\d+",
