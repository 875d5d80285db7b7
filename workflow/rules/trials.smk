SHARD_CODE = hbc_code("simulate_shard.py")


rule simulate_shard:
    input:
        unpack(PLAN.exo_gains_input),
    output:
        trials="results/trials/condition={condition}/shard-{shard}.parquet",
        frames="results/frames/condition={condition}/shard-{shard}.parquet",
    log:
        "results/logs/simulate_shard/{condition}/shard-{shard}.log",
    benchmark:
        "results/benchmarks/simulate_shard/{condition}/shard-{shard}.tsv"
    conda:
        "../../envs/hbc.yaml"
    threads: config.get("threads_per_trial", 1)
    resources:
        mem_mb=PLAN.shard_mem_mb,
        runtime=PLAN.shard_runtime,
    params:
        code=SHARD_CODE,
        key=lambda wildcards: PLAN.shard_key(wildcards, SHARD_CODE),
        model=config["model"],
        model_path=config.get("model_path"),
        duration=PLAN.shard_duration,
        seeds=PLAN.shard_seeds,
        condition=PLAN.condition_changes,
        settings=PLAN.shard_settings,
    script:
        "../scripts/simulate_shard.py"


rule study_plan:
    output:
        "results/study_plan.json",
    log:
        "results/logs/study_plan.log",
    localrule: True
    conda:
        "../../envs/hbc.yaml"
    params:
        files=PLAN.manifest(SHARD_CODE),
        command=RUN_COMMAND,
    script:
        "../scripts/study_plan.py"
