"""Bad input is one line, exit 2, before any compute, leaving no file; outputs follow the umask;
writers do not delete each other's files; damaged Parquet files are named."""

import os
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import pyarrow as pa
import pytest

from hbc.cli import main
from hbc.core.errors import HbcError, ProfileError
from hbc.records import tables

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "hbc/model/profiles/myofullbody.yaml"


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def _config(tmp_path, name, content: bytes) -> str:
    path = tmp_path / name
    path.write_bytes(content)
    return str(path)


BAD_SIMULATE = [
    (["--duration", "nan"], "--duration nan"),
    (["--duration", "inf"], "--duration inf"),
    (["--duration", "0.01"], "settles onto the floor"),
    (["--set", "planner.horizon=.inf"], "planner.horizon=inf: must be a finite number"),
    (["--set", "frame_rate=.inf"], "frame_rate=inf: must be a finite number"),
    (["--set", "planner.execution=0.0125"], "planner.execution=0.0125: must be a whole number of steps"),
    (["--set", "planner.horizon=0.05"], "planner.horizon=0.05: must be a whole number of steps of planner.rollout_timestep"),
    (["--set", "planner.terminal_time=0.01"], "planner.terminal_time=0.01: must be a whole number of steps"),
    (["--set", "stop_after_fall=.nan"], "stop_after_fall=nan"),
    (["--seed", "-1"], "--seed -1"),
    (["--seed", "99999999999999999999"], "--seed 99999999999999999999"),
    (["--out", "{tmp}/afile/t.parquet"], "is a file"),
    (["--out", "{tmp}/adir"], "it is a folder"),
    (["--config", "{list}"], "expected a mapping at the top level, got a list"),
    (["--config", "{latin1}"], "is not UTF-8"),
    (["--config", "{broken}"], "not valid YAML at line 3, column 1"),
    (["--config", "{twice}"], "key 'planner' given twice (line 2"),
    (["--model", "ms-human-700", "--profile", str(PROFILE)], "is for 'myofullbody'"),
]


@pytest.mark.parametrize("args, message", BAD_SIMULATE, ids=[" ".join(a)[:40] for a, _ in BAD_SIMULATE])
def test_bad_simulate_input_is_one_line_before_any_compute(tmp_path, capsys, monkeypatch, args, message):
    (tmp_path / "afile").write_text("not a folder")
    (tmp_path / "adir").mkdir()
    names = {"tmp": str(tmp_path),
             "list": _config(tmp_path, "list.yaml", b"- planner\n- cost\n"),
             "latin1": _config(tmp_path, "latin1.yaml", "planner: {particles: 4}  # caf\xe9\n".encode("latin-1")),
             "broken": _config(tmp_path, "broken.yaml", b"planner:\n  particles: [4\n"),
             "twice": _config(tmp_path, "twice.yaml", b"planner: {particles: 4}\nplanner: {particles: 8}\n")}
    args = [a.format(**names) for a in args]
    monkeypatch.chdir(tmp_path)
    before = _files(tmp_path)
    start = time.perf_counter()
    code = main(["simulate", "--quiet", *(["--out", "t.parquet"] if "--out" not in args else []), *args])
    assert time.perf_counter() - start < 10
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and err.startswith("hbc: error:") and "Traceback" not in err
    assert message in err
    assert _files(tmp_path) == before


BAD_OTHER = [
    (["query", ""], "the SQL is empty"),
    (["query", "--max-rows", "-1", "SELECT 1"], "--max-rows -1"),
    (["render", "t.parquet", "--out", "x.mp4", "--fps", "0"], "--fps 0"),
    (["render", "t.parquet", "--out", "x.mp4", "--fps", "-5"], "--fps -5"),
    (["render", "t.parquet", "--out", "x.png", "--width", "0"], "--width 0"),
    (["bench", "--duration", "nan"], "--duration nan"),
]


@pytest.mark.parametrize("args, message", BAD_OTHER, ids=[" ".join(a)[:40] for a, _ in BAD_OTHER])
def test_bad_query_render_bench_input_is_one_line(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err
    assert _files(tmp_path) == set()


def test_outputs_follow_the_umask(tmp_path):
    for mask, mode in ((0o022, 0o644), (0o077, 0o600), (0o002, 0o664)):
        old = os.umask(mask)
        try:
            tables.write_parquet(tmp_path / f"t{mask}.parquet", pa.table({"a": [1]}))
            tables.atomic_write(tmp_path / f"f{mask}.txt", lambda tmp: Path(tmp).write_text("x"))
        finally:
            os.umask(old)
        for name in (f"t{mask}.parquet", f"f{mask}.txt"):
            assert (tmp_path / name).stat().st_mode & 0o777 == mode, (name, oct(mask))


WAITING_WRITER = """
import sys, time
from pathlib import Path
from hbc.records.tables import atomic_write
def write(tmp):
    Path(tmp).write_text("first")
    print("writing", flush=True)
    while not Path(sys.argv[2]).exists():
        time.sleep(0.05)
atomic_write(sys.argv[1], write)
print("done", flush=True)
"""


def test_two_writers_of_one_path_leave_each_other_alone(tmp_path):
    target, go = tmp_path / "shard.parquet", tmp_path / "go"
    p = subprocess.Popen([sys.executable, "-c", WAITING_WRITER, str(target), str(go)], stdout=subprocess.PIPE,
                         text=True)
    try:
        assert p.stdout.readline().strip() == "writing"
        tables.atomic_write(target, lambda tmp: Path(tmp).write_text("second"))
        assert target.read_text() == "second"
        assert len(list(tmp_path.glob(".shard.parquet.*.tmp"))) == 1  # the first writer's, still there
        go.touch()
        assert p.stdout.readline().strip() == "done" and p.wait(timeout=30) == 0
    finally:
        p.kill()
    assert target.read_text() == "first" and not list(tmp_path.glob(".*.tmp"))


def test_a_failed_pair_write_leaves_the_old_files(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    tables.atomic_writes([(a, lambda t: Path(t).write_text("a1")), (b, lambda t: Path(t).write_text("b1"))])

    def boom(tmp):
        raise OverflowError("too big")

    with pytest.raises(OverflowError):
        tables.atomic_writes([(a, lambda t: Path(t).write_text("a2")), (b, boom)])
    assert (a.read_text(), b.read_text()) == ("a1", "b1")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]


def _flip_a_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) // 3] ^= 0x10
    path.write_bytes(bytes(data))


def test_a_flipped_byte_is_found_and_the_file_named(tmp_path):
    path = tmp_path / "shard-0.parquet"
    tables.write_parquet(path, pa.table({"x": np.random.default_rng(0).normal(size=50_000)}))
    tables.verify_parquet([path])
    _flip_a_byte(path)
    with pytest.raises(HbcError, match=r"damaged Parquet file .*shard-0.parquet .*rebuild it: rm .*shard-0"):
        tables.verify_parquet([path], "rm {path} && snakemake --cores 2")
    with pytest.raises(HbcError, match="shard-0.parquet"):
        tables.read_table(path)


def test_the_workflow_reads_no_damaged_shard(tmp_path):
    from hbc.records import database

    trials, frames = tmp_path / "trials.parquet", tmp_path / "frames.parquet"
    tables.write_parquet(trials, tables.trial_table([{"trial_id": "a"}]))
    tables.write_parquet(frames, pa.table({"trial_id": ["a"] * 50_000, "x": np.random.default_rng(1).normal(size=50_000)}))
    database.connect([trials], [frames]).close()
    _flip_a_byte(frames)
    with pytest.raises(HbcError, match=r"damaged Parquet file .*frames.parquet .*rm .*frames.parquet && snakemake"):
        database.connect([trials], [frames])


def test_a_truncated_file_is_found_by_its_footer(tmp_path):
    path = tmp_path / "shard-1.parquet"
    tables.write_parquet(path, pa.table({"x": np.arange(1000.0)}))
    tables.check_footers([path, tmp_path / "not-yet-written.parquet"], "rm {path}")
    path.write_bytes(path.read_bytes()[:-100])
    with pytest.raises(HbcError, match=r"shard-1.parquet .*rebuild it: rm "):
        tables.check_footers([path], "rm {path}")


def _spec_with_world_geom(**geom):
    import musclemimic_models

    spec = mujoco.MjSpec.from_file(str(musclemimic_models.get_xml_path("myofullbody")))
    spec.worldbody.add_geom(**geom)
    return spec.compile()


def test_the_floor_is_what_the_feet_can_touch():
    from hbc.model.build import build
    from hbc.model.stance import ground_gap

    model, profile, _ = build("myofullbody")
    data = mujoco.MjData(model)
    data.qpos[:] = profile.q_ref
    mujoco.mj_kinematics(model, data)
    gap = ground_gap(model, data, profile.feet)
    # a decorative backdrop that cannot collide: a box just under the feet, as in a scene mesh
    backdrop = _spec_with_world_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[2, 2, 0.01], pos=[0, 0, -0.5],
                                     contype=0, conaffinity=0)
    d2 = mujoco.MjData(backdrop)
    d2.qpos[:] = profile.q_ref
    mujoco.mj_kinematics(backdrop, d2)
    assert ground_gap(backdrop, d2, profile.feet) == pytest.approx(gap, abs=1e-9)


def test_a_model_without_a_floor_the_feet_can_touch_is_an_error():
    from hbc.model.build import build
    from hbc.model.stance import ground_gap

    model, profile, _ = build("myofullbody")
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == 0:
            model.geom_contype[g] = model.geom_conaffinity[g] = 0
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    with pytest.raises(ProfileError, match="no floor"):
        ground_gap(model, data, profile.feet)


def test_head_equal_to_pelvis_is_refused():
    import yaml

    from hbc.model.build import load_model
    from hbc.model.profile import resolve

    raw = yaml.safe_load(PROFILE.read_text())
    raw["bodies"]["head"] = raw["bodies"]["pelvis"]
    with pytest.raises(ProfileError, match="bodies.head and bodies.pelvis are the same body"):
        resolve(raw, load_model("myofullbody"))


def test_a_profile_needs_no_model_key_with_a_model_path(tmp_path):
    import musclemimic_models
    import yaml

    from hbc.model.build import build

    raw = yaml.safe_load(PROFILE.read_text())
    del raw["model"]
    raw["name"] = "my-model"
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(HbcError, match="needs its MJCF file"):
        build(None, None, profile_path=str(path))
    model, profile, _ = build(None, musclemimic_models.get_xml_path("myofullbody"), profile_path=str(path))
    assert profile.name == "my-model" and model.nu > 400


def test_config_hash_ignores_the_thread_count():
    from hbc.core.config import config_from_dict

    one, many = config_from_dict({"planner": {"threads": 1}}), config_from_dict({"planner": {"threads": 0}})
    assert one.digest() == many.digest()
    assert config_from_dict({"planner": {"particles": 13}}).digest() != one.digest()


def test_a_summary_and_frames_of_different_runs_are_refused(tmp_path):
    import pyarrow.parquet as pq

    from hbc.analysis.render import load_trial

    out = tmp_path / "t.parquet"
    assert main(["simulate", "--quiet", "--seed", "1", "--duration", "0.05", "--out", str(out),
                 "--set", "planner.particles=2", "--set", "planner.top_k=1", "--set", "planner.horizon=0.012"]) == 0
    assert load_trial(str(out)).row["seed"] == 1
    assert pq.read_schema(out).metadata[b"hbc.record_id"] == pq.read_schema(tables.frames_path(out)).metadata[
        b"hbc.record_id"]
    # a run killed between its two renames: new frames beside the old summary
    frames = tables.read_table(tables.frames_path(out))
    tables.write_parquet(tables.frames_path(out), tables.with_metadata(frames, {"record_id": "another-run"}))
    with pytest.raises(HbcError, match="not from the same run"):
        load_trial(str(out))


def test_a_shard_checked_whole_is_not_read_again_until_it_changes(tmp_path, monkeypatch):
    from hbc.records import database

    trials, frames = tmp_path / "trials.parquet", tmp_path / "frames.parquet"
    tables.write_parquet(trials, tables.trial_table([{"trial_id": "a"}]))
    tables.write_parquet(frames, pa.table({"trial_id": ["a"] * 50_000, "x": np.random.default_rng(1).normal(size=50_000)}))
    database.connect([trials], [frames]).close()
    assert (tmp_path / ".frames.parquet.verified").is_file()
    import pyarrow.parquet as pq

    reads = []
    real = pq.ParquetFile
    monkeypatch.setattr(pq, "ParquetFile", lambda *a, **k: reads.append(a[0]) or real(*a, **k))
    database.connect([trials], [frames]).close()
    assert reads == []  # both marked, neither read whole again
    _flip_a_byte(frames)  # a changed file is read again, and its damage found
    with pytest.raises(HbcError, match="damaged Parquet file .*frames.parquet"):
        database.connect([trials], [frames])
