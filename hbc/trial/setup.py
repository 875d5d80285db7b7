"""One trial setup: the model built for a condition, its profile, the changes applied, the
effective settings and the muscles the low-level controller inverts. Every trial, seed
runner, tuning, benchmark and training starts from one."""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import mujoco

from hbc.control.cost import BalanceCost
from hbc.core.config import HbcConfig, effective_config
from hbc.core.errors import ConfigError
from hbc.model.build import build, load_model, natural_stance, profile_source
from hbc.model.condition import Condition
from hbc.model.muscle import MuscleParams
from hbc.model.posture import PostureKinematics
from hbc.model.profile import Profile


@dataclass(frozen=True)
class TrialSetup:
    model: mujoco.MjModel
    profile: Profile
    condition: Condition
    applied: dict[str, float]  # actuator name -> force factor the condition applied
    config: HbcConfig
    # the muscles the low-level controller inverts: None for the model's own; those of the
    # model before the condition weakened them when the controller does not know of it
    believed: MuscleParams | None
    source: tuple = (None, None, None)  # (model name, model path, profile path) it was built from

    @property
    def weakened(self) -> tuple[str, ...]:
        """The muscles the condition weakened (factor below 1)."""
        return tuple(m for m, factor in self.applied.items() if factor < 1)

    @functools.cached_property
    def kinematics(self) -> PostureKinematics:
        return PostureKinematics(self.model, self.profile)

    @functools.cached_property
    def cost(self) -> BalanceCost:
        height, width = natural_stance(self.model, self.profile)
        return BalanceCost.for_model(self.model, self.profile, self.config.cost, height, width)

    def with_condition(self, condition: Condition) -> "TrialSetup":
        """The same built model under another condition that changes nothing in the model
        (another exoskeleton's gains at the same torque limit, another push)."""
        return dataclasses.replace(self, condition=condition)

    def with_values(self, values: dict | None) -> "TrialSetup":
        """The same model with other settings over the profile's."""
        config = effective_config(self.profile.raw.get("settings"), values)
        check_step_multiples(config, self.model.opt.timestep)
        return dataclasses.replace(self, config=config)


def check_step_multiples(config: HbcConfig, timestep: float) -> None:
    """The planner's times must be whole steps: execution of the model's timestep, horizon and
    terminal time of the rollouts' (they would be rounded silently otherwise)."""
    p = config.planner
    for key, value, step, of in (("planner.execution", p.execution, timestep, "the model's timestep"),
                                 ("planner.horizon", p.horizon, p.rollout_timestep, "planner.rollout_timestep"),
                                 ("planner.terminal_time", p.terminal_time, p.rollout_timestep,
                                  "planner.rollout_timestep")):
        n = round(value / step)
        if abs(n * step - value) > 1e-9 * max(1.0, value):
            raise ConfigError(f"bad config value {key}={value!r}: must be a whole number of steps of {of} "
                              f"({step:g} s), e.g. {max(n, 1) * step:g}")


def prepare(model_name: str | None = None, condition: Condition | None = None, values: dict | None = None,
            model_path=None, profile_path: str | None = None) -> TrialSetup:
    """values: settings as a mapping (a config file and --set); the profile's settings fill in."""
    condition = condition or Condition()
    model, profile, applied = build(model_name, model_path, condition, profile_path)
    config = effective_config(profile.raw.get("settings"), values)
    check_step_multiples(config, model.opt.timestep)
    believed = None
    if not config.controller.knows_injury and any(f < 1 for f in applied.values()):
        believed = MuscleParams.from_model(load_model(profile_source(model_name, profile_path), model_path,
                                                      exo=condition.exo))
    setup = TrialSetup(model, profile, condition, applied, config, believed, (model_name, model_path, profile_path))
    setup.cost  # its terms checked against the profile before any compute
    return setup
