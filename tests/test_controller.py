import mujoco
import numpy as np
import pytest

from hbc.control.low_level import LowLevelController
from hbc.core.config import ControllerConfig
from hbc.model.build import build, load_model, model_xml_path
from hbc.model.posture import PostureKinematics
from hbc.model.profile import load_profile_file, resolve, root_joints
from hbc.study.runner import run_seeds
from hbc.trial.setup import prepare


@pytest.fixture(scope="module")
def welded():
    """A test copy of the model with its root joints removed: the pelvis fixed in the world."""
    raw = load_profile_file("myofullbody")
    spec = mujoco.MjSpec.from_file(str(model_xml_path(raw, None)))
    for j in root_joints(load_model("myofullbody")):
        spec.delete(spec.joint(load_model("myofullbody").joint(int(j)).name))
    model = spec.compile()
    return model, resolve(raw, model), {}


def test_welded_copy_has_no_root_joint(welded):
    model, profile, _ = welded
    assert not any(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
    assert model.nu == 416


def test_desired_force_only_pulls():
    model, profile, _ = build("myofullbody")
    c = LowLevelController(model, ControllerConfig(kp=100.0, kd=10.0), model.opt.timestep)
    n = c.params.size
    f = c.desired_force(np.zeros(n), np.full(n, 0.1), np.zeros(n))  # too long: pull
    assert (f < 0).all()
    f = c.desired_force(np.full(n, 0.1), np.zeros(n), np.zeros(n))  # too short: no push
    assert (f == 0).all()


def test_controller_drives_a_welded_model_toward_a_target_posture(welded):
    model, profile, _ = welded
    kin = PostureKinematics(model, profile)
    ctrl = LowLevelController(model, ControllerConfig(), model.opt.timestep)
    z0 = profile.q_ref[profile.planned_qpos]
    target = z0.copy()
    names = list(profile.planned_joints)
    target[names.index("knee_angle_r")] += 0.5
    target[names.index("hip_flexion_r")] += 0.4
    target[names.index("hip_flexion_l")] -= 0.15
    lengths = kin.actuator_lengths(kin.target_qpos(target[None]))[0, ctrl.ids]
    d = mujoco.MjData(model)
    d.qpos[:] = profile.q_ref
    mujoco.mj_forward(model, d)
    for _ in range(1000):
        mujoco.mj_step1(model, d)
        d.ctrl[ctrl.ids] = ctrl.control_data(lengths, d)[0]
        mujoco.mj_step2(model, d)
    z = d.qpos[profile.planned_qpos]
    moved = [names.index(n) for n in ("knee_angle_r", "hip_flexion_r", "hip_flexion_l")]
    start_err = np.abs(target - z0)[moved]
    end_err = np.abs(target - z)[moved]
    assert (end_err < 0.5 * start_err).all(), (z[moved], target[moved])
    assert np.all((d.ctrl[ctrl.ids] >= 0) & (d.ctrl[ctrl.ids] <= 1))


# the paper's cost (MyoFullBody's profile adds heading and stance terms): which muscles a
# 0.1 s plan pulls, and so how often the weakened one saturates, depends on the cost's terms
PAPER_COST = {"heading": 0, "stance": 0}


def test_saturation_of_the_weakened_muscle_is_recorded(tmp_path):
    import pyarrow.parquet as pq

    from hbc.model.condition import Condition

    fast = {"planner": {"particles": 2, "top_k": 1, "horizon": 0.02, "execution": 0.02}, "cost": PAPER_COST}
    share = {}
    for name, factor in (("healthy", None), ("injured", 0.3), ("gone", 0.001), ("none", 0.0)):
        scale = {"recfem_l": factor} if factor is not None else {}
        run_seeds(prepare("myofullbody", Condition(name, scale), fast), [4], 0.1, trials_out=tmp_path / f"{name}.parquet")
        share[name] = pq.read_table(tmp_path / f"{name}.parquet").to_pylist()[0]["weakened_saturation"]
    assert share["healthy"] is None
    # standing asks tens of newtons of it: 30 % of about 2,200 N delivers that, 0.1 % cannot
    # on the steps a plan asks the weakened muscle to pull (how many depends on the plan: 20-95 %
    # of a 0.1 s trial on seeds 1, 2 and 4), 30 % of it delivers, 0.1 % and nothing saturate
    assert share["injured"] == 0.0
    assert share["gone"] > 0.1
    assert share["none"] > 0.1  # no capacity at all: every pull it is asked for is out of reach


def test_a_controller_that_does_not_know_of_the_injury_inverts_the_healthy_muscle(tmp_path):
    import pyarrow.parquet as pq

    from hbc.model.condition import Condition

    fast = {"planner": {"particles": 2, "top_k": 1, "horizon": 0.02, "execution": 0.02}, "cost": PAPER_COST}
    rows = {}
    for knows in (True, False):
        values = {**fast, "controller": {"knows_injury": knows}}
        out = tmp_path / f"{knows}.parquet"
        run_seeds(prepare("myofullbody", Condition("gone", {"recfem_l": 0.001}), values), [4], 0.1, trials_out=out)
        rows[knows] = pq.read_table(out).to_pylist()[0]
    # knowing, it asks the weakened muscle for more than it can give; not knowing, it asks
    # what the healthy muscle would need, and the body gets less
    assert rows[True]["weakened_saturation"] > 0.1
    assert rows[False]["weakened_saturation"] == 0.0
    assert rows[True]["trial_id"] == rows[False]["trial_id"]


def test_the_papers_damping_term_is_not_divided_by_the_length_range():
    model, profile, _ = build("myofullbody")
    ours = LowLevelController(model, ControllerConfig(kp=100.0, kd=10.0), model.opt.timestep)
    paper = LowLevelController(model, ControllerConfig(kp=100.0, kd=10.0, kd_per_length_range=False),
                               model.opt.timestep)
    n, span = ours.params.size, ours.span
    length, target, velocity = np.full(n, 0.2), np.full(n, 0.19), np.full(n, 0.05)
    np.testing.assert_allclose(ours.desired_force(target, length, velocity), (100 * -0.01 - 10 * 0.05) / span)
    np.testing.assert_allclose(paper.desired_force(target, length, velocity), 100 * -0.01 / span - 10 * 0.05)


@pytest.mark.parametrize("execute, carry", [("mean", False), ("sample", True)])
def test_executed_target_and_carried_sigma(execute, carry):
    from hbc.model.start import seeded_start
    from hbc.study import registry

    values = {"planner": {"particles": 4, "top_k": 2, "horizon": 0.02, "execution": 0.02, "threads": 1,
                          "execute": execute, "carry_sigma": carry}}
    setup = prepare("myofullbody", None, values)
    hbc = registry.make("hbc", setup)
    rng = np.random.default_rng(3)
    data = seeded_start(setup.model, setup.profile, rng, setup.kinematics)
    hbc.reset(data, rng)
    hbc.plan(data)
    at_mean = hbc.lengths_at(hbc.mean[None, :hbc.nz])[0]
    if execute == "mean":
        np.testing.assert_array_equal(hbc.target_length, at_mean)
        assert hbc.sigma is None  # every plan starts from sigma0
    else:
        assert not np.allclose(hbc.target_length, at_mean)  # a draw around the mean
        assert hbc.sigma is not None and hbc.sigma.shape == hbc.sigma0.shape
        assert not np.array_equal(hbc.sigma, hbc.sigma0 * setup.config.planner.sigma_scale)
