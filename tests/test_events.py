import numpy as np
import pytest

from hbc.events import fall_events

T = np.arange(0, 3.0, 0.002)


def test_quiet_standing_is_stood():
    ev = fall_events(T, np.ones_like(T, bool), np.zeros_like(T))
    assert ev.outcome == "stood" and ev.fall_onset_time is None and ev.standing_time == pytest.approx(T[-1])


def test_fall_onset_is_the_exit_before_the_impact_and_contact_is_the_peak():
    inside = T < 1.0
    inside[(T > 0.4) & (T < 0.5)] = False  # an earlier excursion the CoM came back from
    force = np.zeros_like(T)
    hit = (T >= 1.6) & (T < 1.9)
    force[hit] = 100 + 1000 * np.exp(-((T[hit] - 1.7) / 0.02) ** 2)
    force[T > 2.5] = 5000  # lying on the floor later is not the impact
    ev = fall_events(T, inside, force)
    assert ev.outcome == "fell"
    assert ev.fall_onset_time == pytest.approx(1.0, abs=0.002)
    assert ev.contact_time == pytest.approx(1.7, abs=0.002)
    assert ev.fall_duration == pytest.approx(0.7, abs=0.004)
    assert ev.standing_time == ev.fall_onset_time


def test_touching_the_ground_with_the_com_inside_is_a_fall():
    force = np.where(T > 2.0, 300.0, 0.0)
    ev = fall_events(T, np.ones_like(T, bool), force)
    assert ev.outcome == "fell" and ev.fall_duration == 0.0


def test_com_outside_at_the_end_without_impact_is_a_fall_with_no_contact():
    ev = fall_events(T, T < 2.5, np.zeros_like(T))
    assert ev.outcome == "fell" and ev.contact_time is None
    assert ev.fall_onset_time == pytest.approx(2.5, abs=0.002)


def test_diverged_keeps_its_outcome():
    assert fall_events(T, np.ones_like(T, bool), np.zeros_like(T), diverged=True).outcome == "diverged"
