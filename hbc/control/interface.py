"""The interface every controller has (hbc/study/registry.py holds them by name): a trial resets
its controller with the start state and the trial's random stream, then calls `step` on every
physics step, after mj_step1 has computed the muscle lengths and velocities the controls
depend on; `step` writes data.ctrl. The trial loop and the learned baselines depend on this
interface alone, not on the registry that builds controllers (which reaches the baselines)."""

from __future__ import annotations

import math

import mujoco
import numpy as np


class Controller:
    """The interface: reset per trial, then one control step per physics step."""

    plan_cost = math.nan  # the last plan's best cost (planners only), recorded with every frame
    plans = 0  # plans made in the trial (planners only)

    def reset(self, data: mujoco.MjData, rng: np.random.Generator) -> None:
        pass

    def step(self, data: mujoco.MjData) -> None:
        raise NotImplementedError

    def weakened_saturation(self) -> float | None:
        """Share of control steps on which a weakened muscle was asked for activation >= 1
        (None when nothing was weakened or no muscle was driven toward a target)."""
        return None
