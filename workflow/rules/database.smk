rule database:
    input:
        unpack(study_records),
    output:
        "results/hbc.duckdb",
    log:
        "results/logs/database.log",
    conda:
        "../../envs/hbc.yaml"
    script:
        "../scripts/database.py"
