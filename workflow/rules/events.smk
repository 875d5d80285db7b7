rule events:
    input:
        unpack(study_records),
        events_sql="workflow/sql/events.sql",
        summary_sql="workflow/sql/fall_summary.sql",
    output:
        events="results/tables/events.parquet",
        events_csv="results/tables/events.csv",
        summary="results/tables/fall_summary.csv",
    log:
        "results/logs/events.log",
    conda:
        "../../envs/hbc.yaml"
    script:
        "../scripts/events.py"
