"""The Snakemake workflow on config/tiny.yaml: a real run, then dry runs after edits."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import duckdb
import pyarrow.parquet as pq
import pytest
import yaml

from hbc.study import trial_seed

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
FIGURES = ["com_trajectories", "balance_region", "contact_sites", "rectus_femoris", "emg"]


def snakemake(workdir, *args, check=True):
    r = subprocess.run([*SNAKEMAKE, "--configfile", "config/tiny.yaml", *args], cwd=workdir,
                       capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def planned_jobs(workdir) -> list[tuple[str, dict]]:
    """(rule, wildcards) of every job a dry run would run."""
    out = snakemake(workdir, "-n").stdout
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        m = re.match(r"(?:local)?rule (\w+):", block)
        if not m:
            continue
        w = re.search(r"wildcards: (.*)", block)
        wild = dict(kv.split("=", 1) for kv in w.group(1).split(", ")) if w else {}
        jobs.append((m.group(1), wild))
    return jobs


def edit_config(workdir, change):
    path = workdir / "config" / "tiny.yaml"
    cfg = yaml.safe_load(path.read_text())
    change(cfg)
    path.write_text(yaml.safe_dump(cfg))


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    wd = tmp_path_factory.mktemp("study")
    for name in ("Snakefile", "workflow", "config", "data", "envs"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, wd / name)
    snakemake(wd, "--cores", "2")
    return wd


def test_tiny_study_writes_every_output(study):
    cfg = yaml.safe_load((study / "config/tiny.yaml").read_text())
    for fig in FIGURES:
        for ext in ("png", "pdf"):
            f = study / "results/figures" / f"{fig}.{ext}"
            assert f.stat().st_size > 5000, f
    for table in ("events.parquet", "events.csv", "fall_summary.csv", "balance_region.csv"):
        assert (study / "results/tables" / table).stat().st_size > 0
    con = duckdb.connect()
    trials = con.sql("SELECT condition, seed FROM read_parquet('%s/results/trials/**/*.parquet', "
                     "hive_partitioning = true) ORDER BY ALL" % study).fetchall()
    expected = sorted((c, trial_seed(cfg["base_seed"], c, i))
                      for c, spec in cfg["conditions"].items() for i in range(spec["trials"]))
    assert trials == expected
    frames = pq.read_table(study / "results/frames/condition=healthy/shard-0.parquet", columns=["trial_id", "time"])
    assert frames.num_rows == round(cfg["duration"] * 500) + 1


def test_database_and_query(study):
    con = duckdb.connect(str(study / "results/hbc.duckdb"), read_only=True)
    import os

    cwd = os.getcwd()
    os.chdir(study)  # the views' globs are relative to the workflow's folder
    try:
        n = con.execute("SELECT count(*) FROM events").fetchone()[0]
        assert n == con.execute("SELECT count(DISTINCT trial_id) FROM frames").fetchone()[0] == 3
    finally:
        os.chdir(cwd)
    r = subprocess.run([sys.executable, "-m", "hbc", "query", "--csv", "--results", str(study / "results"),
                        "SELECT condition, count(*) AS n FROM trials GROUP BY ALL ORDER BY 1"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["condition,n", "healthy,2", "injured,1"]


def test_nothing_to_do_after_a_run(study):
    assert planned_jobs(study) == []


def test_editing_one_condition_reruns_only_its_shards(study):
    edit_config(study, lambda c: c["conditions"]["injured"]["muscle_force_scale"].update({"rectus_femoris.left": 0.5}))
    try:
        jobs = planned_jobs(study)
    finally:
        edit_config(study, lambda c: c["conditions"]["injured"]["muscle_force_scale"].update({"rectus_femoris.left": 0.3}))
    shards = [w for rule, w in jobs if rule == "simulate_shard"]
    assert shards == [{"condition": "injured", "shard": "0"}]
    assert {rule for rule, _ in jobs} == {"simulate_shard", "events", "database", "all", *FIGURES}


def test_adding_trials_adds_shards_only(study):
    edit_config(study, lambda c: c["conditions"]["healthy"].update(trials=3))
    try:
        jobs = planned_jobs(study)
    finally:
        edit_config(study, lambda c: c["conditions"]["healthy"].update(trials=2))
    assert [w for rule, w in jobs if rule == "simulate_shard"] == [{"condition": "healthy", "shard": "2"}]
    assert planned_jobs(study) == []  # back to the original config: nothing to redo


def test_a_study_setting_reruns_every_shard(study):
    edit_config(study, lambda c: c["settings"]["planner"].update(particles=5))
    try:
        jobs = planned_jobs(study)
    finally:
        edit_config(study, lambda c: c["settings"]["planner"].update(particles=4))
    assert sorted((w["condition"], w["shard"]) for r, w in jobs if r == "simulate_shard") == [
        ("healthy", "0"), ("healthy", "1"), ("injured", "0")]


@pytest.mark.parametrize("bad, message", [
    ("duration: -1", "exclusiveMinimum"),
    ("model: robot-dog", "unknown model or profile 'robot-dog'"),
    ("settings: {planner: {particles: 0}}", "planner.particles=0"),
    ("conditions: {injured: {trials: 1, muscle_force_scale: {quads.left: 0.5}}}", "no muscle group 'quads.left'"),
])
def test_bad_config_fails_before_any_job(study, tmp_path, bad, message):
    extra = tmp_path / "bad.yaml"
    extra.write_text(bad + "\n")
    r = snakemake(study, "-n", "--configfile", "config/tiny.yaml", str(extra), check=False)
    assert r.returncode != 0
    assert message in r.stdout + r.stderr


def test_lint_and_format():
    r = subprocess.run([*SNAKEMAKE, "--lint"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0 and "Congratulations" in r.stdout + r.stderr, r.stdout + r.stderr
    files = [str(ROOT / "Snakefile"), *map(str, (ROOT / "workflow/rules").glob("*.smk"))]
    r = subprocess.run([sys.executable, "-m", "snakefmt", "--check", *files], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
