rule com_trajectories:
    input:
        unpack(PLAN.study_records),
        sql="workflow/sql/com_paths.sql",
    output:
        png=report(
            "results/figures/com_trajectories.png",
            caption="../report/com_trajectories.rst",
            category="Quiet standing",
        ),
        pdf="results/figures/com_trajectories.pdf",
        data="results/figures/com_trajectories.parquet",
    log:
        "results/logs/com_trajectories.log",
    benchmark:
        "results/benchmarks/com_trajectories.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("com_trajectories.py"),
        reference=PLAN.reference,
        examples=ANALYSIS["com_examples"],
        model=config["model"],
    script:
        "../scripts/com_trajectories.py"


rule balance_region:
    input:
        unpack(PLAN.study_records),
        sql="workflow/sql/standing_com.sql",
        start_sql="workflow/sql/start_points.sql",
    output:
        png=report(
            "results/figures/balance_region.png",
            caption="../report/balance_region.rst",
            category="Quiet standing",
        ),
        pdf="results/figures/balance_region.pdf",
        data="results/figures/balance_region.parquet",
        table="results/tables/balance_region.csv",
    log:
        "results/logs/balance_region.log",
    benchmark:
        "results/benchmarks/balance_region.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("balance_region.py"),
        reference=PLAN.reference,
        settle=ANALYSIS["settle_time"],
        conditions=PLAN.quiet,
        mass=ANALYSIS["balance_region_mass"],
        bin=ANALYSIS["balance_region_bin"],
        model=config["model"],
    script:
        "../scripts/balance_region.py"


rule contact_sites:
    input:
        unpack(PLAN.study_records),
        sql="workflow/sql/contact_sites.sql",
        clinical="data/reference/fall_impact_sites.csv",
    output:
        png=report(
            "results/figures/contact_sites.png",
            caption="../report/contact_sites.rst",
            category="Falls",
        ),
        pdf="results/figures/contact_sites.pdf",
        data="results/figures/contact_sites.csv",
    log:
        "results/logs/contact_sites.log",
    benchmark:
        "results/benchmarks/contact_sites.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("contact_sites.py"),
        model=config["model"],
    script:
        "../scripts/contact_sites.py"


rule rectus_femoris:
    input:
        unpack(PLAN.muscle_records),
        sql="workflow/sql/muscle_means.sql",
    output:
        png=report(
            "results/figures/rectus_femoris.png",
            caption="../report/rectus_femoris.rst",
            category="Quiet standing",
        ),
        pdf="results/figures/rectus_femoris.pdf",
        data="results/figures/rectus_femoris.csv",
    log:
        "results/logs/rectus_femoris.log",
    benchmark:
        "results/benchmarks/rectus_femoris.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("rectus_femoris.py"),
        conditions=PLAN.quiet,
        model=config["model"],
    script:
        "../scripts/rectus_femoris.py"


rule emg:
    input:
        unpack(PLAN.muscle_records),
        sql="workflow/sql/muscle_means.sql",
        reference="data/reference/emg_quiet_standing.csv",
    output:
        png=report(
            "results/figures/emg.png",
            caption="../report/emg.rst",
            category="Quiet standing",
        ),
        pdf="results/figures/emg.pdf",
        data="results/figures/emg.csv",
    log:
        "results/logs/emg.log",
    benchmark:
        "results/benchmarks/emg.tsv"
    conda:
        "../../envs/hbc.yaml"
    resources:
        mem_mb=PLAN.analysis_mem_mb,
        runtime=PLAN.analysis_runtime,
    params:
        code=hbc_code("emg.py"),
        conditions=PLAN.quiet,
        model=config["model"],
    script:
        "../scripts/emg.py"
