"""Nothing silently missing or damaged: a results folder is read only as its study plan lists
it, a changed file is checked again whatever its metadata says, and every number is finite and
in its range before any compute (one line, exit 2, nothing written)."""

import errno
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

from hbc.cli import main
from hbc.core.errors import ConfigError, HbcError
from hbc.records import database, manifest, tables

ROOT = Path(__file__).resolve().parents[1]


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def _shard(results: Path, kind: str, condition: str, k: int, key: str, rows: int = 3) -> str:
    rel = f"{kind}/condition={condition}/shard-{k}.parquet"
    ids = [f"{condition}/{k}/{i}" for i in range(rows)]
    table = (tables.trial_table([{"trial_id": t, "seed": i} for i, t in enumerate(ids)]) if kind == "trials"
             else pa.table({"trial_id": [ids[i % rows] for i in range(30_000)],  # pages a byte can hit
                            "com_z": np.random.default_rng(k).normal(size=30_000)}))
    tables.write_parquet(results / rel, tables.with_metadata(table, {"shard_key": key}))
    return rel


def _results(tmp_path: Path, conditions=("healthy", "injured")) -> Path:
    """A results folder of trials and frames shards with the study plan they were made for."""
    results = tmp_path / "results"
    files = {}
    for c in conditions:
        for kind in ("trials", "frames"):
            files[_shard(results, kind, c, 0, f"key-{c}")] = {"shard_key": f"key-{c}"}
    manifest.write_plan(results / manifest.PLAN_FILE, files, "snakemake --cores 2 --config study=config/tiny.yaml")
    return results


def test_a_results_folder_is_read_as_its_plan_lists_it(tmp_path, capsys):
    results = _results(tmp_path)
    assert database.connect_results(results).sql("SELECT count(*) FROM trials").fetchall() == [(6,)]
    assert database.connect_results(results).sql("SELECT count(*) FROM frames").fetchall() == [(60_000,)]
    (results / "trials/condition=injured/shard-0.parquet").unlink()
    with pytest.raises(HbcError) as e:
        database.connect_results(results)
    message = str(e.value)
    assert "1 shard file missing (trials/condition=injured/shard-0.parquet)" in message
    assert "Rebuild it: snakemake --cores 2 --config study=config/tiny.yaml" in message and "\n" not in message
    con = database.connect_results(results, partial=True)  # what is there, with what is not named
    assert con.sql("SELECT count(*) FROM trials").fetchall() == [(3,)]
    assert "missing (trials/condition=injured/shard-0.parquet)" in capsys.readouterr().err


def test_extra_and_stale_shards_are_refused(tmp_path):
    results = _results(tmp_path)
    _shard(results, "trials", "removed", 0, "key-removed")  # a condition the config no longer has
    with pytest.raises(HbcError, match=r"1 shard file not in the plan \(trials/condition=removed/shard-0"):
        database.connect_results(results)
    (results / "trials/condition=removed/shard-0.parquet").unlink()
    _shard(results, "frames", "healthy", 0, "made-by-another-config")
    with pytest.raises(HbcError, match=r"from another config or code \(frames/condition=healthy/shard-0"):
        database.connect_results(results)


def test_a_truncated_shard_is_named_and_left_out_of_a_partial_read(tmp_path):
    results = _results(tmp_path)
    shard = results / "trials/condition=injured/shard-0.parquet"
    shard.write_bytes(shard.read_bytes()[:-100])
    with pytest.raises(HbcError, match=r"1 shard file unreadable \(trials/condition=injured/shard-0.parquet\)"):
        database.connect_results(results)
    assert database.connect_results(results, partial=True).sql("SELECT count(*) FROM trials").fetchall() == [(3,)]


def test_a_folder_without_its_plan_is_refused_unless_partial(tmp_path):
    results = _results(tmp_path)
    (results / manifest.PLAN_FILE).unlink()
    with pytest.raises(HbcError, match="no study plan"):
        database.connect_results(results)
    assert database.connect_results(results, partial=True).sql("SELECT count(*) FROM trials").fetchall() == [(6,)]


def test_a_damaged_shard_hint_is_the_command_of_its_study(tmp_path):
    results = _results(tmp_path)
    assert manifest.rebuild_hint(results / "frames/condition=healthy/shard-0.parquet") == (
        f"rm {results}/frames/condition=healthy/shard-0.parquet && snakemake --cores 2 --config study=config/tiny.yaml")
    assert manifest.command_for(tmp_path / "elsewhere.parquet") == "snakemake --cores 2"


def test_the_hint_names_the_options_the_run_was_started_with():
    from hbc.study.plan import run_command

    assert run_command() == "snakemake --cores 2"
    assert run_command([Path.cwd() / "my changes.yaml"], {"study": "config/tiny.yaml", "model_path": "/m/x.xml"}) == (
        "snakemake --cores 2 --configfile 'my changes.yaml' --config study=config/tiny.yaml model_path=/m/x.xml")


def _flip_a_byte_keeping_the_mtime(path: Path) -> None:
    stat = path.stat()
    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0x10
    path.write_bytes(bytes(data))
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # as `touch -r` would


def test_a_flipped_byte_with_its_size_and_mtime_restored_is_found(tmp_path):
    path = tmp_path / "frames.parquet"
    tables.write_parquet(path, pa.table({"x": np.random.default_rng(0).normal(size=50_000)}))
    tables.verify_parquet([path], remember=True)
    size, mtime = path.stat().st_size, path.stat().st_mtime_ns
    time.sleep(0.01)  # a later inode change time
    _flip_a_byte_keeping_the_mtime(path)
    assert (path.stat().st_size, path.stat().st_mtime_ns) == (size, mtime)
    with pytest.raises(HbcError, match="damaged Parquet file"):
        tables.verify_parquet([path], remember=True)


def test_a_query_verifies_the_files_it_reads(tmp_path, capsys):
    results = _results(tmp_path)
    _flip_a_byte_keeping_the_mtime(results / "frames/condition=healthy/shard-0.parquet")
    code = main(["query", "--results", str(results), "SELECT count(*) FROM frames"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "damaged Parquet file" in err and "&& snakemake --cores 2 --config study=config/tiny.yaml" in err
    assert main(["query", "--results", str(results), "SELECT count(*) FROM trials"]) == 0  # frames not read


def test_the_kinds_a_query_reads():
    assert database.referenced_kinds("SELECT * FROM events") == {"trials"}
    assert database.referenced_kinds("SELECT f.com_z FROM frames f JOIN trials t USING (trial_id)") == {
        "trials", "frames"}
    assert database.referenced_kinds("WITH m AS (SELECT * FROM muscle_means) SELECT 1 FROM m") == {"muscles"}
    assert database.referenced_kinds("SELECT 1") == set()


QUERY_REFUSED = [
    ("SELECT * FROM duckdb_settings()", "duckdb_settings() is not available here"),
    ("SELECT * FROM system.main.duckdb_settings()", "duckdb_settings() is not available here"),
    ("SELECT current_setting('allowed_directories')", "current_setting() is not available here"),
    ("SELECT * FROM read_csv('{tmp}/.tmp/secret.csv')", "disabled by configuration"),
    ("SELECT * FROM read_csv('../.tmp/secret.csv')", "disabled by configuration"),
    ("SELECT * FROM glob('../**')", "disabled by configuration"),
    ("PIVOT trials ON seed USING count(*)", "a PIVOT must name its values here, e.g. PIVOT trials ON outcome IN"),
]


@pytest.mark.parametrize("sql, message", QUERY_REFUSED, ids=[s for s, _ in QUERY_REFUSED])
def test_the_query_sandbox_reads_nothing_outside_and_shows_no_path(tmp_path, capsys, monkeypatch, sql, message):
    _results(tmp_path)
    (tmp_path / ".tmp").mkdir()  # DuckDB's temp folder in the working directory, which it used to allow
    (tmp_path / ".tmp/secret.csv").write_text("a\n1\n")
    monkeypatch.chdir(tmp_path)
    assert main(["query", "--results", "results", sql.format(tmp=tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err


def test_the_query_sandbox_shows_relative_paths_only(tmp_path, capsys):
    results = _results(tmp_path)
    assert main(["query", "--csv", "--results", str(results),
                 "SELECT sql FROM duckdb_views() WHERE NOT internal"]) == 0
    out = capsys.readouterr().out
    assert "trials/condition=healthy/shard-0.parquet" in out and str(tmp_path) not in out
    assert main(["query", "--csv", "--results", str(results), "PIVOT (SELECT seed FROM trials) ON seed IN (0, 1) USING count(*)"]) == 0
    assert capsys.readouterr().out.splitlines() == ["0,1", "2,2"]


def test_a_query_stops_at_its_timeout_and_its_memory_limit(tmp_path, capsys):
    results = _results(tmp_path)
    start = time.perf_counter()
    endless = "SELECT count(*) FROM range(1000000000000) a"
    assert main(["query", "--timeout", "0.5", "--results", str(results), endless]) == 2
    assert time.perf_counter() - start < 10
    assert "query stopped after 0.5 s" in capsys.readouterr().err
    assert main(["query", "--memory-limit", "100", "--results", str(results),
                 "SELECT list(range) FROM range(100000000)"]) == 2
    assert "needs more than --memory-limit 100 MB" in capsys.readouterr().err


def test_ctrl_c_stops_a_query_at_once(tmp_path):
    import signal
    import subprocess
    import sys

    results = _results(tmp_path)
    p = subprocess.Popen([sys.executable, "-m", "hbc", "query", "--results", str(results),
                          "SELECT count(*) FROM range(1000000000000) a"], stderr=subprocess.PIPE, text=True)
    time.sleep(2.5)  # the interpreter up and DuckDB counting
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130 and time.perf_counter() - sent < 3, err
    assert err.strip().splitlines()[-1] == "hbc: interrupted, no output written"


BAD_PUSHES = [
    ({"times": [float("nan")], "force": 100, "duration": 0.2}, "times=nan"),
    ({"times": [1.0], "force": float("nan"), "duration": 0.2}, "force=nan"),
    ({"times": [1.0], "force": float("inf"), "duration": 0.2}, "force=inf"),
    ({"times": [1.0], "force": 100, "duration": float("nan")}, "duration=nan"),
    ({"times": [float("inf")], "force": 100, "duration": 0.2}, "times=inf"),
    ({"times": [1.0], "force": 1e9, "duration": 0.2}, "force=1000000000.0: must be a finite number in [0, 10000] N"),
    ({"times": [], "force": 100, "duration": 0.2}, "at least one"),
]


@pytest.mark.parametrize("push, message", BAD_PUSHES, ids=[m[:20] for _, m in BAD_PUSHES])
def test_a_push_that_is_not_a_finite_number_in_range_is_refused(push, message):
    from hbc.model.condition import Condition

    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("(", r"\(")):
        Condition.from_spec("pushed", {"push": push})


def _study(**changes):
    import yaml

    config = yaml.safe_load((ROOT / "config/tiny.yaml").read_text())
    config.setdefault("analysis", {}).setdefault("settle_time", 0.5)
    for key, value in changes.items():
        node = config
        *path, last = key.split(".")
        for part in path:
            node = node[part]
        node[last] = value
    return config


BAD_STUDIES = [
    ({"settings.planner.particles": 10**9}, "planner.particles=1000000000: must be an integer in [1, 1024]"),
    ({"settings.planner.horizon": 1e8}, "planner.horizon=100000000.0"),
    ({"settings.planner.iterations": 10**6}, "planner.iterations=1000000"),
    ({"settings.planner.threads": 100_000}, "planner.threads=100000: must be 0 (all cores) to this machine's"),
    ({"conditions.healthy.trials": 10**9}, "conditions.healthy.trials=1000000000"),
    ({"conditions.healthy.duration": 1e7}, "conditions.healthy.duration=10000000.0"),
    ({"conditions.exo_off.push": {"times": [0.02], "force": float("nan"), "duration": 0.02}},
     "conditions.exo_off.push.force=nan"),
    ({"threads_per_trial": 10**8}, "threads_per_trial=100000000"),
    ({"exoskeleton.tuning.workers": 10**6}, "exoskeleton.tuning.workers=1000000"),
    ({"analysis.settle_time": float("nan")}, "analysis.settle_time=nan"),
    ({"baselines.sac": {"timesteps": 10**12}}, "baselines.sac.timesteps=1000000000000"),
    ({"baselines.sac": {"learning_rate": float("nan")}}, "baselines.sac.learning_rate=nan"),
    ({"baselines.sac": {"buffer_size": 10**9}}, "baselines.sac.buffer_size=1000000000"),
    ({"baselines.sac": {"net_arch": [10**6]}}, "baselines.sac.net_arch=1000000"),
    ({"baselines.dynsyn": {"seconds": 1e9}}, "baselines.dynsyn.seconds=1000000000.0"),
    ({"exoskeleton.device": {"torque_limit": float("inf")}}, "exoskeleton.device.torque_limit=inf"),
    ({"conditions.exo_on.exo": {"kp_e": float("nan")}}, "conditions.exo_on.exo.kp_e=nan"),
    # bounds the schema once held, checked where the values are read (the schema checks types)
    ({"conditions.healthy.trials": -1}, "conditions.healthy.trials=-1"),
    ({"conditions.injured.muscle_force_scale": {"rectus_femoris.left": -0.5}},
     "conditions.injured.muscle_force_scale.rectus_femoris.left=-0.5"),
    ({"conditions.exo_off.push": {"times": [-1.0], "force": 100.0, "duration": 0.02}}, "conditions.exo_off.push"),
    ({"base_seed": -3}, "base_seed=-3"),
    ({"trials_per_shard": 0}, "trials_per_shard=0"),
    ({"baselines.trials": 0}, "baselines.trials=0"),
    ({"exoskeleton.tuning.trials": 0}, "exoskeleton.tuning.trials=0"),
    ({"exoskeleton.tuning.seed": -1}, "exoskeleton.tuning.seed=-1"),
    ({"analysis.com_examples": -1}, "analysis.com_examples=-1"),
    ({"analysis.balance_region_mass": 1.5}, "analysis.balance_region_mass=1.5"),
]


@pytest.mark.parametrize("changes, message", BAD_STUDIES, ids=[m[:30] for _, m in BAD_STUDIES])
def test_a_study_config_out_of_range_is_refused_before_any_job(changes, message, monkeypatch):
    from hbc.study.plan import StudyPlan

    monkeypatch.chdir(ROOT)
    with pytest.raises(ConfigError) as e:
        StudyPlan(_study(**changes))
    assert message in str(e.value) and "\n" not in str(e.value)


def test_condition_names_yaml_reads_as_numbers_or_booleans_are_refused(monkeypatch):
    from hbc.study.plan import StudyPlan

    monkeypatch.chdir(ROOT)
    for name in (1, True):
        config = _study()
        config["conditions"] = {name: {"trials": 1}, **config["conditions"]}
        with pytest.raises(ConfigError, match=f"bad condition name {name!r}: .*quote it in YAML: '{str(name).lower()}':"):
            StudyPlan(config)


def test_a_study_whose_frames_would_not_fit_on_the_disk_is_refused(monkeypatch):
    import shutil

    from hbc.study.plan import StudyPlan

    monkeypatch.chdir(ROOT)
    StudyPlan(_study())
    monkeypatch.setattr(shutil, "disk_usage", lambda path: shutil._ntuple_diskusage(10**9, 10**9, 10**5))
    with pytest.raises(HbcError, match=r"the study would write about 0\.5 GB of frames; .* has 0\.0 GB free"):
        StudyPlan(_study(**{"conditions.healthy.trials": 5000}))


BAD_CLI = [
    (["simulate", "--set", "planner.particles=100000000"], "planner.particles=100000000"),
    (["simulate", "--set", "planner.horizon=1e8"], "planner.horizon=100000000.0: must be a finite number in (0, 5] s"),
    (["simulate", "--set", "planner.threads=100000"], "planner.threads=100000"),
    (["simulate", "--duration", "1e8"], "--duration 100000000.0"),
    (["simulate", "--controller", "sac", "--policy", "{tmp}/no-such-policy.zip"], "no such file"),
    (["render", "t.parquet", "--out", "x.mp4", "--fps", "1e8"], "--fps 100000000.0"),
    (["render", "t.parquet", "--out", "x.png", "--time", "nan"], "--time nan"),
    (["render", "t.parquet", "--out", "x.png", "--height", "100000"], "--height 100000"),
    (["query", "--timeout", "nan", "SELECT 1"], "--timeout nan"),
    (["query", "--timeout", "0", "SELECT 1"], "--timeout 0.0"),
    (["query", "--memory-limit", "1", "SELECT 1"], "--memory-limit 1"),
]


@pytest.mark.parametrize("args, message", BAD_CLI, ids=[" ".join(a)[:40] for a, _ in BAD_CLI])
def test_bad_cli_numbers_are_one_line_before_any_compute(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    args = [a.format(tmp=tmp_path) for a in args]
    start = time.perf_counter()
    extra = ["--quiet", "--out", "t.parquet"] if args[0] == "simulate" else []
    assert main([*args, *extra]) == 2
    assert time.perf_counter() - start < 10
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    assert _files(tmp_path) == set()


def test_a_full_disk_is_one_line_and_the_old_files_stay(tmp_path, capsys, monkeypatch):
    out = tmp_path / "t.parquet"
    args = ["simulate", "--quiet", "--seed", "1", "--duration", "0.05", "--out", str(out),
            "--set", "planner.particles=2", "--set", "planner.top_k=1", "--set", "planner.horizon=0.012"]
    assert main(args) == 0
    before = {p: p.read_bytes() for p in tmp_path.iterdir()}

    def full(*a, **k):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    import pyarrow.parquet as pq

    monkeypatch.setattr(pq, "write_table", full)
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.splitlines() == [err] and "No space left on device" in err and "nothing was written" in err
    assert {p: p.read_bytes() for p in tmp_path.iterdir()} == before  # no temporary file either


def test_training_leaves_no_folder_in_the_temp_folder(tmp_path, monkeypatch):
    from hbc.baselines.sac_settings import SacSettings
    from hbc.baselines.training import train_sac
    from hbc.study.baselines import evaluate
    from hbc.trial.setup import prepare

    temp = tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    settings = SacSettings(timesteps=30, learning_starts=10, batch_size=8, episode_seconds=0.05)
    train_sac(prepare("myofullbody"), settings, tmp_path / "sac.zip", tmp_path / "curve.csv")
    evaluate("sac", "myofullbody", None, [3], 0.06, None, tmp_path / "sac.parquet", policy=tmp_path / "sac.zip",
             sac_settings=settings)
    assert [p.name for p in temp.iterdir() if p.name.startswith("SB3")] == []  # torch keeps its own cache there


def test_the_plan_file_is_json_without_nan(tmp_path):
    from hbc.study.plan import _json

    with pytest.raises(ValueError):
        _json({"push": {"force": float("nan")}})
    manifest.write_plan(tmp_path / "plan.json", {"trials/condition=a/shard-0.parquet": {"shard_key": "k"}}, "c")
    assert json.loads((tmp_path / "plan.json").read_text())["command"] == "c"


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["push_curve"].update(trials=0), "push_curve.trials=0"),
    (lambda c: c["push_curve"]["levels"][0].update(force=0.0), "push_curve.levels[0].force=0.0"),
])
def test_a_push_curve_out_of_range_is_refused_before_any_job(edit, message, monkeypatch):
    import yaml

    from hbc.study.plan import StudyPlan

    monkeypatch.chdir(ROOT)
    config = yaml.safe_load((ROOT / "config/tiny_curve.yaml").read_text())
    edit(config)
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        StudyPlan(config)
