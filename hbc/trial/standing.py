"""Quiet standing, measured as a person's is: planted feet, an upright pelvis facing one way,
joints near the natural posture, heels down. Every measure is over the standing stretch after
the first second (the start posture settles in it): from SETTLE_TIME to the fall's onset, or
to the end of a trial that stood. A trial that stood is `quiet` when every measure is within
QUIET_BOUNDS (docs/data.md, "Quiet standing")."""

from __future__ import annotations

import math

import numpy as np

from hbc.model.profile import MEASURED_JOINT_GROUPS as JOINT_GROUPS
from hbc.trial.events import PLANTED_HEIGHT, slips_and_steps

SETTLE_TIME = 1.0  # s

# column -> the largest value a quiet trial may have (m, degrees)
BODY_BOUNDS = {
    "settled_foot_slip": 0.005,  # m: the largest slip of a planted heel or toe point
    "heel_distance_change": 0.01,  # m: the heel-to-heel distance off its start
    "pelvis_tilt_median_deg": 5.0,
    "pelvis_yaw_max_deg": 5.0,
}
JOINT_BOUND_DEG = 5.0  # each joint group's median deviation from the natural posture
QUIET_BOUNDS = {**BODY_BOUNDS, **{f"{group}_median_deg": JOINT_BOUND_DEG for group in JOINT_GROUPS}}
HEELS_DOWN_SHARE = 0.99  # of the frames, at least
COLUMNS = ("settled_foot_slip", "heel_distance_change", "pelvis_tilt_median_deg", "pelvis_tilt_max_deg",
           "pelvis_yaw_max_deg", *(f"{g}_{s}_deg" for g in JOINT_GROUPS for s in ("median", "max")),
           "heels_down_share")


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles (degrees) between unit vectors a and b, row by row."""
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))


def yaw_deg(heading: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Signed angles (degrees) of horizontal directions (n, 2) from the start direction (2,)."""
    cross = start[0] * heading[:, 1] - start[1] * heading[:, 0]
    return np.degrees(np.arctan2(cross, heading @ start))


def standing_measures(time, support_points, points_in_contact, pelvis_up, heading, qpos, q_ref,
                      joint_qpos: dict[str, np.ndarray], heels: np.ndarray, end_time: float) -> dict:
    """The quiet-standing columns of one trial (COLUMNS; None when no frame lies in the
    stretch). time (n,), support_points (n, m, 3), points_in_contact (n, m), pelvis_up (n, 3)
    the pelvis's natural-posture up axis in the world, heading (n, 2) the pelvis's forward
    direction, qpos (n, nq); q_ref the natural posture; joint_qpos: group -> qpos addresses of
    its joints (a group left out gives no columns); heels: the two heel points' columns."""
    out = dict.fromkeys(COLUMNS)
    time = np.asarray(time, float)
    points = np.asarray(support_points, float)
    stretch = (time >= SETTLE_TIME) & (time <= end_time + 1e-9)
    if not stretch.any():
        return out
    points, contact = points[stretch], np.asarray(points_in_contact, bool)[stretch]
    out["settled_foot_slip"] = slips_and_steps(points, contact)["foot_slip"]
    start = np.asarray(support_points, float)[0]
    if len(heels) == 2:
        distance = np.linalg.norm(points[:, heels[0], :2] - points[:, heels[1], :2], axis=-1)
        start_distance = float(np.linalg.norm(start[heels[0], :2] - start[heels[1], :2]))
        out["heel_distance_change"] = float(np.abs(distance - start_distance).max())
        planted = contact[:, heels] & (points[:, heels, 2] - start[heels, 2] < PLANTED_HEIGHT)
        out["heels_down_share"] = float(planted.all(axis=1).mean())
    up = np.asarray(pelvis_up, float)[stretch]
    tilt = angle_deg(up / np.linalg.norm(up, axis=1, keepdims=True), np.tile([0.0, 0.0, 1.0], (len(up), 1)))
    out["pelvis_tilt_median_deg"], out["pelvis_tilt_max_deg"] = float(np.median(tilt)), float(tilt.max())
    headings = np.asarray(heading, float)
    out["pelvis_yaw_max_deg"] = float(np.abs(yaw_deg(headings[stretch], headings[0])).max())
    q = np.asarray(qpos, float)[stretch]
    for group, adr in joint_qpos.items():
        off = np.degrees(np.abs(q[:, adr] - np.asarray(q_ref)[adr])).max(axis=1)
        out[f"{group}_median_deg"], out[f"{group}_max_deg"] = float(np.median(off)), float(off.max())
    return out


def is_quiet(measures: dict, groups=JOINT_GROUPS) -> bool:
    """Within every bound, for the joint groups the profile names; a measure missing (no frame
    after the first second) is no evidence of quiet."""
    bounds = {**BODY_BOUNDS, **{f"{group}_median_deg": JOINT_BOUND_DEG for group in groups}}
    values = [measures.get(k) for k in bounds] + [measures.get("heels_down_share")]
    if any(v is None or not math.isfinite(v) for v in values):
        return False
    return (all(measures[k] <= bound for k, bound in bounds.items())
            and measures["heels_down_share"] >= HEELS_DOWN_SHARE)

