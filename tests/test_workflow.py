"""The Snakemake workflow on config/tiny.yaml: a real run, then dry runs after edits."""

import contextlib
import copy
import json
import os
import re
import shlex
import subprocess
import sys

import duckdb
import numpy as np
import polars as pl
import pyarrow.parquet as pq
import pytest
import yaml

from hbc.records.tables import file_metadata
from hbc.study.design import trial_seed

from replay import force_mismatch
from workflow_util import ROOT, SNAKEMAKE, assert_same_records, snakemake

FIGURES = ["com_trajectories", "balance_region", "contact_sites", "rectus_femoris", "emg", "exo_bo",
           "push_success", "push_glutei", "standing_duration", "sac_training", "stabilogram"]
ANALYSIS_RULES = {"events", "database", "all", "com_trajectories", "balance_region", "contact_sites", "renders", "claims",
                  "rectus_femoris", "emg", "muscle_means", "study_plan", "posturography", "stabilogram"}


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


@contextlib.contextmanager
def edited_config(workdir, change):
    """config/tiny.yaml with change(cfg) applied; afterwards the original values, dumped
    again (keys sorted, so the restore also checks that key order reruns nothing)."""
    path = workdir / "config" / "tiny.yaml"
    original = yaml.safe_load(path.read_text())
    cfg = copy.deepcopy(original)
    change(cfg)
    path.write_text(yaml.safe_dump(cfg))
    try:
        yield
    finally:
        path.write_text(yaml.safe_dump(original))


def test_tiny_study_writes_every_output(study):
    cfg = yaml.safe_load((study / "config/tiny.yaml").read_text())
    for fig in FIGURES:
        for ext in ("png", "pdf"):
            f = study / "results/figures" / f"{fig}.{ext}"
            assert f.stat().st_size > 5000, f
    durations = (study / "results/tables/standing_duration.csv").read_text().splitlines()
    assert [line.split(",")[0] for line in durations[1:]] == ["hbc", "posture", "passive", "sac", "dynsyn"]
    groups = json.loads((study / "results/baselines/dynsyn_groups.json").read_text())
    assert len(groups["groups"]) == 119 and groups["muscles"] == 416
    for table in ("events.parquet", "events.csv", "fall_summary.csv", "balance_region.csv"):
        assert (study / "results/tables" / table).stat().st_size > 0
    con = duckdb.connect()
    trials = con.sql("SELECT condition, seed FROM read_parquet('%s/results/trials/**/*.parquet', "
                     "hive_partitioning = true) ORDER BY ALL" % study).fetchall()
    expected = sorted((c, trial_seed(cfg["base_seed"], spec.get("seed_key", c), i))
                      for c, spec in cfg["conditions"].items() for i in range(spec["trials"]))
    assert trials == expected
    frames = pq.read_table(study / "results/frames/condition=healthy/shard-0.parquet", columns=["trial_id", "time"])
    assert frames.num_rows == round(cfg["duration"] * 500) + 1
    # every output has the mode the umask gives (shareable on a cluster's filesystem)
    mask = os.umask(0)
    os.umask(mask)
    modes = {f.stat().st_mode & 0o777 for f in (study / "results").rglob("*") if f.is_file()}
    assert modes == {0o666 & ~mask}


def test_exo_on_runs_with_the_tuned_gains_and_exo_off_without(study):
    gains = json.loads((study / "results/exo/best_gains.json").read_text())
    history = pq.read_table(study / "results/exo/bo_history.parquet").to_pylist()
    assert len(history) == 3 and max(r["objective"] for r in history) == history[-1]["best_so_far"]
    assert [r["phase"] for r in history] == ["given", "initial", "ei"]
    assert [history[0][k] for k in ("kp_e", "kd_e", "kp_t", "w")] == [0.0] * 4  # the zero-torque reference
    best = max(history, key=lambda r: r["objective"])
    assert gains["kp_e"] == best["kp_e"] and gains["torque_limit"] == 60.0
    on = pq.read_table(study / "results/trials/condition=exo_on/shard-0.parquet").to_pylist()[0]
    off = pq.read_table(study / "results/trials/condition=exo_off/shard-0.parquet").to_pylist()[0]
    assert on["seed"] == off["seed"]  # the same pushes with and without assistance
    on_changes, off_changes = json.loads(on["condition_changes"]), json.loads(off["condition_changes"])
    assert on_changes["exo"]["kp_e"] == gains["kp_e"] and "exo" not in off_changes
    assert on_changes["push"]["directions_deg"] == off_changes["push"]["directions_deg"]
    torque = pq.read_table(study / "results/frames/condition=exo_on/shard-0.parquet", columns=["exo_torque"])
    assert all(len(t) == 2 for t in torque["exo_torque"].to_pylist())
    applied = any(abs(x) > 0 for t in torque["exo_torque"].to_pylist() for x in t)
    assert applied == (best["phase"] != "given")  # torque unless the zero-torque reference won
    paired = (study / "results/figures/push_paired.csv").read_text().splitlines()
    assert paired[0].startswith("pairs,both_stood,only_with,only_without,neither,mcnemar_p")
    assert paired[1].startswith("1,")


def test_database_and_query(study):
    con = duckdb.connect(str(study / "results/hbc.duckdb"), read_only=True)
    cwd = os.getcwd()
    os.chdir(study)  # the views' globs are relative to the workflow's folder
    try:
        n = con.execute("SELECT count(*) FROM events").fetchone()[0]
        assert n == con.execute("SELECT count(DISTINCT trial_id) FROM frames").fetchone()[0] == 5
        # muscle_means: every trial, both periods (the two pushed trials four), every recorded muscle
        meta = file_metadata(next((study / "results/frames").rglob("*.parquet")))
        muscles = len(meta["muscles"])
        assert meta["contact"] == {"cone": "elliptic", "impratio": 100.0, "noslip_iterations": 0,
                                 "condim": [3, 4]}  # the profile's
        assert con.execute("SELECT count(DISTINCT trial_id), count(*) FROM muscle_means").fetchone() == (5, (3 * 2 + 2 * 4) * muscles)
        pushed = con.execute("SELECT DISTINCT condition FROM muscle_means WHERE period = 'after_push'").fetchall()
        assert sorted(c for (c,) in pushed) == ["exo_off", "exo_on"]
    finally:
        os.chdir(cwd)
    r = subprocess.run([sys.executable, "-m", "hbc", "query", "--csv", "--results", str(study / "results"),
                        "SELECT condition, count(*) AS n FROM trials GROUP BY ALL ORDER BY 1"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["condition,n", "exo_off,1", "exo_on,1", "healthy,2", "injured,1"]


def test_joint_angles_name_each_hinge_joint_of_each_frame(study):
    meta = file_metadata(next((study / "results/frames").rglob("*.parquet")))
    hinges = {n: a for n, t, a in zip(meta["qpos_joints"], meta["joint_type"], meta["qpos_address"]) if t == "hinge"}
    slides = [n for n, t in zip(meta["qpos_joints"], meta["joint_type"]) if t == "slide"]
    assert "knee_angle_r" in hinges and "hip_flexion_l" in hinges
    con = duckdb.connect(str(study / "results/hbc.duckdb"), read_only=True)
    cwd = os.getcwd()
    os.chdir(study)
    try:
        frames = con.execute("SELECT count(*) FROM frames").fetchone()[0]
        assert con.execute("SELECT count(*) FROM joint_angles").fetchone()[0] == frames * (len(hinges) + len(slides))
        assert con.execute("SELECT count(*) FROM joint_angles WHERE angle_deg IS NULL").fetchone()[0] == frames * len(slides)
        angle, qpos, deg = con.execute(
            "SELECT j.angle, f.qpos, j.angle_deg FROM joint_angles j JOIN frames f USING (trial_id, time) "
            "WHERE j.joint = 'hip_flexion_r' ORDER BY j.trial_id, j.time DESC LIMIT 1").fetchone()
    finally:
        os.chdir(cwd)
    assert angle == qpos[hinges["hip_flexion_r"]] and deg == pytest.approx(np.degrees(angle))


def test_joint_moments_view_reads_each_joints_moments(study):
    meta = file_metadata(next((study / "results/frames").rglob("*.parquet")))
    dof = meta["dof_address"][meta["qpos_joints"].index("knee_angle_r")]
    con = duckdb.connect(str(study / "results/hbc.duckdb"), read_only=True)
    cwd = os.getcwd()
    os.chdir(study)
    try:
        muscle, net, muscles, nets = con.execute(
            "SELECT j.muscle, j.net, f.joint_moment_muscle, f.joint_moment_net FROM joint_moments j "
            "JOIN frames f USING (trial_id, time) WHERE j.joint = 'knee_angle_r' ORDER BY j.trial_id, j.time LIMIT 1"
        ).fetchone()
    finally:
        os.chdir(cwd)
    assert (muscle, net) == (muscles[dof], nets[dof]) and net != 0.0


def test_export_takes_the_trials_a_query_picks(study, tmp_path):
    def export(*args):
        return subprocess.run([sys.executable, "-m", "hbc", "export", "--results", str(study / "results"), *args],
                              capture_output=True, text=True)

    r = export("--query", "SELECT trial_id FROM trials WHERE condition = 'healthy' ORDER BY seed",
               "--format", "c3d", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    folders = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert len(folders) == 2 and all(sorted(p.name for p in (tmp_path / "out" / f).iterdir()) == ["trial.c3d"]
                                     for f in folders)
    for args, message in ((["--query", "SELECT trial_id FROM trials WHERE seed < 0"], "picked no trial"),
                          (["--query", "SELECT seed FROM trials"], "no trial_id column"),
                          (["no/such/trial"], "no trial 'no/such/trial'")):
        r = export(*args, "--out", str(tmp_path / "bad"))
        assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert not (tmp_path / "bad").exists()


def test_posturography_has_a_row_per_trial_a_view_and_paired_comparisons(study):
    con = duckdb.connect(str(study / "results/hbc.duckdb"), read_only=True)
    cwd = os.getcwd()
    os.chdir(study)
    try:
        rows = con.execute("SELECT p.trial_id, p.frames, p.cop_rms_ap, p.com_mean_velocity, t.duration FROM posturography p "
                           "JOIN trials t USING (trial_id) ORDER BY 1").fetchall()
    finally:
        os.chdir(cwd)
    assert len(rows) == 5
    for trial_id, frames, cop_rms, com_velocity, duration in rows:
        assert frames == round(duration / 0.002) + 1 and cop_rms > 0 and com_velocity > 0, trial_id  # tiny: settle 0
    paired = pl.read_csv(study / "results/tables/posturography_paired.csv")
    assert set(zip(paired["a"], paired["b"])) == {("injured", "healthy"), ("exo_on", "exo_off")}
    assert set(paired["pairs"]) == {1}  # one seed each: a difference, no interval
    summary = pl.read_csv(study / "results/tables/posturography_summary.csv")
    assert summary.filter(pl.col("condition") == "healthy")["n"].to_list() == [2] * 14
    r = subprocess.run([sys.executable, "-m", "hbc", "query", "--csv", "--results", str(study / "results"),
                        "SELECT count(*) AS n FROM posturography"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.split() == ["n", "5"], r.stderr


@pytest.mark.parametrize("condition", ["healthy", "injured", "exo_off", "exo_on"])
def test_shard_forces_belong_to_their_frames(study, condition):
    """Replayed with mj_forward (with the condition's muscles, pushes and exoskeleton torque),
    every frame's contact and muscle forces are the recorded ones."""
    check = force_mismatch(study / f"results/trials/condition={condition}/shard-0.parquet",
                           study / f"results/frames/condition={condition}/shard-0.parquet")
    assert check["frames"] > 20 and check["body_frames"] >= check["frames"]
    assert check["contact_share"] <= 0.01 and check["muscle_share"] <= 0.01, check
    assert check["foot_frames"] == 2 * check["frames"] and check["ground_reaction_share"] <= 0.01, check
    assert check["moment_share"] <= 0.01, check


def test_events_say_what_each_trial_was(study):
    events = pq.read_table(study / "results/tables/events.parquet").to_pylist()
    kinds = {e["condition"]: e["perturbation"] for e in events}
    assert kinds == {"healthy": "quiet", "injured": "quiet", "exo_off": "pushed", "exo_on": "pushed"}
    for column in ("contact_force_bw", "impact_velocity_z", "contact_com_vz", "onset_to_touch", "head_touched",
                   "pelvis_touch_time", "hand_touched", "fall_direction", "foot_slide", "stance_spread_change"):
        assert column in events[0]
    assert all(e["foot_slide"] >= 0 for e in events)
    trials = pq.read_table(study / "results/trials/condition=healthy/shard-0.parquet").to_pylist()
    assert all(t["foot_slip"] >= 0 and t["foot_step"] >= 0 and t["foot_steps"] >= 0 for t in trials)


def _edit_hbc(workdir, module, edit):
    """A copy of hbc in workdir (which `python -m snakemake` there imports first), with module edited."""
    import shutil

    dest = workdir / "hbc"
    if not dest.exists():
        shutil.copytree(ROOT / "hbc", dest, ignore=shutil.ignore_patterns("__pycache__"))
    path = dest / module
    path.write_text(edit(path.read_text()))


@pytest.mark.parametrize("module, edit, reruns", [
    # a change in what a trial does reruns every shard and everything after them
    ("trial/impacts.py", lambda s: s.replace("self.nonfoot[0] = False", "self.nonfoot[0] = bool(0)"), "shards"),
    # a change to the figures reruns the figure rules only
    ("analysis/figures.py", lambda s: s.replace("dpi=150", "dpi=151"), "figures"),
    # a comment or docstring reruns nothing
    ("trial/loop.py", lambda s: s.replace('"""One seeded trial', '"""A seeded trial') + "\n# note\n", "nothing"),
])
def test_a_change_to_hbc_reruns_the_stages_it_feeds(study, module, edit, reruns):
    hbc_copy = study / "hbc"
    try:
        _edit_hbc(study, module, lambda s: s)
        assert planned_jobs(study) == []  # the copy itself changes nothing
        _edit_hbc(study, module, edit)
        jobs = {r for r, _ in planned_jobs(study)}
    finally:
        import shutil

        shutil.rmtree(hbc_copy, ignore_errors=True)
    figure_rules = {"com_trajectories", "balance_region", "contact_sites", "rectus_femoris", "emg",
                    "exo_bo_figure", "push_test", "standing_duration", "sac_training", "stabilogram",
                    "claims"}  # the claims read the figures' per-trial tables
    if reruns == "shards":
        assert {"simulate_shard", "tune_exo", "evaluate_baseline", "events", "database"} <= jobs
    elif reruns == "figures":
        assert jobs - {"all"} == figure_rules
    else:
        assert jobs == set()


REFUSED = [
    ("COPY (SELECT 'x' AS a) TO 'results/trials/condition=healthy/shard-0.parquet' (FORMAT parquet)",
     "COPY is not a read"),
    ("ATTACH 'results/hbc.duckdb' AS h", "ATTACH is not a read"),
    ("CREATE OR REPLACE VIEW events AS SELECT 1", "CREATE is not a read"),
    ("INSTALL httpfs", "LOAD is not a read"),
    ("LOAD httpfs", "LOAD is not a read"),
    ("SET enable_external_access = true", "SET is not a read"),
    ("SELECT 1; COPY (SELECT 1) TO '/tmp/x.csv'", "one statement at a time"),
    ("SELECT * FROM read_csv('/etc/passwd')", "/etc/passwd"),
    ("SELECT * FROM read_parquet('{outside}')", "outside.parquet"),
]


@pytest.mark.parametrize("sql, message", REFUSED, ids=[m for _, m in REFUSED])
def test_query_refuses_writes_and_reads_outside_the_results(study, tmp_path, capsys, monkeypatch, sql, message):
    from hbc.cli import main

    outside = tmp_path / "outside.parquet"
    pq.write_table(pq.read_table(study / "results/trials/condition=healthy/shard-0.parquet"), outside)
    shard = study / "results/trials/condition=healthy/shard-0.parquet"
    before = shard.read_bytes()
    monkeypatch.chdir(study)
    assert main(["query", sql.format(outside=outside)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("hbc: error: query") and message in err, err
    assert shard.read_bytes() == before and not (study / "h.duckdb").exists()


def test_the_readme_queries_still_run(study, capsys, monkeypatch):
    from hbc.cli import main

    readme = (ROOT / "README.md").read_text()
    queries = re.findall(r'^hbc query (?:--csv )?"(.*)"$', readme, flags=re.M)
    assert len(queries) >= 4
    monkeypatch.chdir(study)
    for sql in queries + ["DESCRIBE events", "SHOW TABLES", "SUMMARIZE SELECT seed FROM trials",
                          "WITH t AS (SELECT * FROM trials) SELECT count(*) FROM t"]:
        assert main(["query", "--csv", sql]) == 0, (sql, capsys.readouterr().err)
    capsys.readouterr()


def test_the_claims_table_and_the_report(study, capsys, monkeypatch):
    from hbc.analysis.claims import COLUMNS, CONTRADICTED, INCONCLUSIVE, SUPPORTED
    from hbc.cli import main

    claims = pl.read_csv(study / "results/tables/claims.csv")
    assert tuple(claims.columns) == COLUMNS
    assert set(claims["claim_id"]) == set(range(1, 11))
    assert set(claims["verdict"]) <= {SUPPORTED, CONTRADICTED, INCONCLUSIVE}
    injury = claims.filter(pl.col("claim_id").is_in([6, 7]))
    assert injury["paired"].all()  # injured shares the healthy trials' seeds
    monkeypatch.chdir(study)
    assert main(["query", "--csv", "SELECT claim_id, verdict FROM claims ORDER BY claim_id"]) == 0
    assert capsys.readouterr().out.splitlines()[1].startswith("1,")
    r = snakemake(study, "--report", "results/report.html")
    html = (study / "results/report.html").read_text()
    assert r.returncode == 0 and "The claims table" in html
    for figure in ("contact_sites", "balance_region", "push_success", "standing_duration"):
        assert f"{figure}.png" in html


def test_nothing_to_do_after_a_run(study):
    assert planned_jobs(study) == []


def test_editing_one_condition_reruns_only_its_shards(study):
    factor = {"rectus_femoris.left": 0.5}
    with edited_config(study, lambda c: c["conditions"]["injured"]["muscle_force_scale"].update(factor)):
        jobs = planned_jobs(study)
    shards = [w for rule, w in jobs if rule == "simulate_shard"]
    assert shards == [{"condition": "injured", "shard": "0"}]
    assert [w for rule, w in jobs if rule == "muscle_means"] == shards  # its muscle table, no other
    assert {rule for rule, _ in jobs} == ANALYSIS_RULES | {"simulate_shard"}


def test_adding_trials_adds_shards_only(study):
    with edited_config(study, lambda c: c["conditions"]["healthy"].update(trials=3)):
        jobs = planned_jobs(study)
    assert [w for rule, w in jobs if rule == "simulate_shard"] == [{"condition": "healthy", "shard": "2"}]
    assert planned_jobs(study) == []  # back to the original config: nothing to redo


def test_a_study_setting_reruns_every_shard(study):
    with edited_config(study, lambda c: c["settings"]["planner"].update(particles=5)):
        jobs = planned_jobs(study)
    assert sorted((w["condition"], w["shard"]) for r, w in jobs if r == "simulate_shard") == [
        ("exo_off", "0"), ("exo_on", "0"), ("healthy", "0"), ("healthy", "1"), ("injured", "0")]
    assert "tune_exo" in {r for r, _ in jobs}  # the tuning trials use the same settings


def test_changing_the_exoskeleton_tuning_reruns_it_and_exo_on_only(study):
    with edited_config(study, lambda c: c["exoskeleton"]["bounds"].update(kp_e=[0, 150])):
        jobs = planned_jobs(study)
    assert [w for r, w in jobs if r == "simulate_shard"] == [{"condition": "exo_on", "shard": "0"}]
    assert {"tune_exo", "exo_bo_figure", "push_test"} <= {r for r, _ in jobs}


# the checks themselves are unit-tested in test_study_plan.py; these show the workflow runs them
@pytest.mark.parametrize("bad, message", [
    ("duration: -1", "duration=-1"),  # the schema checks types; hbc checks the range
    ("model: robot-dog", "unknown model or profile 'robot-dog'"),
    ("conditions: {pushed: {trials: 1, push: {times: [0.02], force: 10, duration: 0.01, body: wing}}}",
     "no body 'wing'"),
    ("conditions: {healthy: {trials: 1}, healthy: {trials: 2}}", "key 'healthy' given twice (line 1"),
    ("conditions: {p: {trials: 1, push: {times: [0.02], force: .nan, duration: 0.01}}}",
     "conditions.p.push.force=nan: must be a finite number in [0, 10000] N"),
    ("settings: {planner: {particles: 1000000000}}", "planner.particles=1000000000: must be an integer in [1, 1024]"),
    ("conditions: {1: {trials: 1}}", "bad condition name 1"),
])
def test_bad_config_fails_before_any_job(study, tmp_path, bad, message):
    extra = tmp_path / "bad.yaml"
    extra.write_text(bad + "\n")
    r = snakemake(study, "-n", "--configfile", str(extra), check=False)
    assert r.returncode != 0
    assert message in r.stdout + r.stderr


def test_a_truncated_shard_is_named_before_any_job_with_how_to_rebuild_it(study):
    shard = study / "results/frames/condition=injured/shard-0.parquet"
    data, stat = shard.read_bytes(), shard.stat()
    try:
        shard.write_bytes(data[: len(data) // 2])
        r = snakemake(study, "-n", check=False)
    finally:
        shard.write_bytes(data)
        os.utime(shard, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert r.returncode != 0
    out = r.stdout + r.stderr
    assert "damaged Parquet file results/frames/condition=injured/shard-0.parquet" in out
    # the command as this run was started, so that it rebuilds this study and no other
    assert ("rm results/frames/condition=injured/shard-0.parquet && snakemake --cores 2 --config "
            "study=config/tiny.yaml") in out
    assert planned_jobs(study) == []


def test_lint_and_format():
    r = subprocess.run([*SNAKEMAKE, "--lint"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0 and "Congratulations" in r.stdout + r.stderr, r.stdout + r.stderr
    files = [str(ROOT / "Snakefile"), *map(str, (ROOT / "workflow/rules").glob("*.smk"))]
    r = subprocess.run([sys.executable, "-m", "snakefmt", "--check", *files], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_jobs_ask_for_what_hbc_resources_computes(tmp_path):
    from hbc.core.config import effective_config
    from hbc.study import job_resources as resources

    from workflow_util import copy_workflow

    wd = copy_workflow(tmp_path / "wf")
    out = snakemake(wd, "-n", "--forceall").stdout
    blocks = {m.group(1): m.group(0) for m in re.finditer(r"rule (\w+):\n(?:    .*\n)+", out)}
    cfg = yaml.safe_load((wd / "config/tiny.yaml").read_text())
    settings = effective_config(None, cfg["settings"])
    shard = re.search(r"runtime=(\d+), mem_mb=(\d+)", blocks["simulate_shard"])
    assert int(shard.group(1)) == resources.runtime_minutes("myofullbody", settings, cfg["duration"])
    assert int(shard.group(2)) == resources.memory_mb("myofullbody", cfg["duration"])
    assert re.search(r"mem_mb=\d+.*runtime=\d+|runtime=\d+.*mem_mb=\d+", blocks["events"])


def test_a_workflow_script_runs_by_hand_for_debugging(study):
    """python workflow/scripts/<rule>.py [wildcards] study=...: the job Snakemake would run, its log written."""
    events = study / "results/tables/events.csv"
    before, stat = events.read_text(), events.stat()
    log = study / "results/logs/events.log"
    log.unlink()
    try:
        events.unlink()
        r = subprocess.run([sys.executable, "workflow/scripts/events.py", "study=config/tiny.yaml"], cwd=study,
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        assert events.read_text() == before and log.exists()
    finally:
        os.utime(events, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    code = ("import json; from hbc.study.workflow_script import mock_job; "
            "j = mock_job('simulate_shard', ['condition=injured', 'shard=0', 'study=config/tiny.yaml']); "
            "print(json.dumps([list(j.params.seeds), j.output.trials, j.log[0]]))")
    r = subprocess.run([sys.executable, "-c", code], cwd=study, capture_output=True, text=True, timeout=300)
    seeds, trials, shard_log = json.loads(r.stdout.strip().splitlines()[-1])
    healthy = pl.read_parquet(study / "results/trials/condition=healthy/shard-0.parquet")["seed"].to_list()
    assert seeds == healthy  # injured shares the healthy seeds
    assert trials == str(study / "results/trials/condition=injured/shard-0.parquet")
    assert shard_log.endswith("results/logs/simulate_shard/injured/shard-0.log")
    assert planned_jobs(study) == []


def test_a_deleted_shard_is_simulated_again_with_everything_made_from_it(study):
    """Removed as a damaged shard's hint says, a shard is a target again: the next run
    simulates it and remakes the tables, and until then `hbc query` refuses the folder, with
    a command that rebuilds it as printed."""
    shard = study / "results/trials/condition=injured/shard-0.parquet"
    copy = study / "injured-before.parquet"
    copy.write_bytes(shard.read_bytes())
    shard.unlink()
    query = [sys.executable, "-m", "hbc", "query", "--csv", "--results", str(study / "results"),
             "SELECT count(*) AS n FROM trials"]
    r = subprocess.run(query, capture_output=True, text=True)
    err = r.stderr.strip()
    assert r.returncode == 2 and len(err.splitlines()) == 1, err
    assert "1 shard file missing (trials/condition=injured/shard-0.parquet)" in err
    partial = subprocess.run([*query, "--partial"], capture_output=True, text=True)
    assert partial.returncode == 0 and partial.stdout.split() == ["n", "4"]
    assert "missing (trials/condition=injured/shard-0.parquet)" in partial.stderr
    jobs = planned_jobs(study)
    assert ("simulate_shard", {"condition": "injured", "shard": "0"}) in jobs
    assert {"events", "database", "muscle_means", "claims"} <= {rule for rule, _ in jobs}
    command = re.search(r"Rebuild it: (.*) \(or read", err).group(1)
    assert command == "snakemake --cores 2 --config study=config/tiny.yaml"
    args = shlex.split(command)
    rebuilt = subprocess.run([*SNAKEMAKE, *args[1:]], cwd=study, capture_output=True, text=True, timeout=600)
    assert rebuilt.returncode == 0, rebuilt.stderr[-2000:]
    assert planned_jobs(study) == []
    assert_same_records(copy, shard)
    copy.unlink()
    assert subprocess.run(query, capture_output=True, text=True).stdout.split() == ["n", "5"]
    assert len(pl.read_csv(study / "results/tables/events.csv")) == 5
