rule tune_exo:
    output:
        history="results/exo/bo_history.parquet",
        best="results/exo/best_gains.json",
    log:
        "results/logs/tune_exo.log",
    benchmark:
        "results/benchmarks/tune_exo.tsv"
    # first among ready jobs: exo_on's shards wait for it, the other shards fill the cores later
    priority: 10
    conda:
        "../../envs/hbc.yaml"
    threads: EXO["tuning"]["workers"]
    resources:
        mem_mb=PLAN.tuning_mem_mb,
        runtime=PLAN.tuning_runtime,
    params:
        code=hbc_code("tune_exo.py"),
        model=config["model"],
        model_path=config.get("model_path"),
        tuning=PLAN.exo_tuning_params,
        settings=PLAN.settings(),
    script:
        "../scripts/tune_exo.py"


rule exo_bo_figure:
    input:
        history=rules.tune_exo.output.history,
    output:
        png=report(
            "results/figures/exo_bo.png",
            caption="../report/exo_bo.rst",
            category="Exoskeleton",
        ),
        pdf="results/figures/exo_bo.pdf",
    log:
        "results/logs/exo_bo_figure.log",
    benchmark:
        "results/benchmarks/exo_bo_figure.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("exo_bo_figure.py"),
    script:
        "../scripts/exo_bo_figure.py"


rule push_test:
    input:
        trials=PLAN.push_test_files("trials"),
        muscles=PLAN.push_test_files("muscles"),
        muscles_sql="workflow/sql/muscle_means.sql",
        outcomes_sql="workflow/sql/push_outcomes.sql",
        pairs_sql="workflow/sql/push_pairs.sql",
    output:
        success_png=report(
            "results/figures/push_success.png",
            caption="../report/push_success.rst",
            category="Exoskeleton",
        ),
        success_pdf="results/figures/push_success.pdf",
        success="results/figures/push_success.csv",
        paired="results/figures/push_paired.csv",
        glutei_png=report(
            "results/figures/push_glutei.png",
            caption="../report/push_glutei.rst",
            category="Exoskeleton",
        ),
        glutei_pdf="results/figures/push_glutei.pdf",
        glutei="results/figures/push_glutei.csv",
    log:
        "results/logs/push_test.log",
    benchmark:
        "results/benchmarks/push_test.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("push_test.py"),
        without=EXO["push_test"]["without"],
        with_exo=EXO["push_test"]["with"],
        model=config["model"],
    script:
        "../scripts/push_test.py"
