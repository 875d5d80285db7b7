"""benchmarks/foot_roll.py tells a foot sliding on the floor from a foot rolling on it, on
constructed trajectories of known motion."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from foot_roll import foot_motion  # noqa: E402


@pytest.fixture(scope="module")
def standing():
    from hbc.model.build import build

    model, profile, _ = build("myofullbody")
    return model, profile.q_ref


def quat_x(angle):
    return np.array([np.cos(angle / 2), np.sin(angle / 2), 0, 0])


def trajectory(model, q_ref, move):
    """Two seconds at 10 frames a second; after the settle time (1 s) the whole body moved by
    move(fraction, pivot) -> (rotation about x, shift), turned about the floor point under the
    right heel (the foot's centre of pressure there)."""
    import mujoco

    data = mujoco.MjData(model)
    data.qpos[:] = q_ref
    mujoco.mj_kinematics(model, data)
    pivot = np.append(data.xpos[model.body("calcn_r").id][:2], 0.0)
    time = np.linspace(0, 2, 21)
    qpos = np.repeat(q_ref[None], len(time), axis=0)
    for q, s in zip(qpos, np.clip(time - 1, 0, 1)):
        angle, shift = move(s)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, quat_x(angle))
        q[:3] = pivot + rot.reshape(3, 3) @ (q_ref[:3] - pivot) + shift
        mujoco.mju_mulQuat(q[3:7], quat_x(angle), q_ref[3:7])
    return qpos, time, np.repeat(pivot[None, :2], len(time), axis=0), np.zeros((len(time), 3, 3))


def test_a_foot_sliding_on_the_floor_is_told_from_one_rolling_on_it(standing):
    model, q_ref = standing
    slid = foot_motion(model, *trajectory(model, q_ref, lambda s: (0.0, [0.010 * s, 0, 0])), "r", 1.0)
    assert slid["sole_slide_max_mm"] == pytest.approx(10, abs=1e-6)
    assert slid["foot_tilt_max_deg"] == pytest.approx(0, abs=1e-6)
    assert slid["foot_turn_max_deg"] == pytest.approx(0, abs=1e-6)
    rolled = foot_motion(model, *trajectory(model, q_ref, lambda s: (np.radians(5) * s, [0, 0, 0])), "r", 1.0)
    assert rolled["sole_slide_max_mm"] == pytest.approx(0, abs=1e-6)  # it turned about the loaded point
    assert rolled["foot_tilt_max_deg"] == pytest.approx(5)
    assert rolled["subtalar_change_max_deg"] == 0  # the whole body rolled, not the joint
