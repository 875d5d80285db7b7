"""The quiet-standing measures on a constructed trajectory with known angles and slips."""

import numpy as np
import pytest

from hbc.trial.standing import COLUMNS, QUIET_BOUNDS, SETTLE_TIME, is_quiet, standing_measures

FRAMES = 301  # 3 s at 100 Hz
TIME = np.linspace(0.0, 3.0, FRAMES)
HEELS = np.array([0, 2])  # heel_r, toe_r, heel_l, toe_l


def trajectory(tilt_deg=0.0, yaw_deg=0.0, hip_deg=0.0, slip=0.0, spread=0.0, heel_lift_frames=0):
    """Feet 20 cm apart; after the first second the pelvis tilts forward by tilt_deg, turns by
    yaw_deg, the hips flex by hip_deg, the right heel slides `slip` m forward and the left
    foot moves `spread` m outward, all linearly to the end; the right heel lifts 1 cm in the
    last heel_lift_frames frames."""
    ramp = np.clip((TIME - SETTLE_TIME) / (TIME[-1] - SETTLE_TIME), 0.0, 1.0)
    points = np.zeros((FRAMES, 4, 3))
    points[:, :, 0] = [0.1, 0.1, -0.1, -0.1]
    points[:, :, 1] = [0.0, 0.2, 0.0, 0.2]
    points[:, 0, 1] += slip * ramp
    points[:, 2:, 0] -= spread * ramp[:, None]
    if heel_lift_frames:
        points[-heel_lift_frames:, 0, 2] = 0.01
    contact = np.ones((FRAMES, 4), bool)
    tilt = np.radians(tilt_deg) * ramp
    up = np.stack([np.zeros(FRAMES), np.sin(tilt), np.cos(tilt)], axis=1)
    yaw = np.radians(yaw_deg) * ramp
    heading = np.stack([np.cos(yaw), np.sin(yaw)], axis=1)
    q_ref = np.array([0.1, 0.1, 0.0, 0.0])
    qpos = np.tile(q_ref, (FRAMES, 1))
    qpos[:, :2] += np.radians(hip_deg) * ramp[:, None]
    return dict(time=TIME, support_points=points, points_in_contact=contact, pelvis_up=up, heading=heading,
                qpos=qpos, q_ref=q_ref, joint_qpos={"hip_flexion": np.array([0, 1]), "knee": np.array([2, 3])},
                heels=HEELS, end_time=TIME[-1])


def test_a_still_body_is_quiet():
    m = standing_measures(**trajectory())
    assert m["settled_foot_slip"] == 0.0 and m["heel_distance_change"] == 0.0
    assert m["pelvis_tilt_max_deg"] == pytest.approx(0.0, abs=1e-9) and m["heels_down_share"] == 1.0
    assert is_quiet(m, ("hip_flexion", "knee"))
    assert m["hip_rotation_median_deg"] is None  # a group the profile does not name


def test_known_angles_come_back():
    m = standing_measures(**trajectory(tilt_deg=12.0, yaw_deg=-20.0, hip_deg=8.0))
    assert m["pelvis_tilt_max_deg"] == pytest.approx(12.0, rel=1e-6)
    assert m["pelvis_tilt_median_deg"] == pytest.approx(6.0, rel=1e-2)  # half-way through the stretch
    assert m["pelvis_yaw_max_deg"] == pytest.approx(20.0, rel=1e-6)
    assert m["hip_flexion_max_deg"] == pytest.approx(8.0, rel=1e-6)
    assert m["hip_flexion_median_deg"] == pytest.approx(4.0, rel=1e-2)
    assert m["knee_max_deg"] == pytest.approx(0.0, abs=1e-9)
    assert not is_quiet(m, ("hip_flexion", "knee"))


def test_slips_spreads_and_lifted_heels_are_measured():
    assert standing_measures(**trajectory(slip=0.004))["settled_foot_slip"] == pytest.approx(0.004, rel=1e-6)
    m = standing_measures(**trajectory(spread=0.02, heel_lift_frames=10))
    assert m["settled_foot_slip"] == pytest.approx(0.02, rel=1e-6)  # a foot moved apart slid on the floor
    assert m["heel_distance_change"] == pytest.approx(0.02, rel=1e-2)
    assert m["heels_down_share"] == pytest.approx(1 - 10 / (FRAMES - 100), rel=1e-6)
    assert m["heel_distance_change"] > QUIET_BOUNDS["heel_distance_change"] and not is_quiet(m, ())


def test_the_first_second_and_the_fall_are_left_out():
    t = trajectory(slip=0.05)
    t["end_time"] = 0.9  # fell before the first second ended: nothing to measure
    assert standing_measures(**t) == dict.fromkeys(COLUMNS)
    assert not is_quiet(standing_measures(**t), ())
    t = trajectory(tilt_deg=30.0)
    t["end_time"] = 2.0  # the tilt measured up to the fall's onset only
    assert standing_measures(**t)["pelvis_tilt_max_deg"] == pytest.approx(15.0, rel=1e-2)


def test_the_trial_schema_holds_every_standing_column():
    from hbc.records.tables import TRIAL_SCHEMA

    assert set(COLUMNS) <= set(TRIAL_SCHEMA.names)


@pytest.mark.parametrize("model", ["myofullbody", "ms-human-700"])
def test_a_short_trial_at_the_defaults_keeps_its_feet_planted_and_its_facing(model, ms_human_path):
    """The profile's contact holds a planted heel or toe point within the slip bound and the
    planner keeps the pelvis within the yaw bound (the bounds of a quiet trial, docs/data.md),
    over the second after the settle time."""
    if model == "ms-human-700" and ms_human_path is None:
        pytest.skip("MS-Human-700 not found (../shared/models/ms-human-700 or HBC_MS_HUMAN_700)")
    from hbc.study.runner import run_seeds
    from hbc.trial.setup import prepare

    row = run_seeds(prepare(model, None, {"planner": {"threads": 1}}, ms_human_path if model != "myofullbody"
                            else None), [1], 2.0)[0]
    assert row["outcome"] in ("quiet", "stood")
    assert 0.0 <= row["settled_foot_slip"] <= QUIET_BOUNDS["settled_foot_slip"]
    assert 0.0 <= row["pelvis_yaw_max_deg"] <= QUIET_BOUNDS["pelvis_yaw_max_deg"]
