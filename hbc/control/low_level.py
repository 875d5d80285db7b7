"""Low-level controller π(u | s, z): muscle-length PD -> force -> activation -> control."""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.core.config import ControllerConfig
from hbc.model import muscle


class LowLevelController:
    def __init__(self, model: mujoco.MjModel, config: ControllerConfig, timestep: float,
                 believed: muscle.MuscleParams | None = None):
        """believed: the muscles the controller inverts, if not the model's own (a controller
        that does not know of a condition's weakened muscles)."""
        self.params = believed if believed is not None else muscle.MuscleParams.from_model(model)
        self.config = config
        self.timestep = timestep
        self.ids = self.params.ids
        self.act_adr = model.actuator_actadr[self.ids]
        self.span = self.params.length_span

    def desired_force(self, target_length, length, velocity) -> np.ndarray:
        """f = min(0, kp·(l* − l)/l_range − kd·l̇/l_range), or with kd·l̇ not divided (the
        paper's form, kd_per_length_range false): muscles only pull."""
        c = self.config
        if c.kd_per_length_range:
            f = (c.kp * (target_length - length) - c.kd * velocity) / self.span
        else:
            f = c.kp * (target_length - length) / self.span - c.kd * velocity
        return np.minimum(f, 0.0)

    def demanded_activation(self, target_length, length, velocity) -> np.ndarray:
        """The activation each muscle is asked for, unbounded: at or above 1 it is saturated."""
        return muscle.demanded_activation(self.params, self.desired_force(target_length, length, velocity),
                                          length, velocity)

    def control_for(self, demanded, act) -> np.ndarray:
        return muscle.control_for_activation(self.params, muscle.bounded_activation(demanded), act, self.timestep)

    def control(self, target_length, length, velocity, act) -> np.ndarray:
        """Controls in [0, 1] for every muscle; arrays (..., nmuscle)."""
        return self.control_for(self.demanded_activation(target_length, length, velocity), act)

    def control_data(self, target_length, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Controls of one simulation, and the activation each muscle was asked for."""
        demanded = self.demanded_activation(target_length, data.actuator_length[self.ids],
                                            data.actuator_velocity[self.ids])
        return self.control_for(demanded, data.act[self.act_adr]), demanded
