"""A trial's start state: the natural posture with the planned joints perturbed by the seed's
noise, placed on the ground."""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.model.build import place_on_ground
from hbc.model.posture import PostureKinematics
from hbc.model.profile import Profile


def seeded_start(model, profile: Profile, rng: np.random.Generator, kin: PostureKinematics) -> mujoco.MjData:
    data = mujoco.MjData(model)
    q = profile.q_ref.copy()
    noise = rng.normal(0.0, profile.perturbation_std, profile.nz)
    lo, hi = profile.planned_range.T
    q[profile.planned_qpos] = np.clip(q[profile.planned_qpos] + noise, lo, hi)
    data.qpos[:] = kin.couple(q[None])[0]
    place_on_ground(model, data, profile)
    mujoco.mj_forward(model, data)
    return data
