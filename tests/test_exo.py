import dataclasses

import mujoco
import numpy as np
import pytest

from hbc.control.device_policy import ExoPolicy
from hbc.core.errors import ConfigError
from hbc.model.build import build
from hbc.model.condition import Condition
from hbc.model.device import Exoskeleton, actuator_name

EXO = Exoskeleton(torque_limit=40.0, kp_e=50.0, kd_e=5.0, kp_t=200.0, kd_t=20.0, w=0.25)


@pytest.fixture(scope="module")
def exo_model():
    model, profile, _ = build("myofullbody", condition=Condition("exo", {}, None, EXO))
    return model, profile


def test_actuators_at_both_hip_flexion_joints(exo_model):
    model, profile = exo_model
    for side in ("left", "right"):
        a = model.actuator(actuator_name(side))
        assert a.trntype[0] == mujoco.mjtTrn.mjTRN_JOINT
        assert model.joint(int(a.trnid[0])).name == profile.raw["hip_flexion"][side]
        np.testing.assert_array_equal(a.ctrlrange, [-40.0, 40.0])
        np.testing.assert_array_equal(a.forcerange, [-40.0, 40.0])
        assert a.gear[0] == 1.0 and a.dyntype[0] == mujoco.mjtDyn.mjDYN_NONE
    # the muscles are untouched: still every muscle of the plain model
    plain, _, _ = build("myofullbody")
    assert model.nu == plain.nu + 2
    assert (model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE).sum() == plain.nu


def _rot(axis, angle):
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, np.asarray(axis, float), angle)
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, q)
    return m.reshape(3, 3)


def test_policy_torque_on_hand_made_states(exo_model):
    model, profile = exo_model
    pol = ExoPolicy(model, profile, EXO)
    d = mujoco.MjData(model)
    d.qpos[:] = profile.q_ref
    mujoco.mj_kinematics(model, d)
    r0 = d.xmat[profile.pelvis].reshape(3, 3)
    tilt = 0.1
    xmat = (_rot(pol.left, tilt) @ r0).reshape(1, 9)  # pitched forward by 0.1 rad
    np.testing.assert_allclose(pol.tilt(r0.reshape(1, 9)), [0.0], atol=1e-9)
    np.testing.assert_allclose(pol.tilt(xmat), [tilt], atol=1e-9)

    qpos, qvel = profile.q_ref.copy(), np.zeros(model.nv)
    qpos[pol.qadr] = [0.2, 0.1]
    qvel[pol.dadr] = [1.0, -2.0]
    angvel = 0.5 * pol.left  # tipping forward at 0.5 rad/s
    hip_target, tilt_target = np.array([[0.3, 0.3]]), np.array([0.02])
    tau = pol.torque(qpos, qvel, xmat, angvel, hip_target, tilt_target)[0]
    joint = 50.0 * (np.array([0.3, 0.3]) - [0.2, 0.1]) - 5.0 * np.array([1.0, -2.0])
    posture = 200.0 * (0.02 - tilt) - 20.0 * 0.5
    np.testing.assert_allclose(tau, 0.75 * joint + 0.25 * posture, rtol=1e-9)
    assert tau[0] < 0  # a forward tilt is met by hip extension

    big = pol.torque(qpos, qvel, xmat, angvel, np.array([[2.0, -2.0]]), tilt_target)[0]
    np.testing.assert_array_equal(big, [40.0, -40.0])


def test_hip_targets_come_from_the_planned_joints(exo_model):
    model, profile = exo_model
    pol = ExoPolicy(model, profile, EXO)
    z = np.tile(profile.q_ref[profile.planned_qpos], (3, 1))
    z[:, pol.z_col] = [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]]
    np.testing.assert_array_equal(pol.hip_targets(z), [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]])


def test_spec_errors():
    with pytest.raises(ConfigError, match="conditions.e.exo.w"):
        Exoskeleton.from_spec("conditions.e.exo", {"w": 1.5})
    with pytest.raises(ConfigError, match="unknown config key conditions.e.exo.kp"):
        Exoskeleton.from_spec("conditions.e.exo", {"kp": 1})
    assert Exoskeleton.from_spec("x", {"kp_e": 10}).kp_e == 10.0


def test_ms_human_700_with_the_exoskeleton(ms_human_path):
    if ms_human_path is None:
        pytest.skip("MS-Human-700 not found (../shared/models/ms-human-700 or HBC_MS_HUMAN_700)")
    from hbc.study.runner import run_seed
    from hbc.trial.setup import prepare

    setup = prepare("ms-human-700", Condition("exo", {}, None, EXO),
                    {"planner": {"particles": 4, "top_k": 2, "horizon": 0.02, "execution": 0.02, "threads": 1}},
                    ms_human_path)
    result = run_seed(setup, 1, 0.04)
    torque = np.array(result.frames.exo_torque)
    assert torque.shape == (len(result.frames.time), 2) and np.abs(torque).max() > 0
    assert np.abs(torque).max() <= 40.0


def test_policy_drives_the_real_pelvis_and_hips_to_their_targets():
    """On the model itself, in the air without gravity and with the muscles' forces removed
    (their passive pull on the pelvis would mask the device): the tilt term brings the
    pelvis to its target tilt either way, and the joint term the hips to theirs."""
    model, profile, _ = build("myofullbody", condition=Condition("exo", {}, None, EXO))
    model.opt.gravity[:] = 0
    muscles = model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE
    model.actuator_gainprm[muscles, 2] = 1e-9
    model.actuator_biasprm[muscles, 2] = 1e-9

    def settle(exo, hip_target, tilt_target, steps=400):
        pol = ExoPolicy(model, profile, exo)
        d = mujoco.MjData(model)
        d.qpos[:] = profile.q_ref
        d.qpos[2] += 1.0
        mujoco.mj_forward(model, d)
        for _ in range(steps):
            d.ctrl[pol.ids] = pol.torque(d.qpos, d.qvel, d.xmat[profile.pelvis].reshape(1, 9),
                                         d.cvel[profile.pelvis, :3], hip_target, tilt_target)[0]
            mujoco.mj_step(model, d)
        return pol.tilt(d.xmat[profile.pelvis].reshape(1, 9))[0], d.qpos[pol.qadr]

    tilt_only = dataclasses.replace(EXO, w=1.0)
    for target in (0.15, -0.15):
        tilt, _ = settle(tilt_only, np.zeros((1, 2)), np.array([target]))
        assert abs(tilt - target) < 0.01, (target, tilt)
    joint_only = dataclasses.replace(EXO, w=0.0, kd_e=20.0)
    hips = ExoPolicy(model, profile, EXO).q_ref_hip + 0.3
    _, q = settle(joint_only, hips[None], np.zeros(1), steps=1500)
    np.testing.assert_allclose(q, hips, atol=0.03)


def test_tuning_objectives_from_trial_scores():
    import numpy as np

    from hbc.tuning.exo import candidate_objective

    costs = np.array([10.0, 30.0, np.inf])  # a diverged trial counts as twice the worst finite one
    assert candidate_objective(costs, "cost") == pytest.approx(-(10 + 30 + 60) / 3)
    assert candidate_objective(np.array([5.0, 2.5, 0.0]), "standing_time") == pytest.approx(2.5)
