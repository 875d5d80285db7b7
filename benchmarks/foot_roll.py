"""How much of a planted point's movement is its foot sliding, rolling or turning.

python benchmarks/foot_roll.py FRAMES.parquet [...] --label "I" --out foot_roll.csv

For each trial's frames (`standing_rate.py --frames`) and each foot, from the settle time
(hbc.trial.standing.SETTLE_TIME) to the end: the largest horizontal movement of the foot's
support points (heel, toe, fifth metatarsal), the largest horizontal movement of the sole's
material point that carried the foot's centre of pressure at the settle time (sliding on
the floor: a foot that rolls or tips about that point leaves it in place), the foot's
largest tilt (roll and pitch of its rear body from the settle time), its largest turn about
the vertical, and the subtalar angle's largest change. One row per trial and foot,
appended to --out.
"""

import os
import sys

import numpy as np
from rows import add_rows, frames_parser, parse_frames, read_frames

SIDES = {"r": "right", "l": "left"}


def foot_motion(model, qpos, time, cop, points, side: str, settle: float) -> dict:
    """The measures of one foot. qpos (n, nq); cop (n, 2) the foot's centre of pressure (NaN
    when it carries nothing); points (n, k, 3) its support points."""
    import mujoco

    data = mujoco.MjData(model)
    body = model.body(f"calcn_{side}").id
    subtalar = model.jnt_qposadr[model.joint(f"subtalar_angle_{side}").id]
    i0 = int(np.searchsorted(time, settle))
    frames = range(i0, len(time))
    origin, rot = np.empty((len(frames), 3)), np.empty((len(frames), 3, 3))
    for k, i in enumerate(frames):
        data.qpos[:] = qpos[i]
        mujoco.mj_kinematics(model, data)
        origin[k], rot[k] = data.xpos[body], data.xmat[body].reshape(3, 3)
    sole = np.append(cop[i0], 0.0)  # the floor point under the settled foot's load
    local = rot[0].T @ (sole - origin[0])
    sole_now = origin + rot @ local
    up = rot @ (rot[0].T @ [0.0, 0.0, 1.0])  # the foot-fixed direction that was vertical at the settle time
    ahead = rot @ (rot[0].T @ [1.0, 0.0, 0.0])  # ... and the one that was along x
    turn = np.arctan2(ahead[:, 1], ahead[:, 0])
    moved = np.linalg.norm(points[i0:, :, :2] - points[i0, :, :2], axis=-1)
    return {"point_move_max_mm": 1000 * float(moved.max()),
            "sole_slide_max_mm": 1000 * float(np.linalg.norm(sole_now[:, :2] - sole[:2], axis=-1).max()),
            "foot_tilt_max_deg": float(np.degrees(np.arccos(np.clip(up[:, 2], -1, 1))).max()),
            "foot_turn_max_deg": float(np.degrees(np.abs(turn)).max()),
            "subtalar_change_max_deg": float(np.degrees(np.abs(qpos[i0:, subtalar] - qpos[i0, subtalar])).max())}


def trial_rows(path: str, model_name: str, label: str) -> list[dict]:
    from hbc.model.build import load_model
    from hbc.trial.standing import SETTLE_TIME

    names, t, points = read_frames(path, ["qpos", "right_cop_x", "right_cop_y", "left_cop_x", "left_cop_y"])
    time = np.asarray(t["time"])
    qpos = np.asarray(t["qpos"])
    model = load_model(model_name)
    rows = []
    for side, word in SIDES.items():
        cop = np.column_stack([t[f"{word}_cop_x"], t[f"{word}_cop_y"]]).astype(float)
        mine = [k for k, n in enumerate(names) if n.endswith(f"_{side}")]
        rows.append({"frames": os.path.basename(path), "label": label, "foot": word, "end_time": float(time[-1]),
                     **foot_motion(model, qpos, time, cop, points[:, mine], side, SETTLE_TIME)})
    return rows


def main():
    ap = frames_parser(__doc__, "results/foot_roll.csv")
    ap.add_argument("--model", default="myofullbody")
    a = parse_frames(ap)
    rows = [r for f in a.frames for r in trial_rows(f, a.model, a.label)]
    add_rows(a.out, rows)
    for r in rows:
        print(f"{r['frames']} {r['foot']}: points moved {r['point_move_max_mm']:.1f} mm, sole slid "
              f"{r['sole_slide_max_mm']:.1f} mm, tilted {r['foot_tilt_max_deg']:.1f}°, turned "
              f"{r['foot_turn_max_deg']:.1f}°, subtalar {r['subtalar_change_max_deg']:.1f}°")
    return 0


if __name__ == "__main__":
    sys.exit(main())
