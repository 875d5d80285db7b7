import numpy as np
import pytest

from hbc.config import CostWeights
from hbc.cost import BalanceCost, BalanceState
from hbc.model import build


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
    from hbc.cost import at_capture_point
    s = _state(profile, com=np.array([[0.1, 0.05, 0.981]]), com_velocity=np.array([[0.3, -0.1]]))
    moved = at_capture_point(s, 9.81)
    np.testing.assert_allclose(moved.com[0], [0.1 + 0.03 * np.sqrt(10), 0.05 - 0.01 * np.sqrt(10), 0.981])
    assert s.com[0, 0] == 0.1  # the state itself is left alone
    cost = BalanceCost(profile, CostWeights(), standing_height=1.6)
    # moving towards the support centre's edge costs more at the capture point
    assert cost(moved)[0] > cost(s)[0]
