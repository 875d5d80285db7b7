"""A diverging simulation is recorded as diverged and the trial ends there. MuJoCo resets a
state whose positions, velocities (mj_step1) or accelerations (mj_step2) go bad, so nothing
read after the reset belongs to the trial: no frame, no touch."""

from dataclasses import fields

import mujoco
import numpy as np
import pytest

from hbc.study.runner import run_seed
from hbc.trial import loop
from hbc.trial.impacts import GroundTouches
from hbc.trial.setup import prepare
from hbc.trial.summary import summarise

FAST = {"planner": {"particles": 4, "top_k": 2, "horizon": 0.02, "execution": 0.02, "threads": 1}}


@pytest.fixture(scope="module")
def setup():
    return prepare("myofullbody", values=FAST)


def _spoil_at(monkeypatch, name, call, spoil):
    """mujoco.<name> spoils the state on its call-th call, before running; returns the times
    of the calls."""
    real, times = getattr(mujoco, name), []

    def step(m, d):
        times.append(float(d.time))
        if len(times) == call:
            spoil(d)
        real(m, d)
    monkeypatch.setattr(mujoco, name, step)
    return times


def _stride(setup):
    return max(1, round(1.0 / (setup.config.frame_rate * setup.model.opt.timestep)))


def _assert_whole_frames(frames, n):
    lengths = {f.name: len(getattr(frames, f.name)) for f in fields(frames) if not f.name.startswith("exo_")}
    assert set(lengths.values()) == {n}, lengths


def test_bad_accelerations_in_contact_end_the_trial_without_the_reset_states_forces(setup, monkeypatch):
    class FeetCount(GroundTouches):  # the feet's ground contacts stand in for a fallen body's
        def __init__(self, model, profile):
            super().__init__(model, profile)
            self.nonfoot[list(profile.feet)] = True

    monkeypatch.setattr(loop, "GroundTouches", FeetCount)
    k = 3 * _stride(setup)  # a recorded step, the 4th frame
    times = _spoil_at(monkeypatch, "mj_step2", k + 1, lambda d: d.xfrc_applied.__setitem__((1, 0), np.nan))
    result = run_seed(setup, 1, 0.1)
    assert result.diverged and len(times) == k + 1
    assert result.frames.time[-1] < times[k]
    _assert_whole_frames(result.frames, 3)
    assert len(result.touches.time) == k and times[k] not in result.touches.time
    assert summarise(result, setup, 1, 0.1)["outcome"] == "diverged"


def test_bad_velocities_end_the_trial_before_the_controller_sees_the_reset_state(setup, monkeypatch):
    k = 2 * _stride(setup)  # a recorded step, the 3rd frame
    times = _spoil_at(monkeypatch, "mj_step1", k + 1, lambda d: d.qvel.__setitem__(0, np.nan))
    result = run_seed(setup, 2, 0.1)
    assert result.diverged and len(times) == k + 1
    _assert_whole_frames(result.frames, 2)
    assert result.frames.time[-1] < times[k]
