rule database:
    input:
        unpack(study_records),
    output:
        "results/hbc.duckdb",
    log:
        "results/logs/database.log",
    benchmark:
        "results/benchmarks/database.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=analysis_mem_mb,
        runtime=analysis_runtime,
    params:
        code=hbc_code("database.py"),
    script:
        "../scripts/database.py"
