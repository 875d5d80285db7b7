rule dynsyn_groups:
    output:
        "results/baselines/dynsyn_groups.json",
    log:
        "results/logs/dynsyn_groups.log",
    benchmark:
        "results/benchmarks/dynsyn_groups.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.sac_mem_mb,
        runtime=PLAN.dynsyn_groups_runtime,
    params:
        code=hbc_code("dynsyn_groups.py"),
        model=config["model"],
        model_path=config.get("model_path"),
        dynsyn=PLAN.dynsyn_params(),
        settings=PLAN.settings(),
    script:
        "../scripts/dynsyn_groups.py"


rule train_policy:
    input:
        unpack(PLAN.training_input),
    output:
        policy="results/baselines/{agent}_policy.zip",
        curve="results/baselines/{agent}_training.csv",
    log:
        "results/logs/train_{agent}.log",
    benchmark:
        "results/benchmarks/train_{agent}.tsv"
    wildcard_constraints:
        agent="sac|dynsyn",
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.sac_mem_mb,
        runtime=PLAN.sac_runtime,
    params:
        code=hbc_code("train_policy.py"),
        model=config["model"],
        model_path=config.get("model_path"),
        sac=PLAN.sac_params(),
        dynsyn=PLAN.training_params,
        settings=PLAN.settings(),
    script:
        "../scripts/train_policy.py"


rule evaluate_baseline:
    input:
        unpack(PLAN.baseline_policy_input),
    output:
        "results/baselines/{controller}.parquet",
    log:
        "results/logs/evaluate_baseline/{controller}.log",
    benchmark:
        "results/benchmarks/evaluate_baseline/{controller}.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.baseline_mem_mb,
        runtime=PLAN.baseline_runtime,
    params:
        code=hbc_code("evaluate_baseline.py"),
        model=config["model"],
        model_path=config.get("model_path"),
        seeds=PLAN.baseline_seeds,
        duration=BASELINES.get("duration"),
        sac=PLAN.sac_params(),
        settings=PLAN.settings(),
    script:
        "../scripts/evaluate_baseline.py"


rule standing_duration:
    input:
        trials=PLAN.baseline_files(),
    output:
        png=report(
            "results/figures/standing_duration.png",
            caption="../report/standing_duration.rst",
            category="Baselines",
        ),
        pdf="results/figures/standing_duration.pdf",
        table="results/tables/standing_duration.csv",
    log:
        "results/logs/standing_duration.log",
    benchmark:
        "results/benchmarks/standing_duration.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("standing_duration.py"),
        controllers=BASELINES.get("controllers", []),
        duration=BASELINES.get("duration"),
    script:
        "../scripts/standing_duration.py"


rule sac_training:
    input:
        **PLAN.training_curves(),
    output:
        png=report(
            "results/figures/sac_training.png",
            caption="../report/sac_training.rst",
            category="Baselines",
        ),
        pdf="results/figures/sac_training.pdf",
    log:
        "results/logs/sac_training.log",
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("sac_training.py"),
    script:
        "../scripts/sac_training.py"
