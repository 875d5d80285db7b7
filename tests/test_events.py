import numpy as np
import pytest

from hbc.trial.events import direction_class, fall_direction, fall_events, feet_slide, slips_and_steps

T = np.arange(0, 3.0, 0.002)  # frames at 500 Hz
STEPS = np.arange(0, 3.0, 0.001)  # physics steps at 1 kHz
NONE = np.zeros(0)


def touches(force):
    """The touch series of a per-step force: the steps with a non-foot touch."""
    hit = force > 0
    return STEPS[hit], force[hit]


def test_quiet_standing_is_stood():
    ev = fall_events(T, np.ones_like(T, bool), NONE, NONE)
    assert ev.outcome == "stood" and ev.fall_onset_time is None and ev.standing_time == pytest.approx(T[-1])
    assert ev.first_touch_time is None


def test_fall_onset_is_the_exit_before_the_impact_and_contact_is_the_peak():
    inside = T < 1.0
    inside[(T > 0.4) & (T < 0.5)] = False  # an earlier excursion the CoM came back from
    force = np.zeros_like(STEPS)
    hit = (STEPS >= 1.6) & (STEPS < 1.9)
    force[hit] = 100 + 1000 * np.exp(-((STEPS[hit] - 1.7) / 0.02) ** 2)
    force[STEPS > 2.5] = 5000  # lying on the floor later is not the impact
    ev = fall_events(T, inside, *touches(force))
    assert ev.outcome == "fell"
    assert ev.fall_onset_time == pytest.approx(1.0, abs=0.002)
    assert ev.first_touch_time == pytest.approx(1.6, abs=0.001)
    assert ev.contact_time == pytest.approx(1.7, abs=0.001)
    assert ev.fall_duration == pytest.approx(0.7, abs=0.003)
    assert ev.standing_time == ev.fall_onset_time
    assert T[ev.onset_frame] == pytest.approx(ev.fall_onset_time)


def test_a_peak_between_two_frames_is_the_contact_event():
    force = np.zeros_like(STEPS)
    force[(STEPS > 1.2) & (STEPS < 1.3)] = 200.0
    peak = int(np.argmin(np.abs(STEPS - 1.251)))  # an odd millisecond: on no frame
    force[peak] = 9000.0
    ev = fall_events(T, T < 1.0, *touches(force))
    assert ev.contact_time == pytest.approx(STEPS[peak])
    assert not np.isclose(T, ev.contact_time).any()


def test_touching_the_ground_with_the_com_inside_is_a_fall():
    force = np.where(STEPS > 2.0, 300.0, 0.0)
    ev = fall_events(T, np.ones_like(T, bool), *touches(force))
    assert ev.outcome == "fell" and ev.fall_duration == 0.0


def test_one_touch_between_frames_is_not_standing():
    force = np.zeros_like(STEPS)
    force[1501] = 50.0  # t = 1.501 s, between the frames at 1.500 and 1.502
    ev = fall_events(T, np.ones_like(T, bool), *touches(force))
    assert ev.outcome == "fell" and ev.first_touch_time == pytest.approx(1.501)


def test_com_outside_at_the_end_without_impact_is_a_fall_with_no_contact():
    ev = fall_events(T, T < 2.5, NONE, NONE)
    assert ev.outcome == "fell" and ev.contact_time is None
    assert ev.fall_onset_time == pytest.approx(2.5, abs=0.002)


def test_diverged_keeps_its_outcome():
    assert fall_events(T, np.ones_like(T, bool), NONE, NONE, diverged=True).outcome == "diverged"


@pytest.mark.parametrize("offset, angle, label", [
    ((0.0, -0.1), 0.0, "forward"),  # the body faces -y
    ((0.0, 0.1), 180.0, "backward"),
    ((0.1, 0.0), 90.0, "left"),     # facing -y, the body's left is +x (z up)
    ((-0.1, 0.0), -90.0, "right"),
    ((0.1, -0.11), 42.27, "forward"),
    ((0.1, -0.09), 48.0, "left"),
    ((-0.1, -0.09), -48.0, "right"),
])
def test_fall_direction_is_relative_to_the_body(offset, angle, label):
    got = fall_direction(np.array([0.3, 0.2]) + offset, [0.3, 0.2], heading=[0.0, -1.0])
    assert abs((got - angle + 180) % 360 - 180) < 0.5
    assert direction_class(got) == label


def test_feet_slide_and_spread():
    start = np.array([[0.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.2, 0.0, 0.0], [0.2, 0.2, 0.0]])
    apart = start.copy()
    apart[2:, 0] += 0.3  # the right foot slides 30 cm away: a split
    moved, spread = feet_slide(np.stack([start, start, apart]))
    assert moved == pytest.approx(0.3)
    assert spread == pytest.approx(np.hypot(0.5, 0.2) - np.hypot(0.2, 0.2))
    assert feet_slide(np.stack([start, start])) == (0.0, 0.0)


def test_slips_told_from_steps():
    n = 50
    heel = np.zeros((n, 3))
    toe = np.tile([0.2, 0.0, 0.0], (n, 1))
    touching = np.ones((n, 2), bool)
    heel[10:20, 0] = np.linspace(0.0, 0.03, 10)  # slides 3 cm on the floor ...
    heel[20:, 0] = 0.03
    heel[30:35, 2] = 0.04  # ... then lifts off and is set down 5 cm further on
    heel[30:35, 0] = np.linspace(0.03, 0.08, 5)
    heel[35:, 0] = 0.08
    touching[30:35, 0] = False
    got = slips_and_steps(np.stack([heel, toe], axis=1), touching)
    assert got["foot_slip"] == pytest.approx(0.03)
    assert got["foot_step"] == pytest.approx(0.05)
    assert got["foot_steps"] == 1
    # a heel that rolls up while its foot still touches is not planted: no slip counted
    rolled = heel.copy()
    rolled[30:35, 2] = 0.04
    touching[:] = True
    got = slips_and_steps(np.stack([rolled, toe], axis=1), touching)
    assert got["foot_slip"] == pytest.approx(0.03) and got["foot_steps"] == 1
    still = slips_and_steps(np.stack([toe, toe], axis=1), np.ones((n, 2), bool))
    assert still == {"foot_slip": 0.0, "foot_step": 0.0, "foot_steps": 0}
