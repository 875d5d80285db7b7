# hbc study workflow: seeded HBC trials in shards, events, figures and a DuckDB database.
# snakemake --cores 2                                the default study (config/config.yaml)
# snakemake --cores 16 --config study=config/paper.yaml   another study, in place of the default
# (--configfile FILE merges FILE over the study; `study=` replaces it, on a cluster too:
# Snakemake does not hand --replace-workflow-config on to cluster jobs)


from snakemake.utils import validate


configfile: config.get("study", "config/config.yaml")


report: "workflow/report/workflow.rst"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/trials.smk"
include: "workflow/rules/muscles.smk"
include: "workflow/rules/events.smk"
include: "workflow/rules/posturography.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/database.smk"
include: "workflow/rules/renders.smk"
include: "workflow/rules/baselines.smk"
include: "workflow/rules/claims.smk"


if config.get("exoskeleton"):

    include: "workflow/rules/exo.smk"


if config.get("push_curve"):

    include: "workflow/rules/push_curve.smk"


rule all:
    default_target: True
    input:
        # every shard, so that one deleted (or removed as damaged) is simulated again, and
        # everything made from it after it
        rules.study_plan.output,
        PLAN.shard_files("trials"),
        PLAN.shard_files("frames"),
        PLAN.shard_files("muscles"),
        rules.events.output,
        rules.posturography.output,
        rules.stabilogram.output,
        rules.com_trajectories.output,
        rules.balance_region.output,
        rules.contact_sites.output,
        rules.rectus_femoris.output,
        rules.emg.output,
        rules.database.output,
        rules.claims.output,
        rules.renders.output,
        exo_outputs(),
        push_curve_outputs(),
        baseline_outputs(),
