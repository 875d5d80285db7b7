"""hbc export: a trial's OpenSim files read back with the opensim package and its C3D file
with ezc3d give the recorded values; bad requests write nothing."""

import numpy as np
import opensim
import pyarrow.parquet as pq
import pytest

from hbc.analysis.export import LabFrame
from hbc.cli import main
from hbc.records.tables import file_metadata

FAST = ["--set", "planner.particles=4", "--set", "planner.horizon=0.02", "--set", "planner.top_k=2",
        "--set", "planner.execution=0.02"]


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("export")
    out = folder / "trial.parquet"
    assert main(["simulate", "--quiet", "--seed", "4", "--duration", "0.3", "--out", str(out), *FAST]) == 0
    assert main(["export", str(out), "--out", str(folder / "exported")]) == 0
    frames = pq.read_table(folder / "trial.frames.parquet").to_pylist()
    frames = frames[:-1] if frames[-1]["time"] - frames[-2]["time"] < 0.5 * (frames[1]["time"] - frames[0]["time"]) \
        else frames
    return folder / "exported" / "myofullbody_healthy_4", frames, file_metadata(folder / "trial.frames.parquet")


def _read(path):
    table = opensim.TimeSeriesTable(str(path))
    labels = list(table.getColumnLabels())
    values = np.array([[table.getRowAtIndex(i)[j] for j in range(len(labels))] for i in range(table.getNumRows())])
    return np.array(table.getIndependentColumn()), labels, values


def test_opensim_files_read_back_as_recorded(exported):
    folder, frames, meta = exported
    times, labels, coordinates = _read(folder / "coordinates.mot")
    assert np.allclose(times, [f["time"] for f in frames]) and len(times) > 100
    knee = meta["qpos_address"][meta["qpos_joints"].index("knee_angle_r")]
    assert np.allclose(coordinates[:, labels.index("knee_angle_r")], np.degrees([f["qpos"][knee] for f in frames]))
    assert {"root_tx", "root_ty", "root_rz"} <= set(labels)
    lab = LabFrame(meta["forward"])
    height = coordinates[:, labels.index("root_ty")]  # y up
    assert np.allclose(height, [f["qpos"][2] for f in frames])

    _, muscles, activation = _read(folder / "activations.sto")
    assert muscles == meta["muscles"]
    assert np.allclose(activation, [f["activation"] for f in frames])
    _, _, excitation = _read(folder / "excitations.sto")
    assert np.allclose(excitation, np.array([f["excitation"] for f in frames], float))
    _, _, force = _read(folder / "muscle_forces.sto")
    assert np.allclose(force, -np.array([f["muscle_force"] for f in frames]))  # tension positive
    assert force.max() > 1.0

    dof = meta["dof_address"][meta["qpos_joints"].index("knee_angle_r")]
    for name, column in (("inverse_dynamics.sto", "joint_moment_net"), ("muscle_moments.sto", "joint_moment_muscle")):
        _, labels, moments = _read(folder / name)
        assert "knee_angle_r_moment" in labels and not any(label.startswith("root") for label in labels)
        assert np.allclose(moments[:, labels.index("knee_angle_r_moment")],
                           np.array([f[column][dof] for f in frames], float)), name

    _, labels, grf = _read(folder / "grf.mot")
    right_fz = np.array([f["right_fz"] for f in frames])
    assert np.allclose(grf[:, labels.index("r_ground_force_vy")], right_fz, atol=1e-3)  # OpenSim's y is up
    forward = np.array([[f["right_fx"], f["right_fy"], 0.0] for f in frames]) @ lab.rows[0]
    assert np.allclose(grf[:, labels.index("r_ground_force_vx")], forward, atol=1e-3)
    loaded = right_fz > 20
    assert loaded.any()
    cop = lab.vectors(np.array([[f["right_cop_x"], f["right_cop_y"], 0.0] for f in frames])[loaded])
    assert np.allclose(grf[loaded][:, [labels.index(f"r_ground_force_p{a}") for a in "xyz"]], cop, atol=1e-5)

    loads = opensim.ExternalLoads(str(folder / "external_loads.xml"), True)
    assert loads.getDataFileName() == "grf.mot" and loads.getSize() == 2
    right = loads.get(0)
    assert (right.get_applied_to_body(), right.get_force_identifier()) == ("calcn_r", "r_ground_force_v")


def test_c3d_reads_back_as_recorded(exported):
    import ezc3d

    folder, frames, meta = exported
    c3d = ezc3d.c3d(str(folder / "trial.c3d"))
    assert c3d["parameters"]["POINT"]["RATE"]["value"][0] == pytest.approx(500.0)
    labels = c3d["parameters"]["POINT"]["LABELS"]["value"]
    points = c3d["data"]["points"]
    assert points.shape[2] == len(frames)
    com = np.array([[f["com_x"], f["com_y"], f["com_z"]] for f in frames]) * 1000
    assert np.allclose(points[:3, labels.index("CoM")].T, com, atol=0.01)
    heel = np.array([f["support_points"][:3] for f in frames]) * 1000
    assert np.allclose(points[:3, labels.index(meta["support_points"][0])].T, heel, atol=0.01)
    assert "pelvis" in labels
    analogs = c3d["data"]["analogs"][0]
    channels = c3d["parameters"]["ANALOG"]["LABELS"]["value"]
    assert np.allclose(analogs[channels.index("right_fz")], [f["right_fz"] for f in frames], rtol=1e-5, atol=1e-3)
    assert np.allclose(analogs[channels.index("both_fz")], [f["fz"] for f in frames], rtol=1e-5, atol=1e-3)


@pytest.mark.parametrize("args, message", [
    (["--out", "{tmp}/x"], "name trials"),
    (["{tmp}/missing.parquet", "--out", "{tmp}/x"], "no such file"),
    (["nosuch", "--results", "{tmp}/empty", "--out", "{tmp}/x"], "no trials shards"),
    (["{trial}", "--out", "{trial}"], "it is a file"),
    (["{tmp}/lonely.parquet", "--out", "{tmp}/x"], "no frames file beside it"),
])
def test_bad_requests_say_why_and_write_nothing(exported, tmp_path, capsys, args, message):
    trial = exported[0].parent.parent / "trial.parquet"
    (tmp_path / "lonely.parquet").write_bytes(trial.read_bytes())
    args = [a.format(tmp=tmp_path, trial=trial) for a in args]
    assert main(["export", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "x").exists()
