"""A recorded trial in the formats of the field's tools (`hbc export`, docs/data.md "Export").

OpenSim (written with the `opensim` package's TimeSeriesTable and STOFileAdapter, so its
tools read them): the joint coordinates (`coordinates.mot`, hinge angles in degrees), the
muscles' activations, excitations and forces (`.sto`), the joint moments of inverse dynamics
and of the muscles (`.sto`, as OpenSim's inverse dynamics names them), and the ground
reaction under each foot as an external-loads file (`grf.mot`) with its `external_loads.xml`.
C3D (`trial.c3d`, written with `ezc3d`): the support points, the CoM and every body's origin
as points, in mm, and each foot's force, centre of pressure and free moment as analog
channels at the frame rate.

OpenSim's ground frame is y up; the files are in a lab frame built from the model's own: x the
direction the model faces (its profile's `forward`), y up, z to its right. The C3D file keeps
MuJoCo's world axes (z up), as motion-capture labs do.
"""

from __future__ import annotations

import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from hbc.core.errors import HbcError
from hbc.model.build import build
from hbc.records.tables import (
    GROUND_REACTION_COLUMNS,
    atomic_writes,
    file_metadata,
    frames_path,
    list_matrix,
    read_table,
)

FORMATS = ("opensim", "c3d")
OPENSIM_FILES = ("coordinates.mot", "activations.sto", "excitations.sto", "muscle_forces.sto",
                 "inverse_dynamics.sto", "muscle_moments.sto", "grf.mot", "external_loads.xml")
C3D_FILE = "trial.c3d"
FRAME_COLUMNS = ["time", "qpos", "com_x", "com_y", "com_z", "support_points", "muscle_force", "activation",
                 "excitation", "joint_moment_muscle", "joint_moment_net", *GROUND_REACTION_COLUMNS]


@dataclass
class RecordedTrial:
    row: dict
    frames: dict  # column -> numpy array, one row per frame on the file's uniform time grid
    meta: dict  # the frames file's metadata: muscles, joints, support points, forward


def folder_name(trial_id: str) -> str:
    """A trial id as one folder name (ids hold slashes: model/condition/seed)."""
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", trial_id).strip("_") or "trial"


def _uniform(frames: dict) -> dict:
    """The frames on their uniform grid: the last one, recorded when the trial ended, is
    dropped when it falls between two grid times."""
    t = frames["time"]
    if len(t) > 2:
        step = float(np.median(np.diff(t)))
        on_grid = np.abs((t - t[0]) / step - np.round((t - t[0]) / step)) < 1e-6
        on_grid &= np.concatenate([[True], np.diff(t) > 0.5 * step])
        frames = {k: v[on_grid] for k, v in frames.items()}
    return frames


def _arrays(table, where) -> dict:
    import pyarrow as pa

    out = {}
    for name in FRAME_COLUMNS:
        column = table.column(name)
        if pa.types.is_list(column.type):
            out[name] = list_matrix(column, len(column[0]), f"{where}: {name} lists")
        else:
            out[name] = np.asarray(column.to_numpy(zero_copy_only=False), dtype=float)
    return out


def load_recorded(trial_id: str, trials_files, frames_files) -> RecordedTrial:
    """One trial's row and frames from the files that hold it (a study's shards or an
    `hbc simulate` output), their pages checked as they are read."""
    import pyarrow.compute as pc

    for trials_file, frames_file in zip(trials_files, frames_files):
        trials = read_table(trials_file)
        match = trials.filter(pc.equal(trials.column("trial_id"), trial_id))
        if match.num_rows:
            frames = read_table(frames_file)
            frames = frames.filter(pc.equal(frames.column("trial_id"), trial_id)).sort_by("frame")
            missing = [c for c in FRAME_COLUMNS if c not in frames.column_names]
            if missing:
                raise HbcError(f"trial {trial_id!r}: its frames ({frames_file}) have no {missing[0]} "
                               "(written by an older hbc: simulate it again)")
            if not frames.num_rows:
                raise HbcError(f"trial {trial_id!r} has no frames in {frames_file}")
            return RecordedTrial(match.to_pylist()[0], _uniform(_arrays(frames, frames_file)),
                                 file_metadata(frames_file))
    raise HbcError(f"no trial {trial_id!r}")


def simulate_output(path: Path) -> tuple[list, list]:
    """The trials and frames files of an `hbc simulate` output, checked to be one run's."""
    frames = frames_path(path)
    if not frames.is_file():
        raise HbcError(f"export: {path} has no frames file beside it ({frames.name})")
    ids = [file_metadata(p).get("record_id") for p in (path, frames)]
    if ids[0] != ids[1]:
        raise HbcError(f"{path} and {frames.name} are not from the same run (record ids {ids[0]} and "
                       f"{ids[1]}): simulate the trial again")
    return [path], [frames]


class LabFrame:
    """OpenSim's axes from the model's world: x forward, y up, z right."""

    def __init__(self, forward):
        f = np.array([forward[0], forward[1], 0.0])
        f /= np.linalg.norm(f)
        self.rows = np.array([f, [0.0, 0.0, 1.0], np.cross(f, [0.0, 0.0, 1.0])])

    def vectors(self, v: np.ndarray) -> np.ndarray:
        return np.asarray(v) @ self.rows.T


def coordinate_columns(meta: dict, qpos: np.ndarray, lab: LabFrame) -> tuple[list[str], np.ndarray]:
    """Every joint's coordinates as OpenSim writes them: hinge angles in degrees, slides in m,
    a free joint as its translation (lab axes) and body-fixed X-Y-Z angles, a ball joint as
    its X-Y-Z angles."""
    from scipy.spatial.transform import Rotation

    labels, columns = [], []
    for name, kind, start in zip(meta["qpos_joints"], meta["joint_type"], meta["qpos_address"]):
        if kind == "hinge":
            labels.append(name)
            columns.append(np.degrees(qpos[:, start]))
        elif kind == "slide":
            labels.append(name)
            columns.append(qpos[:, start])
        else:
            quaternion = qpos[:, start + 3:start + 7] if kind == "free" else qpos[:, start:start + 4]
            rotation = Rotation.from_quat(quaternion[:, [1, 2, 3, 0]]).as_matrix()
            if kind == "free":
                rotation = lab.rows @ rotation
                translation = lab.vectors(qpos[:, start:start + 3])
                labels += [f"{name}_tx", f"{name}_ty", f"{name}_tz"]
                columns += list(translation.T)
            angles = Rotation.from_matrix(rotation).as_euler("XYZ", degrees=True)
            labels += [f"{name}_rx", f"{name}_ry", f"{name}_rz"]
            columns += list(angles.T)
    return labels, np.column_stack(columns)


def moment_columns(meta: dict) -> tuple[list[str], list[int]]:
    """OpenSim's inverse-dynamics labels (`<coordinate>_moment`, `<coordinate>_force` for a
    slide) of the hinge and slide joints, and their places among the degrees of freedom."""
    labels, places = [], []
    for name, kind, dof in zip(meta["qpos_joints"], meta["joint_type"], meta["dof_address"]):
        if kind in ("hinge", "slide"):
            labels.append(f"{name}_{'moment' if kind == 'hinge' else 'force'}")
            places.append(int(dof))
    return labels, places


def ground_reaction_columns(frames: dict, lab: LabFrame) -> tuple[list[str], np.ndarray]:
    """The external-loads columns of each foot, OpenSim's naming: force (v), point (p, the
    centre of pressure on the floor) and torque (the free moment, about the vertical), lab
    axes. A foot off the floor has zero force and its point at the origin."""
    labels, columns = [], []
    for side, prefix in (("right", "r"), ("left", "l")):
        force = np.column_stack([frames[f"{side}_f{a}"] for a in "xyz"])
        loaded = force[:, 2] > 1e-9
        cop = np.column_stack([frames[f"{side}_cop_x"], frames[f"{side}_cop_y"], np.zeros(len(force))])
        cop[~loaded] = 0.0
        torque = np.zeros_like(force)
        torque[:, 2] = np.where(loaded, frames[f"{side}_tz"], 0.0)
        for kind, values in (("ground_force_v", force), ("ground_force_p", cop), ("ground_torque_", torque)):
            axes = ("x", "y", "z")
            labels += [f"{prefix}_{kind}{a}" for a in axes]
            columns.append(lab.vectors(np.nan_to_num(values)))
    return labels, np.column_stack(columns)


def _table(times: np.ndarray, labels: list[str], values: np.ndarray, header: dict):
    import opensim

    table = opensim.TimeSeriesTable()
    table.setColumnLabels(list(labels))
    for t, row in zip(times, np.asarray(values, float)):
        table.appendRow(float(t), opensim.RowVector.createFromMat(np.ascontiguousarray(row)))
    for key, value in header.items():
        table.addTableMetaDataString(key, str(value))
    return table


def _sto_writer(table):
    import opensim

    return lambda tmp: opensim.STOFileAdapter.write(table, tmp)


def _external_loads_writer(feet: dict[str, str], data_file: str):
    import opensim

    def write(tmp):
        loads = opensim.ExternalLoads()
        loads.setName("ground_reaction")
        loads.setDataFileName(data_file)
        for side, prefix in (("right", "r"), ("left", "l")):
            force = opensim.ExternalForce()
            force.setName(f"{side}_foot")
            force.set_applied_to_body(feet[side])
            force.set_force_expressed_in_body("ground")
            force.set_point_expressed_in_body("ground")
            force.set_force_identifier(f"{prefix}_ground_force_v")
            force.set_point_identifier(f"{prefix}_ground_force_p")
            force.set_torque_identifier(f"{prefix}_ground_torque_")
            loads.cloneAndAppend(force)
        loads.printToXML(tmp)
    return write


def foot_bodies(model, profile) -> dict[str, str]:
    """The heel body of each foot, which OpenSim's external loads apply to."""
    heel = {}
    for point in profile.support_points:
        side = "right" if point.name.endswith("_r") else "left" if point.name.endswith("_l") else None
        if side and point.name.startswith("heel"):
            heel[side] = model.body(point.contact_bodies[0]).name
    for side in ("right", "left"):
        if side not in heel:
            raise HbcError(f"profile {profile.name}: no heel support point of the {side} foot to apply its load to")
    return heel


def opensim_writes(trial: RecordedTrial, model, profile, folder: Path) -> list:
    frames, meta, row = trial.frames, trial.meta, trial.row
    lab = LabFrame(meta["forward"])
    times = frames["time"]
    source = {"hbc_trial": row["trial_id"], "hbc_model": row["model"], "hbc_condition": row["condition"],
              "hbc_seed": row["seed"], "hbc_axes": "x forward (the model's facing direction), y up, z right"}
    coordinates = coordinate_columns(meta, frames["qpos"], lab)
    muscles = meta["muscles"]
    moments, places = moment_columns(meta)
    grf = ground_reaction_columns(frames, lab)
    tables = {
        "coordinates.mot": (*coordinates, {"inDegrees": "yes"}),
        "activations.sto": (muscles, frames["activation"], {"inDegrees": "no"}),
        "excitations.sto": (muscles, frames["excitation"], {"inDegrees": "no"}),
        # OpenSim reports a muscle's tension positive; MuJoCo's actuator force is negative when it pulls
        "muscle_forces.sto": (muscles, -frames["muscle_force"], {"inDegrees": "no", "units": "N"}),
        "inverse_dynamics.sto": (moments, frames["joint_moment_net"][:, places], {"inDegrees": "no"}),
        "muscle_moments.sto": (moments, frames["joint_moment_muscle"][:, places], {"inDegrees": "no"}),
        "grf.mot": (*grf, {"inDegrees": "no"}),
    }
    writes = [(folder / name, _sto_writer(_table(times, labels, values, {**source, **header})))
              for name, (labels, values, header) in tables.items()]
    writes.append((folder / "external_loads.xml", _external_loads_writer(foot_bodies(model, profile), "grf.mot")))
    return writes


def body_origins(model, qpos: np.ndarray) -> np.ndarray:
    """(n, nbody - 1, 3) every body's origin in the world, the world body left out."""
    data = mujoco.MjData(model)
    out = np.empty((len(qpos), model.nbody - 1, 3))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        out[i] = data.xpos[1:]
    return out


def c3d_write(trial: RecordedTrial, model):
    import ezc3d

    frames, meta = trial.frames, trial.meta
    n = len(frames["time"])
    support = frames["support_points"].reshape(n, -1, 3)
    com = np.column_stack([frames["com_x"], frames["com_y"], frames["com_z"]])[:, None]
    bodies = body_origins(model, frames["qpos"])
    points = np.concatenate([support, com, bodies], axis=1) * 1000.0  # mm
    labels = [*meta["support_points"], "CoM", *[model.body(b).name for b in range(1, model.nbody)]]
    analog_labels, analog_units, channels = [], [], []
    for side in ("right", "left", ""):
        for component, unit, scale in (("fx", "N", 1.0), ("fy", "N", 1.0), ("fz", "N", 1.0),
                                       ("cop_x", "mm", 1000.0), ("cop_y", "mm", 1000.0), ("tz", "N.m", 1.0)):
            name = f"{side}_{component}" if side else component
            analog_labels.append(name if side else f"both_{component}")
            analog_units.append(unit)
            channels.append(np.nan_to_num(frames[name]) * scale)
    rate = 1.0 / float(np.median(np.diff(frames["time"]))) if n > 1 else 1.0

    def write(tmp):
        c3d = ezc3d.c3d()
        c3d["parameters"]["POINT"]["RATE"]["value"] = [rate]
        c3d["parameters"]["POINT"]["LABELS"]["value"] = labels
        c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
        c3d["parameters"]["ANALOG"]["RATE"]["value"] = [rate]
        c3d["parameters"]["ANALOG"]["LABELS"]["value"] = analog_labels
        c3d["parameters"]["ANALOG"]["UNITS"]["value"] = analog_units
        homogeneous = np.ones((4, len(labels), n))
        homogeneous[:3] = points.transpose(2, 1, 0)
        c3d["data"]["points"] = homogeneous
        c3d["data"]["analogs"] = np.asarray(channels)[None]
        named = f"{tmp}.c3d"  # ezc3d adds the extension to a name without it
        c3d.write(named)
        os.replace(named, tmp)
    return write


def _trial_ids(path) -> list[str]:
    import pyarrow.parquet as pq

    return [str(i) for i in pq.read_table(path, columns=["trial_id"]).column("trial_id").to_pylist()]


def export_requests(names: list[str], sql: str | None, out, results, partial: bool = False) -> tuple[list, Path]:
    """What `hbc export` was asked for, checked before anything is written: (trial id, its
    trials files, its frames files) per trial, from `hbc simulate` outputs (names ending
    .parquet), trial ids under the results folder, and the trial_id column of a query over
    its views; and the output folder."""
    from hbc.records.database import query, result_files
    from hbc.records.tables import writable

    if not names and not sql:
        raise HbcError("export: name trials (ids or hbc simulate outputs) or give --query SQL")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise HbcError(f"--out {out}: it is a file, not a folder")
    writable(out / "trial")
    picked = [t for t in names if not t.endswith(".parquet")]
    if sql:
        found = {}

        def collect(relation):
            if "trial_id" not in relation.columns:
                raise HbcError(f"export: the query has no trial_id column (its columns: {', '.join(relation.columns)})")
            found["ids"] = [str(i) for i in relation.pl()["trial_id"].to_list() if i is not None]

        query(sql, results, collect, partial=partial)
        if not found.get("ids"):
            raise HbcError("export: the query picked no trial")
        picked += [i for i in dict.fromkeys(found["ids"]) if i not in picked]
    requests = []
    for path in (Path(t) for t in names if t.endswith(".parquet")):
        if not path.is_file():
            raise HbcError(f"export: no such file {path}")
        trials_files, frames_files = simulate_output(path)
        ids = _trial_ids(path)
        if not ids:
            raise HbcError(f"export: {path} holds no trial")
        requests.append((ids[0], trials_files, frames_files))
    if picked:
        files = result_files(results, partial)
        known = {i for trials_file in files.paths("trials") for i in _trial_ids(trials_file)}
        unknown = [t for t in picked if t not in known]
        if unknown:
            where = "" if Path(results) == Path("results") else f" --results {shlex.quote(str(results))}"
            raise HbcError(f"export: no trial {unknown[0]!r} under {results} (list them: hbc query{where} "
                           "\"SELECT trial_id FROM trials\")")
        frames = set(files.paths("frames"))
        pairs = [(p, files.results / "frames" / p.relative_to(files.results / "trials")) for p in files.paths("trials")]
        pairs = [(p, f) for p, f in pairs if f in frames]
        requests += [(t, [p for p, _ in pairs], [f for _, f in pairs]) for t in picked]
    return requests, out


def export_trials(trials: list[tuple[str, list, list]], out: Path, formats=FORMATS, model_path=None,
                  profile_path=None, progress=None) -> list[Path]:
    """Every trial (its id and the trials and frames files that hold it) into out/<trial>/, one
    trial at a time: a trial's files are all written before the first is renamed into place.
    progress(k, n, trial_id, folder) after each."""
    folders = [out / folder_name(trial_id) for trial_id, _, _ in trials]
    clash = next((f for i, f in enumerate(folders) if f in folders[:i]), None)
    if clash is not None:
        raise HbcError(f"two trials would be written to {clash}: export them one at a time")
    models = {}
    for k, ((trial_id, trials_files, frames_files), folder) in enumerate(zip(trials, folders), 1):
        trial = load_recorded(trial_id, trials_files, frames_files)
        name = trial.row["model"]
        if name not in models:
            model, profile, _ = build(name, model_path, profile_path=profile_path)
            models[name] = model, profile
        model, profile = models[name]
        if model.nq != trial.frames["qpos"].shape[1]:
            raise HbcError(f"trial {trial_id!r}: its qpos has {trial.frames['qpos'].shape[1]} entries, the model "
                           f"{name} {model.nq} (give the trial's own --model-path or --profile)")
        writes = opensim_writes(trial, model, profile, folder) if "opensim" in formats else []
        if "c3d" in formats:
            writes.append((folder / C3D_FILE, c3d_write(trial, model)))
        atomic_writes(writes)
        if progress is not None:
            progress(k, len(trials), trial_id, folder)
    return folders
