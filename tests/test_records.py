import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from hbc.core.errors import HbcError
from hbc.records import tables
from hbc.trial.frames import Frames


def _frames(n=3, nq=4, nm=2):
    f = Frames()
    for i in range(n):
        f.time.append(i * 0.002)
        f.com.append(np.array([0.0, 0.1 * i, 0.9]))
        f.com_velocity.append(np.array([0.01, 0.0]))
        f.support_centroid.append(np.array([0.0, 0.1]))
        f.com_inside.append(i < 2)
        f.support_points.append(np.zeros((4, 3)))
        f.points_in_contact.append(np.array([True, True, False, True]))
        f.qpos.append(np.arange(nq) + i)
        f.qvel.append(np.zeros(nq))
        f.muscle_force.append(np.full(nm, -10.0, np.float32))
        f.activation.append(np.full(nm, 0.2, np.float32))
        f.excitation.append(np.full(nm, 0.3, np.float32))
        f.joint_moment_muscle.append(np.full(nq - 1, 12.5 + i, np.float32))
        f.joint_moment_net.append(np.full(nq - 1, -40.25, np.float32))
        f.contacts.append([{"body": "calcn_r", "part": "foot", "force": 400.0, "pos": [0.0, 0.1, 0.0]}] * (i + 1))
        f.plan_cost.append(1.5)
        f.cost.append(2.0 + i)
        f.exo_torque.append(np.array([1.0, -1.0], np.float32))
        f.exo_power.append(np.array([0.5, 0.0], np.float32))
        f.ground_reaction.append(np.arange(18.0).reshape(3, 6) + i)
    return f


def test_frames_round_trip_through_parquet(tmp_path):
    table = tables.with_metadata(tables.frames_table("m/healthy/1", _frames()), {"muscles": ["a", "b"]})
    path = tmp_path / "t.frames.parquet"
    tables.write_parquet(path, table)
    back = tables.read_table(path)
    assert back.schema.equals(tables.FRAME_SCHEMA, check_metadata=False)
    assert tables.metadata(back)["muscles"] == ["a", "b"]
    rows = back.to_pylist()
    assert [r["com_inside"] for r in rows] == [True, True, False]
    assert rows[2]["qpos"] == [2.0, 3.0, 4.0, 5.0]
    assert len(rows[2]["contacts"]) == 3 and rows[2]["contacts"][0]["part"] == "foot"
    assert rows[1]["com_y"] == pytest.approx(0.1)
    assert rows[2]["cost"] == 4.0 and rows[0]["exo_torque"] == [1.0, -1.0]
    assert [rows[1][c] for c in tables.GROUND_REACTION_COLUMNS] == list(np.arange(18.0) + 1)
    assert rows[0]["right_fz"] == 2.0 and rows[0]["left_cop_x"] == 9.0 and rows[0]["tz"] == 17.0
    # 9 significant bits: 0.3 to 2**-9, 12.5, 14.5 and -40.25 exactly
    assert rows[2]["excitation"] == [pytest.approx(0.3, rel=2e-3)] * 2 and rows[2]["excitation"][0] != np.float32(0.3)
    assert rows[2]["joint_moment_muscle"] == [14.5] * 3 and rows[0]["joint_moment_net"] == [-40.25] * 3


def test_frames_without_an_exoskeleton_have_empty_exo_lists():
    f = _frames()
    f.exo_torque.clear()
    f.exo_power.clear()
    rows = tables.frames_table("m/healthy/1", f).to_pylist()
    assert all(r["exo_torque"] == [] and r["exo_power"] == [] for r in rows)


def test_trial_rows_follow_the_schema(tmp_path):
    row = {f.name: None for f in tables.TRIAL_SCHEMA}
    row.update(trial_id="x", model="myofullbody", condition="healthy", seed=3, outcome="stood")
    tables.write_parquet(tmp_path / "t.parquet", tables.trial_table([row]))
    back = pq.read_table(tmp_path / "t.parquet")
    assert back.schema.equals(tables.TRIAL_SCHEMA, check_metadata=False)
    assert back.to_pylist()[0]["seed"] == 3


def test_a_failed_write_leaves_no_file(tmp_path, monkeypatch):
    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(pq, "write_table", boom)
    with pytest.raises(KeyboardInterrupt):
        tables.write_parquet(tmp_path / "x.parquet", pa.table({"a": [1]}))
    assert list(tmp_path.iterdir()) == []


def test_unreadable_or_missing_file_is_named(tmp_path):
    bad = tmp_path / "broken.parquet"
    bad.write_bytes(b"not parquet at all")
    with pytest.raises(HbcError, match="broken.parquet"):
        tables.read_table(bad)
    with pytest.raises(HbcError, match="missing.parquet"):
        tables.read_table(tmp_path / "missing.parquet")


def test_frames_path():
    assert tables.frames_path("out/trial.parquet").name == "trial.frames.parquet"


def test_stored_frames_every_kth_and_the_last():
    f = _frames(n=12)
    table = tables.frames_table("m/healthy/1", f, every=5)
    assert table.column("frame").to_pylist() == [0, 5, 10, 11]
    assert table.column("time").to_pylist() == pytest.approx([0.0, 0.01, 0.02, 0.022])
    assert tables.frames_table("m/healthy/1", f).num_rows == 12


def test_stored_precision_of_the_frames(tmp_path):
    """qpos exact, qvel float32, muscle forces and activations to 2**-13 of their value."""
    f = _frames(n=2, nm=1000)
    rng = np.random.default_rng(0)
    forces = -rng.uniform(0.1, 2500.0, 1000)
    f.muscle_force[0] = forces.astype(np.float32)
    f.qpos[0] = np.pi * np.arange(4)
    path = tmp_path / "t.frames.parquet"
    tables.write_parquet(path, tables.frames_table("m/healthy/1", f))
    back = tables.read_table(path)
    assert back.schema.field("qvel").type == pa.list_(pa.float32())
    assert back.column("qpos").to_pylist()[0] == list(np.pi * np.arange(4))  # float64, bit for bit
    stored = np.array(back.column("muscle_force").to_pylist()[0])
    assert np.all(np.abs(stored - forces) <= 2**-13 * np.abs(forces) + 1e-3 * 2**-13)
    assert np.abs(stored - forces).max() > 0  # rounded, not kept whole
    meta = pq.ParquetFile(path).metadata.row_group(0)
    encodings = {meta.column(i).path_in_schema: meta.column(i).encodings for i in range(meta.num_columns)}
    assert "BYTE_STREAM_SPLIT" in encodings["muscle_force.list.element"]
    assert "BYTE_STREAM_SPLIT" in encodings["qpos.list.element"]
