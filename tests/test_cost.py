import numpy as np
import pytest

from hbc.control.cost import BalanceCost, BalanceState
from hbc.core.config import CostWeights
from hbc.model.build import build


@pytest.fixture(scope="module")
def profile():
    return build("myofullbody")[1]


def _state(profile, **kw):
    points = np.array([[[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.1, 0.0], [0.2, 0.1, 0.0],
                        [0.1, 0.0, 0.0], [0.1, 0.1, 0.0]]])
    s = dict(head=np.array([[0.1, 0.05, 1.6]]), pelvis=np.array([[0.1, 0.05, 1.0]]), support_points=points,
             com=np.array([[0.1, 0.05, 1.0]]), com_velocity=np.zeros((1, 2)), qpos=profile.q_ref[None].copy())
    s.update(kw)
    return BalanceState(**s)


def test_upright_balanced_still_posture_costs_nothing(profile):
    cost = BalanceCost(profile, CostWeights(), standing_height=1.6)
    assert cost(_state(profile))[0] == pytest.approx(0.0, abs=1e-12)


def test_each_term_against_a_hand_computed_state(profile):
    cost = BalanceCost(profile, CostWeights(), standing_height=1.6)
    q = profile.q_ref.copy()
    i, j = profile.imitation_qpos[:2]
    q[i] += 0.3
    q[j] -= 0.4
    s = _state(profile, head=np.array([[0.1 + 0.3, 0.05, 1.0 + 0.4]]),  # tilted, 1.4 m tall
               com=np.array([[0.1 + 0.03, 0.05 - 0.04, 1.0]]), com_velocity=np.array([[0.6, 0.8]]),
               qpos=q[None])
    t = cost.terms(s)
    assert t["height"][0] == pytest.approx(0.2)
    assert t["rotation"][0] == pytest.approx(1 - 0.4 / 0.5)
    assert t["com_position"][0] == pytest.approx(0.05)
    assert t["com_velocity"][0] == pytest.approx(1.0)
    assert t["imitation"][0] == pytest.approx(0.5)
    total = 300 * 0.2 + 300 * 0.2 + 300 * 0.05 + 10 * 1.0 + 1 * 0.5
    assert cost(s)[0] == pytest.approx(total)


def test_weights_come_from_the_config(profile):
    s = _state(profile, com_velocity=np.array([[3.0, 4.0]]))
    assert BalanceCost(profile, CostWeights(com_velocity=2.0), 1.6)(s)[0] == pytest.approx(10.0)


def test_the_capture_point_moves_the_com_by_its_velocity_times_the_pendulum_time(profile):
    from hbc.control.cost import at_capture_point
    s = _state(profile, com=np.array([[0.1, 0.05, 0.981]]), com_velocity=np.array([[0.3, -0.1]]))
    moved = at_capture_point(s, 9.81)
    np.testing.assert_allclose(moved.com[0], [0.1 + 0.03 * np.sqrt(10), 0.05 - 0.01 * np.sqrt(10), 0.981])
    assert s.com[0, 0] == 0.1  # the state itself is left alone
    cost = BalanceCost(profile, CostWeights(), standing_height=1.6)
    # moving towards the support centre's edge costs more at the capture point
    assert cost(moved)[0] > cost(s)[0]


def _turned(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]])  # about the vertical, row-major


def test_the_heading_term_is_the_pelvis_yaw_from_the_profiles_facing(profile):
    forward = np.array([0.0, -1.0, 0.0])  # the pelvis-fixed direction facing `forward` unturned
    assert np.allclose(profile.forward, [0, -1, 0])
    cost = BalanceCost(profile, CostWeights(heading=10.0), 1.6, pelvis_forward=forward)
    for angle in (0.0, 0.3, -0.5, 2.5):
        s = _state(profile, pelvis_rotation=_turned(angle))
        assert cost.terms(s)["heading"][0] == pytest.approx(abs(angle))
        assert cost(s)[0] == pytest.approx(10.0 * abs(angle))
    tilted = np.array([[1.0, 0, 0, 0, np.cos(0.4), -np.sin(0.4), 0, np.sin(0.4), np.cos(0.4)]])
    assert cost.terms(_state(profile, pelvis_rotation=tilted))["heading"][0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="forward direction"):
        BalanceCost(profile, CostWeights(heading=1.0), 1.6)


def test_the_joint_velocity_term_is_the_norm_over_the_imitation_joints(profile):
    qvel = np.zeros((1, profile.imitation_dof.max() + 1))
    qvel[0, profile.imitation_dof[:2]] = [0.3, -0.4]
    qvel[0, :6] = 5.0  # the root's velocities do not count
    s = _state(profile, qvel=qvel)
    assert BalanceCost(profile, CostWeights(joint_velocity=2.0), 1.6)(s)[0] == pytest.approx(1.0)
    # off by default: the paper's cost of the same state
    assert BalanceCost(profile, CostWeights(), 1.6)(s)[0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="lacks"):
        BalanceCost(profile, CostWeights(joint_velocity=1.0), 1.6)(_state(profile))


def test_the_stance_term_is_the_change_in_distance_between_the_feet(profile):
    right, left = profile.feet_points
    assert [profile.support_points[i].name[-2:] for i in right] == ["_r"] * len(right)
    cost = BalanceCost(profile, CostWeights(stance=100.0), 1.6, stance_width=0.1)
    s = _state(profile)  # _state's right points (0-2) at y = 0, 0.1, 0; left (3-5) at 0.1, 0, 0.1
    points = s.support_points.copy()
    wide = points.copy()
    wide[:, left, 0] += 0.3  # the left foot 30 cm further along x
    centroid = lambda p, i: p[0, i, :2].mean(axis=0)
    width = np.linalg.norm(centroid(wide, right) - centroid(wide, left))
    assert cost.terms(_state(profile, support_points=wide))["stance"][0] == pytest.approx(abs(width - 0.1))
    natural = np.linalg.norm(centroid(points, right) - centroid(points, left))
    at_target = BalanceCost(profile, CostWeights(stance=100.0), 1.6, stance_width=natural)
    assert at_target(s)[0] == pytest.approx(0.0, abs=1e-12)
    from hbc.core.errors import ConfigError
    with pytest.raises(ConfigError, match="cost.stance=1.0: the stance term needs the natural stance width"):
        BalanceCost(profile, CostWeights(stance=1.0), 1.6)


def test_foot_travel_is_the_mean_horizontal_travel_of_the_support_points_since_the_rollout_began(profile):
    cost = BalanceCost(profile, CostWeights(foot_travel=300.0), 1.6)
    s = _state(profile)
    start = s.support_points[..., :2].copy()
    moved = s.support_points.copy()
    moved[:, 0, :2] += [0.03, 0.04]  # one point 5 cm along the floor
    moved[:, 1, 2] += 0.2  # another lifted 20 cm: height is not travel
    travelled = _state(profile, support_points=moved, support_start=start)
    assert cost.terms(travelled)["foot_travel"][0] == pytest.approx(0.05 / len(profile.support_points))
    assert cost(_state(profile, support_start=start))[0] == pytest.approx(0.0, abs=1e-12)
    # a recorded frame has no rollout start: the term adds nothing there
    assert cost.terms(_state(profile, support_points=moved))["foot_travel"][0] == 0.0


def test_the_pelvis_tilt_term_is_one_minus_the_cosine_of_its_tilt_and_ignores_yaw(profile):
    up = np.array([0.0, 0.0, 1.0])  # the pelvis-fixed direction that is up in the natural posture
    cost = BalanceCost(profile, CostWeights(pelvis_tilt=300.0), 1.6, pelvis_up=up)
    for angle in (0.0, 0.2, -0.4):
        tilted = np.array([[1.0, 0, 0, 0, np.cos(angle), -np.sin(angle), 0, np.sin(angle), np.cos(angle)]])
        s = _state(profile, pelvis_rotation=tilted)
        assert cost.terms(s)["pelvis_tilt"][0] == pytest.approx(1.0 - np.cos(angle))
        assert cost(s)[0] == pytest.approx(300.0 * (1.0 - np.cos(angle)))
    assert cost.terms(_state(profile, pelvis_rotation=_turned(1.2)))["pelvis_tilt"][0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="up direction"):
        BalanceCost(profile, CostWeights(pelvis_tilt=1.0), 1.6)


def test_the_foot_tilt_term_averages_one_minus_the_cosine_of_each_foot_bodys_tilt(profile):
    k = len(profile.support_body_set)
    up = np.tile([0.0, 0.0, 1.0], (k, 1))  # each foot body's natural-posture up, here its own z
    cost = BalanceCost(profile, CostWeights(foot_tilt=1000.0), 1.6, feet_up=up)
    level = np.tile(np.eye(3).ravel(), (1, k, 1))
    assert cost.terms(_state(profile, support_rotation=level))["foot_tilt"][0] == pytest.approx(0.0, abs=1e-12)
    rolled = level.copy()
    a = 0.1  # one foot body rolled 0.1 rad about x, the others level
    rolled[0, 0] = [1.0, 0, 0, 0, np.cos(a), -np.sin(a), 0, np.sin(a), np.cos(a)]
    s = _state(profile, support_rotation=rolled)
    assert cost.terms(s)["foot_tilt"][0] == pytest.approx((1.0 - np.cos(a)) / k)
    assert cost(s)[0] == pytest.approx(1000.0 * (1.0 - np.cos(a)) / k)
    turned = np.tile(_turned(0.7), (1, k, 1))  # turning about the vertical is not tilting
    assert cost.terms(_state(profile, support_rotation=turned))["foot_tilt"][0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="feet's up directions"):
        BalanceCost(profile, CostWeights(foot_tilt=1.0), 1.6)


def test_the_foot_tilt_term_reads_the_models_feet_level_in_the_natural_posture_and_tipped_after():
    from hbc.control.cost import state_from_arrays
    from hbc.model.mujoco_tools import posed

    model, profile = build("myofullbody")[:2]
    cost = BalanceCost.for_model(model, profile, CostWeights(foot_tilt=1000.0), 1.6, None)

    def tilt(qpos):
        d = posed(model, qpos, com=True)
        s = state_from_arrays(profile, d.xpos[None], d.xmat[None], d.subtree_com[None], d.qpos[None], np.zeros((1, 2)))
        return cost.terms(s, ("foot_tilt",))["foot_tilt"][0]

    assert tilt(profile.q_ref) == pytest.approx(0.0, abs=1e-12)
    tipped = profile.q_ref.copy()
    tipped[model.jnt_qposadr[model.joint("subtalar_angle_r").id]] += 0.1
    assert tilt(tipped) > 1e-4
