"""How long trials turn, twist and spread their feet before they fall, from `hbc simulate` output.

python benchmarks/standing_drift.py --model myofullbody --out drift.csv --label defaults run/s*.parquet

Each argument is a trial summary (NAME.parquet) with its frames beside it (NAME.frames.parquet).
Per trial, up to its fall onset (or its end): the pelvis's yaw from the start, each foot's
heading (heel to toe) change, the hip rotations off the natural posture, the stance (distance
between the first heel point of each side), the first time each passes a bound, and the share
of frames with a heel off the ground (docs/experiments/long-standing.md, "Standing to 60 s").
"""

import argparse
import sys
from pathlib import Path

import mujoco
import numpy as np
import polars as pl

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hbc.trial.setup import prepare  # noqa: E402

HIP_ROTATIONS = ("hip_rotation_r", "hip_rotation_l")
YAW_DEG, HIP_ROTATION_DEG, STANCE_MM = 20.0, 10.0, 225.0  # the bounds whose first crossing is reported


def first_above(t, x, bound):
    k = np.flatnonzero(x > bound)
    return float(t[k[0]]) if len(k) else None


def pelvis_yaw(model, q: np.ndarray, pelvis: int) -> np.ndarray:
    """Degrees turned about the vertical since the first frame: from the free joint's quaternion
    where the root is a free joint (MyoFullBody), else from the pelvis body's rotation relative
    to its first frame's (MS-Human-700's root is slide and hinge joints)."""
    free = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if free:
        w, x, y, z = q[:, model.jnt_qposadr[free[0]] + 3:model.jnt_qposadr[free[0]] + 7].T
        yaw = np.degrees(np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))))
        return yaw - yaw[0]
    d = mujoco.MjData(model)
    rot = np.empty((len(q), 3, 3))
    for i, qi in enumerate(q):
        d.qpos[:] = qi
        mujoco.mj_kinematics(model, d)
        rot[i] = d.xmat[pelvis].reshape(3, 3)
    rel = rot @ rot[0].T
    yaw = np.degrees(np.unwrap(np.arctan2(rel[:, 1, 0], rel[:, 0, 0])))
    return yaw - yaw[0]


def trial_drift(summary: Path, model, q_ref, heels: tuple[int, int], toes: tuple[int, int], pelvis: int) -> dict:
    row = pl.read_parquet(summary).row(0, named=True)
    frames = pl.read_parquet(summary.with_suffix(".frames.parquet"),
                             columns=["time", "qpos", "support_points", "points_in_contact"])
    t = frames["time"].to_numpy()
    end = row["fall_onset_time"] if row["fall_onset_time"] is not None else t[-1]
    before = t < end
    q = np.stack(frames["qpos"].to_numpy())
    yaw = np.abs(pelvis_yaw(model, q, pelvis))
    points = np.stack(frames["support_points"].to_numpy()).reshape(len(t), -1, 3)

    def heading(h, o):
        a = np.degrees(np.unwrap(np.arctan2(points[:, o, 1] - points[:, h, 1], points[:, o, 0] - points[:, h, 0])))
        return np.abs(a - a[0])

    feet = np.maximum(heading(heels[0], toes[0]), heading(heels[1], toes[1]))
    rot = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in HIP_ROTATIONS]
    twist = np.degrees(np.abs(q[:, rot] - q_ref[rot])).max(axis=1)
    stance = np.linalg.norm(points[:, heels[0], :2] - points[:, heels[1], :2], axis=1) * 1e3
    contact = np.stack(frames["points_in_contact"].to_numpy())[:, list(heels)]
    return {
        "seed": row["seed"], "duration": row["duration"], "outcome": row["outcome"], "onset": row["fall_onset_time"],
        "foot_slip_mm": row["foot_slip"] * 1e3, "foot_steps": row["foot_steps"],
        "stance_1s_mm": float(stance[np.searchsorted(t, 1.0)]), "stance_max_mm": float(stance[before].max()),
        "stance_past_bound_s": first_above(t[before], stance[before], STANCE_MM),
        "yaw_max_deg": float(yaw[before].max()), "yaw_past_bound_s": first_above(t[before], yaw[before], YAW_DEG),
        "foot_heading_max_deg": float(feet[before].max()),
        "hip_rotation_max_deg": float(twist[before].max()),
        "hip_rotation_past_bound_s": first_above(t[before], twist[before], HIP_ROTATION_DEG),
        "heels_off_pct": float(100 * (1 - contact[before].mean())),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--label", default="", help="a settings label written in every row")
    ap.add_argument("--out", help="CSV to write")
    ap.add_argument("summaries", nargs="+", type=Path)
    a = ap.parse_args()
    setup = prepare(a.model, None, {}, a.model_path)
    names = [p.name for p in setup.profile.support_points]
    heels = tuple(names.index(n) for n in ("heel_r", "heel_l"))
    toes = tuple(names.index(n) for n in ("toe_r", "toe_l"))
    rows = [{**trial_drift(s, setup.model, setup.profile.q_ref, heels, toes, setup.profile.pelvis), "settings": a.label}
            for s in sorted(a.summaries)]
    table = pl.DataFrame(rows)
    if a.out:
        table.write_csv(a.out)
    with pl.Config(tbl_cols=-1, tbl_width_chars=250, float_precision=1):
        print(table.drop("settings"))


if __name__ == "__main__":
    main()
