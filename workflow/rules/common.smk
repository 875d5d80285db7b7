import json
import math

from snakemake.utils import min_version

from hbc.code_version import code_version
from hbc.config import effective_config, merged
from hbc.database import REBUILD
from hbc.errors import HbcError
from hbc.records import check_footers
from hbc import resources
from snakemake.exceptions import WorkflowError
from hbc.study import (
    check_study,
    quiet_conditions,
    reference_condition,
    shard_plan,
    trial_seed,
)

min_version("9.0")


SHARDS = {(s["condition"], s["shard"]): s for s in shard_plan(config)}
CONDITIONS = list(config["conditions"])
ANALYSIS = config["analysis"]
# quiet standing statistics (balance region, muscle activity) leave pushed conditions out
QUIET = quiet_conditions(config)
# the condition others are drawn against (the healthy contour, the first CoM paths)
REFERENCE = reference_condition(config)
# the hip exoskeleton, its tuning and push test (optional)
EXO = config.get("exoskeleton")


def hbc_code(script):
    """A version of the hbc code a rule's script runs (hbc/code_version.py): as a param, a
    change to that code reruns the rule and what depends on it."""
    return code_version(f"{workflow.basedir}/workflow/scripts/{script}")


def condition_settings(condition):
    """The study's settings, then the condition's own (the model profile's apply first)."""
    return merged(
        config.get("settings"), config["conditions"][condition].get("settings")
    )


try:  # everything that would fail only at job time fails now, in one line
    PROFILE = check_study(config, workflow.configfiles)
except HbcError as e:
    raise WorkflowError(f"hbc: error: {e}") from None


def shard_files(kind, conditions=None):
    return [
        f"results/{kind}/condition={c}/shard-{k}.parquet"
        for c, k in SHARDS
        if conditions is None or c in conditions
    ]


try:  # a shard cut short (a full disk, a copy that stopped) is named before any job starts
    check_footers(shard_files("trials") + shard_files("frames"), REBUILD)
except HbcError as e:
    raise WorkflowError(f"hbc: error: {e}") from None


def shard_seeds(wildcards):
    return SHARDS[(wildcards.condition, int(wildcards.shard))]["seeds"]


# mappings reach rules as sorted JSON: Snakemake compares params as text, and reordered
# keys in a config file must not rerun anything


def shard_settings(wildcards):
    return json.dumps(condition_settings(wildcards.condition), sort_keys=True)


def condition_changes(wildcards):
    """What the condition changes in the model and the trial (muscles, pushes, exoskeleton)."""
    spec = config["conditions"][wildcards.condition]
    changes = {k: spec[k] for k in ("muscle_force_scale", "push", "exo") if k in spec}
    return json.dumps(changes, sort_keys=True)


def study_records(wildcards):
    return {"trials": shard_files("trials"), "frames": shard_files("frames")}


wildcard_constraints:
    condition="[A-Za-z0-9_-]+",
    shard=r"\d+",


def exo_gains_input(wildcards):
    """The tuned gains, for a condition whose exoskeleton is `optimised`."""
    spec = config["conditions"][wildcards.condition]
    return (
        {"gains": "results/exo/best_gains.json"}
        if spec.get("exo") == "optimised"
        else {}
    )


def exo_tuning_params(wildcards):
    t = EXO["tuning"]
    seeds = [
        trial_seed(config["base_seed"], "exo_tuning", i) for i in range(t["trials"])
    ]
    tuning = {
        "device": EXO.get("device", {}),
        "bounds": EXO["bounds"],
        "iterations": t["iterations"],
        "initial": t["initial"],
        "seed": t.get("seed", 0),
        "seeds": seeds,
        "duration": t["duration"],
        "push": t.get("push"),
        "reference": t.get("reference"),
    }
    return json.dumps(tuning, sort_keys=True)


def push_test_files(kind):
    pt = EXO["push_test"]
    return shard_files(kind, [pt["without"], pt["with"]])


def exo_outputs():
    if not EXO:
        return []
    return [rules.exo_bo_figure.output, rules.push_test.output]


# cluster requests (cores, memory, minutes), scaled from measured figures (hbc/resources.py);
# a retried job asks for more time and memory on each attempt
MODEL_NAME = PROFILE.get("name", config["model"])


def planner_config(condition=None):
    values = condition_settings(condition) if condition else config.get("settings")
    return effective_config(PROFILE.get("settings"), values)


def shard_sim_seconds(wildcards):
    return len(shard_seeds(wildcards)) * config["duration"]


def shard_runtime(wildcards, attempt):
    cfg = planner_config(wildcards.condition)
    cores = config.get("threads_per_trial", 1)
    return attempt * resources.runtime_minutes(
        MODEL_NAME, cfg, shard_sim_seconds(wildcards), cores
    )


def shard_mem_mb(wildcards, attempt):
    return attempt * resources.memory_mb(MODEL_NAME, shard_sim_seconds(wildcards))


def tuning_parallel():
    return min(EXO["tuning"]["workers"], EXO["tuning"]["trials"])


def tuning_runtime(wildcards, attempt):
    t = EXO["tuning"]
    sim_seconds = t["iterations"] * t["trials"] * t["duration"]
    return attempt * resources.runtime_minutes(
        MODEL_NAME, planner_config(), sim_seconds / tuning_parallel()
    )


def tuning_mem_mb(wildcards, attempt):
    held = EXO["tuning"]["duration"] * tuning_parallel()
    return attempt * resources.memory_mb(
        MODEL_NAME, held, processes=1 + tuning_parallel()
    )


# every analysis rule reads the whole study's frames
STUDY_SIM_SECONDS = config["duration"] * sum(len(s["seeds"]) for s in SHARDS.values())


def analysis_mem_mb(wildcards, attempt):
    return attempt * resources.analysis_memory_mb(STUDY_SIM_SECONDS)


def analysis_runtime(wildcards, attempt):
    return attempt * resources.analysis_runtime_minutes(STUDY_SIM_SECONDS)


def render_picks():
    """Which trial each rendered picture shows, as a query over the `trials` view, and when."""
    conditions = config["conditions"]
    picks = {
        "fall": {
            "sql": "SELECT * FROM trials ORDER BY outcome = 'fell' DESC, condition = $ref DESC, trial_id LIMIT 1",
            "params": {"ref": REFERENCE},
            "at": "contact_time",
        }
    }
    changed = [c for c, s in conditions.items() if s.get("muscle_force_scale")]
    if changed:
        picks["injured"] = {
            "sql": "SELECT * FROM trials WHERE condition = $c ORDER BY trial_id LIMIT 1",
            "params": {"c": changed[0]},
            "muscles": True,
            "at": None,
        }
    assisted = [c for c, s in conditions.items() if s.get("exo")]
    if assisted:
        picks["exo"] = {
            "sql": "SELECT * FROM trials WHERE condition = $c ORDER BY trial_id LIMIT 1",
            "params": {"c": assisted[0]},
            "at": None,
        }
    return picks


RENDER_PICKS = render_picks()


def render_mem_mb(wildcards, attempt):
    # measured: 809 MB for the default study's three pictures (a model and a GL context each)
    return attempt * (
        analysis_mem_mb(wildcards, 1)
        + resources.memory_mb(MODEL_NAME, config["duration"])
    )


def render_outputs():
    return {name: f"results/figures/render_{name}.png" for name in RENDER_PICKS}


# standing duration of HBC against baseline controllers (optional)
BASELINES = config.get("baselines") or {}
BASELINE_SEEDS = [
    trial_seed(config["base_seed"], "baseline", i)
    for i in range(BASELINES.get("trials", 0))
]


def baseline_policy_input(wildcards):
    return (
        {"policy": rules.train_sac.output.policy}
        if wildcards.controller == "sac"
        else {}
    )


def sac_settings():
    from hbc.rl import SacSettings

    return SacSettings.from_spec(BASELINES.get("sac"))


try:
    sac_settings()
except HbcError as e:
    raise WorkflowError(f"hbc: error: {e}") from None


def sac_runtime(wildcards, attempt):
    # measured: 25-50 ms per SAC step on MyoFullBody (416 muscles), training on one core
    return attempt * (
        resources.STARTUP_MIN
        + math.ceil(0.05 * sac_settings().timesteps * resources.SAFETY / 60)
    )


def sac_mem_mb(wildcards, attempt):
    return (
        attempt * resources.memory_mb(MODEL_NAME, 0.0) + attempt * 1000
    )  # + replay buffer and torch


def baseline_runtime(wildcards, attempt):
    sim_seconds = BASELINES["duration"] * BASELINES["trials"]
    if (
        wildcards.controller != "hbc"
    ):  # the baselines fall within seconds and plan nothing
        return attempt * (resources.STARTUP_MIN + 5)
    return attempt * resources.runtime_minutes(
        MODEL_NAME, planner_config(), sim_seconds
    )


def baseline_mem_mb(wildcards, attempt):
    return attempt * resources.memory_mb(MODEL_NAME, BASELINES["duration"]) + (
        attempt * 1000 if wildcards.controller == "sac" else 0
    )


def baseline_outputs():
    if not BASELINES:
        return []
    sac = (
        ["results/figures/sac_training.png"]
        if "sac" in BASELINES["controllers"]
        else []
    )
    return [rules.standing_duration.output, *sac]


# the claims table: quiet conditions with weakened muscles are compared with the reference
INJURED = [
    c
    for c in QUIET
    if c != REFERENCE and config["conditions"][c].get("muscle_force_scale")
]


def claims_inputs(wildcards):
    inputs = study_records(wildcards)
    if BASELINES:
        inputs["baselines"] = expand(
            "results/baselines/{c}.parquet", c=BASELINES["controllers"]
        )
    if EXO:
        inputs["glutei"] = "results/figures/push_glutei.csv"
    return inputs
