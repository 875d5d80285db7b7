import numpy as np
import pytest

from hbc.core.errors import ConfigError, HbcError
from hbc.model.condition import Condition
from hbc.model.push import Push
from hbc.study.runner import run_seed
from hbc.trial.setup import prepare
from hbc.trial.summary import condition_changes

FAST = {"planner": {"particles": 4, "top_k": 2, "horizon": 0.02, "execution": 0.02, "threads": 1}}


def test_schedule_is_reproducible_and_seeded():
    p = Push((1.0, 2.0, 3.0), 100.0, 0.2)
    a, b = p.schedule(7), p.schedule(7)
    assert [(t0, t1) for t0, t1, _ in a] == [(1.0, 1.2), (2.0, 2.2), (3.0, 3.2)]
    for (_, _, fa), (_, _, fb) in zip(a, b):
        np.testing.assert_array_equal(fa, fb)
        assert fa[2] == 0 and np.linalg.norm(fa) == pytest.approx(100.0)
    assert not np.allclose(p.directions(7), p.directions(8))


def test_a_push_relative_to_the_body_points_where_it_says_whatever_the_seed():
    facing = (0.0, -1.0)  # a body facing world −y
    forward = Push.from_spec("p", {"times": [1], "force": 50, "duration": 0.1, "direction": "forward"})
    for seed in (1, 2):
        np.testing.assert_allclose(forward.schedule(seed, facing)[0][2], [0.0, -50.0, 0.0], atol=1e-9)
    left = Push((1.0,), 50.0, 0.1, direction="left")  # the body's left, facing −y, is world +x
    np.testing.assert_allclose(left.schedule(3, facing)[0][2], [50.0, 0.0, 0.0], atol=1e-9)
    back = Push((1.0,), 50.0, 0.1, direction="backward")
    np.testing.assert_allclose(back.schedule(3, facing)[0][2], [0.0, 50.0, 0.0], atol=1e-9)
    # the recorded condition gives the world direction, and a random push records no direction key
    c = Condition("pushed", {}, forward)
    assert condition_changes(c, {}, 1, facing)["push"]["directions_deg"] == [-90.0]
    assert "direction" not in Push((1.0,), 5.0, 0.1).to_dict()
    with pytest.raises(ConfigError, match="p.direction='up'"):
        Push.from_spec("p", {"times": [1], "force": 5, "duration": 0.1, "direction": "up"})


def test_spec_errors_name_the_key():
    with pytest.raises(ConfigError, match="conditions.x.push"):
        Push.from_spec("conditions.x.push", {"times": [1], "force": -5, "duration": 0.1})
    with pytest.raises(ConfigError, match="conditions.x.push.strength"):
        Push.from_spec("conditions.x.push", {"times": [1], "force": 5, "duration": 0.1, "strength": 2})


def test_directions_are_recorded_with_the_trial():
    c = Condition("pushed", {}, Push((0.5,), 80.0, 0.1, "pelvis"))
    changes = condition_changes(c, {}, seed=3)
    assert changes["push"]["force"] == 80.0
    assert changes["push"]["directions_deg"] == pytest.approx(list(np.degrees(c.push.directions(3))), abs=1e-3)


@pytest.fixture(scope="module")
def quiet():
    return prepare("myofullbody", values=FAST)


def test_a_push_moves_the_body_it_is_applied_to(quiet):
    push = Push((0.02,), 400.0, 0.04, "pelvis")
    quiet_result = run_seed(quiet, 5, 0.08)
    pushed = run_seed(quiet.with_condition(Condition("pushed", {}, push)), 5, 0.08)
    np.testing.assert_array_equal(quiet_result.frames.qpos[5], pushed.frames.qpos[5])  # same until the push
    dv = np.array(pushed.frames.com_velocity[-1]) - np.array(quiet_result.frames.com_velocity[-1])
    direction = push.schedule(5)[0][2][:2] / 400.0
    assert dv @ direction > 0.05  # m/s along the push (impulse 16 N·s on ~70 kg: ~0.2 m/s)
    assert abs(direction[0] * dv[1] - direction[1] * dv[0]) < 0.5 * (dv @ direction)


def test_unknown_push_body(quiet):
    with pytest.raises(HbcError, match="push body 'tail'"):
        run_seed(quiet.with_condition(Condition("pushed", {}, Push((0.0,), 1.0, 0.1, "tail"))), 1, 0.01)
