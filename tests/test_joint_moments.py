"""Joint moments per frame: the net moments of inverse dynamics agree with MuJoCo's own
mj_inverse and leave no residual on the free joint; the muscles' moments are the actuators'
less the device's; a trial's frames carry both and the muscles' excitations."""

import mujoco
import numpy as np
import pyarrow.parquet as pq
import pytest

from hbc.model.condition import Condition
from hbc.model.device import exo_actuators
from hbc.model.start import seeded_start
from hbc.study.runner import run_seeds
from hbc.trial.ground_reaction import contact_wrenches
from hbc.trial.impacts import ground_hits
from hbc.trial.joint_moments import JointMoments
from hbc.trial.setup import prepare


def _stepped(setup, steps=150, push=None):
    """A seeded start stepped with constant controls; the last step's frame state and data."""
    model = setup.model
    data = seeded_start(model, setup.profile, np.random.default_rng(1), setup.kinematics)
    data.ctrl[:] = 0.05
    for step in range(steps):
        if push is not None and step == steps - 20:
            data.xfrc_applied[setup.profile.pelvis, :3] = push
        mujoco.mj_step1(model, data)
        frame = data.qpos.copy(), data.qvel.copy(), data.act.copy(), data.ctrl.copy()
        mujoco.mj_step2(model, data)
    return frame, data


@pytest.fixture(scope="module")
def setup():
    return prepare("myofullbody", None, {"planner": {"threads": 1}})


def test_net_moments_agree_with_mj_inverse_and_leave_no_residual(setup):
    model = setup.model
    (qpos, qvel, act, ctrl), data = _stepped(setup, push=[60.0, 0.0, 0.0])
    net = JointMoments(model).net(data, qvel)
    weight = mujoco.mj_getTotalmass(model) * 9.81
    assert data.ncon > 0 and np.abs(net[6:]).max() > 1.0  # standing on the floor, the joints loaded
    assert np.abs(net[:3]).max() < 1e-6 * weight and np.abs(net[3:6]).max() < 1e-6  # the free joint's residual

    # the same frame by mj_inverse: qfrc_inverse + passive + constraint forces = M·q̈ + c; less the floor and the push
    other = mujoco.MjData(model)
    other.qpos[:], other.qvel[:], other.act[:], other.ctrl[:], other.qacc[:] = qpos, qvel, act, ctrl, data.qacc
    other.xfrc_applied[:] = data.xfrc_applied
    mujoco.mj_inverse(model, other)
    external = np.zeros(model.nv)
    hit, bodies = ground_hits(model, other)
    forces, torques = contact_wrenches(model, other, hit)
    for force, torque, point, body in zip(forces, torques, other.contact.pos[hit], bodies):
        mujoco.mj_applyFT(model, other, force, torque, point, int(body), external)
    pelvis = setup.profile.pelvis
    mujoco.mj_applyFT(model, other, other.xfrc_applied[pelvis, :3], np.zeros(3), other.xipos[pelvis], pelvis, external)
    inverse = other.qfrc_inverse + other.qfrc_passive + other.qfrc_constraint - external
    assert np.allclose(net, inverse, atol=1e-8 * weight)


def test_the_integrated_velocity_would_show_as_a_residual(setup):
    """The frame's own qvel matters: mj_step2 has integrated data.qvel past it."""
    (_, qvel, _, _), data = _stepped(setup)
    wrong = JointMoments(setup.model).net(data, data.qvel.copy())
    assert np.abs(wrong[3:6]).max() > 1e3 * max(np.abs(JointMoments(setup.model).net(data, qvel)[3:6]).max(), 1e-9)


def test_muscle_moments_leave_out_the_device():
    condition = Condition.from_spec("exo_on", {"exo": {}})
    setup = prepare("myofullbody", condition, {"planner": {"threads": 1}})
    model = setup.model
    device = exo_actuators(model)
    _, data = _stepped(setup, steps=30)
    data.ctrl[device] = [15.0, -10.0]
    mujoco.mj_forward(model, data)
    muscle = JointMoments(model, device).muscle(data)
    dofs = model.jnt_dofadr[model.actuator_trnid[device, 0]]
    device_torque = data.actuator_force[device] * model.actuator_gear[device, 0]
    assert np.allclose(data.qfrc_actuator[dofs] - muscle[dofs], device_torque)
    others = np.setdiff1d(np.arange(model.nv), dofs)
    assert np.array_equal(muscle[others], data.qfrc_actuator[others])
    assert np.abs(data.actuator_force[device]).min() > 1.0


def test_a_trials_frames_carry_moments_and_excitations(tmp_path, setup):
    out = tmp_path / "trial.parquet"
    run_seeds(setup, [2], 0.2, trials_out=out, frames_out=tmp_path / "trial.frames.parquet")
    frames = pq.read_table(tmp_path / "trial.frames.parquet")
    model, muscles = setup.model, np.flatnonzero(setup.model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE)
    widths = {"joint_moment_muscle": model.nv, "joint_moment_net": model.nv, "excitation": len(muscles)}
    for column, width in widths.items():
        values = np.stack(frames[column].to_numpy(zero_copy_only=False)).astype(float)
        assert values.shape == (frames.num_rows, width) and np.isfinite(values).all(), column
    excitation = np.stack(frames["excitation"].to_numpy(zero_copy_only=False)).astype(float)
    assert excitation.min() >= 0.0 and excitation.max() <= 1.0 and excitation.std() > 0.01
