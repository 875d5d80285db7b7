rule database:
    input:
        unpack(PLAN.study_records),
    output:
        "results/hbc.duckdb",
    log:
        "results/logs/database.log",
    benchmark:
        "results/benchmarks/database.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("database.py"),
    script:
        "../scripts/database.py"
