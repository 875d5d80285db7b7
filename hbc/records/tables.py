"""Trial records as Parquet: one summary row per trial and its frames (schema in docs/data.md).
Files are written under a temporary name and renamed, so an interrupted run leaves none."""

from __future__ import annotations

import glob
import json
import os
import socket
import tempfile
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from hbc.core.errors import HbcError

CONTACT = pa.struct([("body", pa.string()), ("part", pa.string()), ("force", pa.float32()),
                     ("x", pa.float32()), ("y", pa.float32()), ("z", pa.float32())])

# per frame, the ground reaction under the right foot, the left and both (hbc/trial/ground_reaction.py)
GROUND_REACTION_COLUMNS = tuple(f"{side}{c}" for side in ("right_", "left_", "")
                                for c in ("fx", "fy", "fz", "cop_x", "cop_y", "tz"))

# the outcomes of a trial that stood: `quiet` (within the quiet-standing bounds) and `stood`;
# the others are `fell` and `diverged` (docs/data.md, "Outcomes")
STOOD = ("quiet", "stood")

TRIAL_SCHEMA = pa.schema([
    ("trial_id", pa.string()), ("model", pa.string()), ("condition", pa.string()),
    ("condition_changes", pa.string()), ("perturbation", pa.string()),
    ("seed", pa.int64()), ("duration", pa.float64()),
    ("outcome", pa.string()), ("standing_time", pa.float64()),
    ("fall_onset_time", pa.float64()), ("contact_time", pa.float64()), ("fall_duration", pa.float64()),
    ("first_touch_time", pa.float64()),
    ("contact_body", pa.string()), ("contact_body_part", pa.string()),
    ("contact_site", pa.string()), ("contact_site_fraction", pa.float64()),
    ("contact_x", pa.float64()), ("contact_y", pa.float64()), ("contact_z", pa.float64()),
    ("contact_force", pa.float64()), ("contact_force_bw", pa.float64()),
    ("impact_velocity_z", pa.float64()), ("impact_speed", pa.float64()), ("contact_com_vz", pa.float64()),
    ("onset_to_touch", pa.float64()),
    ("head_touched", pa.bool_()), ("head_touch_time", pa.float64()),
    ("pelvis_touched", pa.bool_()), ("pelvis_touch_time", pa.float64()),
    ("hand_touched", pa.bool_()), ("hand_touch_time", pa.float64()),
    ("fall_direction_deg", pa.float64()), ("fall_direction", pa.string()),
    ("foot_slide", pa.float64()), ("stance_spread_change", pa.float64()),
    ("foot_slip", pa.float64()), ("foot_step", pa.float64()), ("foot_steps", pa.int64()),
    # quiet standing, after the first second (hbc/trial/standing.py)
    ("settled_foot_slip", pa.float64()), ("heel_distance_change", pa.float64()),
    ("pelvis_tilt_median_deg", pa.float64()), ("pelvis_tilt_max_deg", pa.float64()),
    ("pelvis_yaw_max_deg", pa.float64()),
    ("hip_flexion_median_deg", pa.float64()), ("hip_flexion_max_deg", pa.float64()),
    ("hip_rotation_median_deg", pa.float64()), ("hip_rotation_max_deg", pa.float64()),
    ("knee_median_deg", pa.float64()), ("knee_max_deg", pa.float64()),
    ("lumbar_median_deg", pa.float64()), ("lumbar_max_deg", pa.float64()),
    ("heels_down_share", pa.float64()),
    ("body_weight", pa.float64()),
    ("weakened_saturation", pa.float64()),
    ("wall_time", pa.float64()), ("sim_steps", pa.int64()), ("plans", pa.int64()),
    ("particles", pa.int64()), ("iterations", pa.int64()), ("horizon", pa.float64()),
    ("execution", pa.float64()), ("rollout_timestep", pa.float64()),
    ("config", pa.string()), ("config_hash", pa.string()), ("versions", pa.string()),
])

FRAME_SCHEMA = pa.schema([
    ("trial_id", pa.string()), ("frame", pa.int32()), ("time", pa.float64()),
    ("com_x", pa.float64()), ("com_y", pa.float64()), ("com_z", pa.float64()),
    ("com_vx", pa.float64()), ("com_vy", pa.float64()),
    ("support_cx", pa.float64()), ("support_cy", pa.float64()), ("com_inside", pa.bool_()),
    ("support_points", pa.list_(pa.float32())), ("points_in_contact", pa.list_(pa.bool_())),
    ("qpos", pa.list_(pa.float64())), ("qvel", pa.list_(pa.float32())),
    ("muscle_force", pa.list_(pa.float32())), ("activation", pa.list_(pa.float32())),
    ("excitation", pa.list_(pa.float32())),
    ("joint_moment_muscle", pa.list_(pa.float32())), ("joint_moment_net", pa.list_(pa.float32())),
    ("contacts", pa.list_(CONTACT)), ("plan_cost", pa.float64()), ("cost", pa.float64()),
    *[(column, pa.float32()) for column in GROUND_REACTION_COLUMNS],
    ("exo_torque", pa.list_(pa.float32())), ("exo_power", pa.list_(pa.float32())),
])


# Stored precision (docs/data.md): qpos in float64 (a replay's contact forces are that
# sensitive to it), qvel in float32 (7 significant digits); muscle forces and activations
# keep MUSCLE_MANTISSA_BITS of float32's 23 mantissa bits, rounded to nearest (relative error
# <= 2**-13 = 1.2e-4: 0.006 N of a 50 N force). The dropped bits are zero, which the
# byte-stream-split encoding stores in next to nothing.
MUSCLE_MANTISSA_BITS = 12
# Joint moments and excitations keep 8 bits (relative error <= 2**-9 = 0.002: 0.2 N·m of
# 100 N·m, well below what inverse dynamics from measured motion resolves), which keeps the
# frames within 25 % of their size before the ground reaction, moment and excitation columns
# (docs/data.md, "Stored precision"). Parquet's float16 would be smaller, but DuckDB cannot
# read it byte-stream split.
SIGNAL_MANTISSA_BITS = 8


def rounded_mantissa(values, bits: int = MUSCLE_MANTISSA_BITS) -> np.ndarray:
    """float32 values rounded to nearest with `bits` mantissa bits (ties away from zero)."""
    u = np.ascontiguousarray(values, dtype=np.float32).view(np.uint32)
    drop = 23 - bits
    return ((u + np.uint32(1 << (drop - 1))) & np.uint32((0xFFFFFFFF << drop) & 0xFFFFFFFF)).view(np.float32)


def list_matrix(column: pa.ChunkedArray, width: int, what: str) -> np.ndarray:
    """A list column of equal-length lists as a (rows, width) float64 array; an HbcError
    naming `what` (e.g. "FILE: muscle lists") where a list has another length."""
    lists = column.combine_chunks()
    if len(lists) and not (np.diff(lists.offsets.to_numpy()) == width).all():
        raise HbcError(f"{what} are not all {width} long")
    return lists.flatten().to_numpy(zero_copy_only=False).astype(np.float64).reshape(len(lists), width)


def frames_path(out: str | os.PathLike) -> Path:
    """trial.parquet -> trial.frames.parquet"""
    p = Path(out)
    return p.with_name(p.name[: -len(".parquet")] + ".frames.parquet" if p.name.endswith(".parquet")
                       else p.name + ".frames.parquet")


def frames_table(trial_id: str, frames, every: int = 1) -> pa.Table:
    """Every `every`-th recorded frame and the last; `frame` keeps each one's recorded index."""
    total = len(frames.time)
    keep = sorted(set(range(0, total, every)) | ({total - 1} if total else set()))
    n = len(keep)

    def pick(values):
        return [values[i] for i in keep]

    com = np.array(pick(frames.com)).reshape(n, 3)
    vel = np.array(pick(frames.com_velocity)).reshape(n, 2)
    cen = np.array(pick(frames.support_centroid)).reshape(n, 2)
    contacts = [[{"body": c["body"], "part": c["part"], "force": float(c["force"]),
                  "x": c["pos"][0], "y": c["pos"][1], "z": c["pos"][2]} for c in fc] for fc in pick(frames.contacts)]
    cols = {
        "trial_id": [trial_id] * n, "frame": np.array(keep, dtype=np.int32), "time": pick(frames.time),
        "com_x": com[:, 0], "com_y": com[:, 1], "com_z": com[:, 2], "com_vx": vel[:, 0], "com_vy": vel[:, 1],
        "support_cx": cen[:, 0], "support_cy": cen[:, 1], "com_inside": pick(frames.com_inside),
        "support_points": [np.asarray(p, np.float32).ravel() for p in pick(frames.support_points)],
        "points_in_contact": [np.asarray(p, bool) for p in pick(frames.points_in_contact)],
        "qpos": pick(frames.qpos), "qvel": pick(frames.qvel),
        "muscle_force": [rounded_mantissa(f) for f in pick(frames.muscle_force)],
        "activation": [rounded_mantissa(a) for a in pick(frames.activation)],
        "excitation": [rounded_mantissa(u, SIGNAL_MANTISSA_BITS) for u in pick(frames.excitation)],
        "joint_moment_muscle": [rounded_mantissa(t, SIGNAL_MANTISSA_BITS) for t in pick(frames.joint_moment_muscle)],
        "joint_moment_net": [rounded_mantissa(t, SIGNAL_MANTISSA_BITS) for t in pick(frames.joint_moment_net)],
        "contacts": contacts, "plan_cost": pick(frames.plan_cost), "cost": pick(frames.cost),
        **dict(zip(GROUND_REACTION_COLUMNS, np.array(pick(frames.ground_reaction), np.float32).reshape(n, 18).T)),
        "exo_torque": pick(frames.exo_torque) if frames.exo_torque else [[]] * n,
        "exo_power": pick(frames.exo_power) if frames.exo_power else [[]] * n,
    }
    return pa.table({k: pa.array(v, type=FRAME_SCHEMA.field(k).type) for k, v in cols.items()},
                    schema=FRAME_SCHEMA)


def trial_table(rows: list[dict]) -> pa.Table:
    return pa.Table.from_pylist(rows, schema=TRIAL_SCHEMA)


def with_metadata(table: pa.Table, meta: dict[str, object]) -> pa.Table:
    encoded = {f"hbc.{k}".encode(): json.dumps(v).encode() for k, v in meta.items()}
    return table.replace_schema_metadata({**(table.schema.metadata or {}), **encoded})


HOST = socket.gethostname()


def umask() -> int:
    """The process's umask: read from /proc where Linux has it (setting it to read it would,
    for a moment, give another thread's new files mode 0666)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _writer_gone(tmp: Path, prefix: str) -> bool:
    """Whether the writer of a temporary file (named prefix + host.pid.random.tmp) has died:
    only a writer on this host can be checked; any other's file is left alone."""
    host, _, rest = tmp.name[len(prefix): -len(".tmp")].rpartition(".")[0].rpartition(".")
    if not host:  # not named by a writer that says who it is
        return True
    if host != HOST or not rest.isdigit():
        return False
    try:
        os.kill(int(rest), 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        pass
    return False


def atomic_write(path: str | os.PathLike, write) -> None:
    """write(tmp_path) to a temporary file beside path, then rename it to path, with the mode
    the umask gives a new file. Temporary files of the same path left by a writer that died
    are removed first; a live writer's are left alone."""
    atomic_writes([(path, write)])


def atomic_writes(items) -> None:
    """atomic_write for several (path, write) at once: every file is written in full before
    the first is renamed, so a failed write leaves all the old files as they were."""
    temps = []
    try:
        for path, write in items:
            path = Path(path)
            if path.is_dir():
                raise HbcError(f"cannot write {path}: it is a folder")
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
            except (FileExistsError, NotADirectoryError):
                raise HbcError(f"cannot write {path}: a part of its folder is a file") from None
            prefix = f".{path.name}."
            for stale in path.parent.glob(f"{glob.escape(prefix)}*.tmp"):
                if _writer_gone(stale, prefix):
                    stale.unlink(missing_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=f"{prefix}{HOST}.{os.getpid()}.", suffix=".tmp", dir=path.parent)
            os.close(fd)
            temps.append((tmp, path))
            write(tmp)
            os.chmod(tmp, 0o666 & ~umask())
        for tmp, path in temps:
            os.replace(tmp, path)
    except BaseException:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)
        raise


def writable(path: str | os.PathLike) -> None:
    """Fail now, before any work, if path cannot be written as a file."""
    path = Path(path)
    if path.is_dir():
        raise HbcError(f"cannot write {path}: it is a folder")
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise HbcError(f"cannot write {path}: {parent} is a file")
            if not os.access(parent, os.W_OK | os.X_OK):
                raise HbcError(f"cannot write {path}: {parent} is not writable")
            return


def _leaf_types(t: pa.DataType, path: str):
    """(dotted leaf column path, leaf type) of a column, through lists and structs."""
    if pa.types.is_list(t):
        yield from _leaf_types(t.value_type, f"{path}.list.element")
    elif pa.types.is_struct(t):
        for f in t:
            yield from _leaf_types(f.type, f"{path}.{f.name}")
    else:
        yield path, t


def parquet_writer(table: pa.Table):
    """write(tmp) of a Parquet file with page checksums (read_table and verify_parquet check them).
    Floats are byte-stream split (lossless: each byte of the values stored together, which zstd
    compresses better and writes faster); strings are dictionary-encoded."""
    leaves = [leaf for f in table.schema for leaf in _leaf_types(f.type, f.name)]
    floats = [p for p, t in leaves if pa.types.is_floating(t)]
    strings = [p for p, t in leaves if pa.types.is_string(t)]
    return lambda tmp: pq.write_table(table, tmp, compression="zstd", write_page_checksum=True,
                                      use_byte_stream_split=floats or False, use_dictionary=strings or False)


def write_parquet(path: str | os.PathLike, table: pa.Table) -> None:
    atomic_write(path, parquet_writer(table))


def write_dataframe(path: str | os.PathLike, frame) -> None:
    """A polars DataFrame as .parquet or .csv (by the suffix of path)."""
    if str(path).endswith(".csv"):
        atomic_write(path, frame.write_csv)
    else:
        atomic_write(path, lambda tmp: frame.write_parquet(tmp, compression="zstd"))


def read_table(path: str | os.PathLike) -> pa.Table:
    """A Parquet file, its page checksums verified."""
    try:
        return pq.read_table(path, page_checksum_verification=True)
    except FileNotFoundError:
        raise HbcError(f"missing Parquet file: {path}") from None
    except (pa.ArrowInvalid, OSError) as e:
        raise HbcError(f"unreadable Parquet file {path}: {str(e).splitlines()[0]}") from None


def check_footers(paths, rebuild: str) -> None:
    """Existing files whose Parquet footer cannot be read (a truncated write, say) are named
    with how to rebuild them; this reads the footers only, so it is cheap at any scale."""
    for path in paths:
        if not os.path.exists(path):
            continue
        try:
            pq.read_metadata(path)
        except (pa.ArrowInvalid, OSError) as e:
            raise HbcError(f"damaged Parquet file {path} ({str(e).splitlines()[0]}); "
                           f"rebuild it: {rebuild.format(path=path)}") from None


def _verified_mark(path: Path) -> Path:
    return path.with_name(f".{path.name}.verified")


def _version(path: Path) -> str:
    """A file's version as the kernel keeps it: its inode, size, modification time and inode
    change time. The last is set by the kernel on every write, rename or `touch` and cannot be
    set back by any call, so a file rewritten with its old size and modification time restored
    (`touch -r`) still reads as changed."""
    st = path.stat()
    return f"{st.st_ino} {st.st_size} {st.st_mtime_ns} {st.st_ctime_ns}"


# the hbc metadata a verified mark keeps (the keys a study plan checks, hbc/records/manifest.py), so
# that a reader of a checked file need not open it for them
MARKED_METADATA = ("shard_key", "settle_time")


def _current_mark(path: Path, version: str) -> dict | None:
    """The metadata a current mark of path holds, or None when there is none or it is stale."""
    try:
        recorded, newline, meta = _verified_mark(path).read_text().partition("\n")
    except OSError:
        return None
    if recorded != version or not newline:  # changed since, or a mark without the metadata line
        return None
    try:
        meta = json.loads(meta)
    except ValueError:
        return None
    return meta if isinstance(meta, dict) else None


def verify_parquet(paths, rebuild=None, remember: bool = False) -> None:
    """Read every page of every file, checking its checksum (batch by batch, so memory stays
    small); the first damaged file is named, with how to rebuild it (rebuild: a template with
    {path}, or a function of the path). remember: a file checked whole is marked
    (`.NAME.verified` beside it, holding its version, _version, and its MARKED_METADATA), and
    not read again until it changes: at a study's scale every analysis job would otherwise
    read every shard whole."""
    for path in map(Path, paths):
        try:
            version = _version(path)  # taken before the read: a change during it is read next time
            if remember and _current_mark(path, version) is not None:
                continue
            for _ in pq.ParquetFile(path, page_checksum_verification=True).iter_batches(batch_size=4096):
                pass
        except FileNotFoundError:
            raise HbcError(f"missing Parquet file: {path}") from None
        except (pa.ArrowInvalid, OSError) as e:
            hint = rebuild(path) if callable(rebuild) else rebuild.format(path=path) if rebuild else None
            how = f"; rebuild it: {hint}" if hint else ""
            raise HbcError(f"damaged Parquet file {path} ({str(e).splitlines()[0]}){how}") from None
        if remember:
            meta = {k: v for k, v in file_metadata(path).items() if k in MARKED_METADATA}
            text = f"{version}\n{json.dumps(meta, sort_keys=True)}"
            try:
                atomic_write(_verified_mark(path), lambda tmp, t=text: Path(tmp).write_text(t))
            except (OSError, HbcError):  # a read-only copy of the results is checked every time
                pass


def checked_metadata(path: str | os.PathLike) -> dict[str, object]:
    """The MARKED_METADATA of a Parquet file: from its mark while the file is as it was when
    checked whole (no need to open it), else from its footer."""
    path = Path(path)
    try:
        marked = _current_mark(path, _version(path))
    except OSError:
        marked = None
    if marked is not None:
        return marked
    return {k: v for k, v in file_metadata(path).items() if k in MARKED_METADATA}


def file_metadata(path: str | os.PathLike) -> dict[str, object]:
    """The hbc metadata of a Parquet file, without reading its rows."""
    try:
        schema = pq.read_schema(path)
    except (pa.ArrowInvalid, OSError) as e:
        raise HbcError(f"unreadable Parquet file {path}: {str(e).splitlines()[0]}") from None
    return _decode(schema.metadata)


def metadata(table: pa.Table) -> dict[str, object]:
    return _decode(table.schema.metadata)


def _decode(meta: dict | None) -> dict[str, object]:
    return {k.decode()[4:]: json.loads(v) for k, v in (meta or {}).items() if k.startswith(b"hbc.")}
