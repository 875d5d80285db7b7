"""The learned baselines' environment: the trial's model, seeded start states and cost, gravity
and contacts as loaded. The reward is an alive bonus minus the balance cost per decision, the
usual form for standing and locomotion tasks: with −cost alone every reward is negative and an
episode ends at a fall, so falling at once pays best.

An episode ends at a fall (a body other than the feet touches the ground, or the CoM sinks
below half its start height; with `episode_end: unhealthy` already when the CoM leaves the
feet's support polygon or sinks below `healthy_com_height`) or after `episode_seconds`. The
policy acts every `action_period` seconds and holds its controls in between.
"""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np

from hbc.baselines.sac_settings import SacSettings
from hbc.control.cost import state_from_arrays
from hbc.model import support
from hbc.model.mujoco_tools import muscle_actuators
from hbc.model.start import seeded_start
from hbc.trial.impacts import ground_hits
from hbc.trial.setup import TrialSetup


def observation(model, data, profile) -> np.ndarray:
    """Joint state (without the root's horizontal position), CoM relative to the feet, CoM velocity."""
    mujoco.mj_subtreeVel(model, data)
    points = support.support_point_positions(profile, data.xpos[None], data.xmat[None])[0]
    com = data.subtree_com[0] - np.append(points[:, :2].mean(axis=0), points[:, 2].min())
    return np.concatenate([data.qpos[2:], data.qvel, com, data.subtree_linvel[0, :2]]).astype(np.float32)


def fallen(model, data, profile, start_com_height: float, settings: SacSettings, support_points: np.ndarray) -> bool:
    """A body other than the feet touches the ground, or the CoM has sunk below half its
    starting height; with episode_end `unhealthy`, also the CoM below healthy_com_height of
    its start height or outside the hull of the support points (m, 3), every one whether it
    touches or not. (The evaluation's live polygon would end nearly every episode at once:
    the first steps stand on one foot while the start posture settles.)"""
    if not set(ground_hits(model, data)[1].tolist()) <= set(profile.feet):
        return True
    com = data.subtree_com[0]
    if com[2] < 0.5 * start_com_height:
        return True
    if settings.episode_end == "unhealthy":
        return (com[2] < settings.healthy_com_height * start_com_height
                or not support.contains(support.convex_hull(support_points[:, :2]), com[:2]))
    return False


def controls_of(action, action_map: str = "sigmoid") -> np.ndarray:
    """A policy's actions in [−1, 1] as muscle controls in [0, 1] (SacSettings.action_map)."""
    a = np.asarray(action, float)
    if action_map == "sigmoid":
        return 1.0 / (1.0 + np.exp(-5.0 * (a - 0.5)))
    return np.clip(0.5 * (a + 1.0), 0.0, 1.0)


def reward(settings: SacSettings, cost: float) -> float:
    """The alive bonus less the balance cost of the decision's end state."""
    return settings.alive_bonus - cost


class BalanceEnv(gym.Env):
    def __init__(self, setup: TrialSetup, settings: SacSettings):
        model, profile = setup.model, setup.profile
        self.model, self.profile, self.settings = model, profile, settings
        self.kin = setup.kinematics
        self.cost = setup.cost
        self.muscles = muscle_actuators(model)
        self.substeps = max(1, int(round(settings.action_period / model.opt.timestep)))
        self.rng = np.random.default_rng(settings.seed)
        self.data = seeded_start(model, profile, self.rng, self.kin)
        self.start_height = float(self.data.subtree_com[0, 2])
        n = observation(model, self.data, profile).size
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (len(self.muscles),), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.data = seeded_start(self.model, self.profile, self.rng, self.kin)
        self.start_height = float(self.data.subtree_com[0, 2])
        return observation(self.model, self.data, self.profile), {}

    def step(self, action):
        m, d = self.model, self.data
        d.ctrl[self.muscles] = controls_of(action, self.settings.action_map)
        for _ in range(self.substeps):
            mujoco.mj_step(m, d)
        if not np.isfinite(d.qpos).all():
            return np.zeros(self.observation_space.shape, np.float32), -1e3, True, False, {"diverged": True}
        obs = observation(m, d, self.profile)
        s = state_from_arrays(self.profile, d.xpos[None], d.xmat[None], d.subtree_com[None], d.qpos[None],
                              d.subtree_linvel[None, 0, :2], d.qvel[None])
        reward_ = reward(self.settings, float(self.cost(s)[0]))
        terminated = fallen(m, d, self.profile, self.start_height, self.settings, s.support_points[0])
        truncated = d.time >= self.settings.episode_seconds
        return obs, reward_, terminated, truncated, {}
