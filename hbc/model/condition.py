"""A condition: a named change to the model and the trial (muscles weakened, pushes, the hip
exoskeleton), parsed and checked once, here. The study check, the trial's build and setup and
the summary all read this object; anything it changes is recorded with the trial."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from hbc.core.errors import ConfigError, HbcError
from hbc.model.device import Exoskeleton
from hbc.model.mujoco_tools import object_id
from hbc.model.push import Push

SIDES = ("left", "right")


@dataclass(frozen=True)
class Condition:
    name: str = "healthy"
    # muscle actuator name (or "group.side" of the profile, e.g. rectus_femoris.left) -> factor
    # on its force capacity
    muscle_force_scale: dict[str, float] = field(default_factory=dict)
    push: Push | None = None
    exo: Exoskeleton | None = None  # hip exoskeleton added to the model

    def __post_init__(self):
        where = f"conditions.{self.name}.muscle_force_scale"
        if not isinstance(self.muscle_force_scale, dict):
            raise ConfigError(f"bad config value {where}: expected a mapping")
        for key, factor in self.muscle_force_scale.items():
            if (isinstance(factor, bool) or not isinstance(factor, (int, float))
                    or not (math.isfinite(factor) and factor >= 0)):
                raise ConfigError(f"bad config value {where}.{key}={factor!r}: must be a finite number >= 0")
        object.__setattr__(self, "muscle_force_scale", {str(k): v for k, v in self.muscle_force_scale.items()})

    @classmethod
    def from_spec(cls, name: str, spec: dict | None, optimised_exo: dict | None = None) -> "Condition":
        """A condition of the study config: muscle_force_scale {muscle or group.side: factor},
        push {times, force, duration, body} and exo {torque_limit, gains, ...}, or `optimised`:
        then optimised_exo's settings (the tuned gains; the device's settings for a check)."""
        spec = spec or {}
        push = Push.from_spec(f"conditions.{name}.push", spec["push"]) if spec.get("push") else None
        exo = spec.get("exo")
        if exo == "optimised":
            if optimised_exo is None:
                raise ConfigError(f"conditions.{name}.exo is 'optimised' but the config has no exoskeleton section")
            exo = optimised_exo
        exo = Exoskeleton.from_spec(f"conditions.{name}.exo", exo) if exo is not None else None
        return cls(name, spec.get("muscle_force_scale") or {}, push, exo)

    def muscle_names(self, muscle_groups) -> list[str]:
        """The plain muscle names the condition scales (a model must confirm them), after
        checking its group.side keys against the profile's muscle groups."""
        names = []
        for key in self.muscle_force_scale:
            group, dot, side = key.partition(".")
            if dot and (group not in muscle_groups or side not in SIDES):
                raise ConfigError(f"conditions.{self.name}.muscle_force_scale: the profile has no muscle group {key!r}")
            if not dot:
                names.append(key)
        return names

    def scaled_actuators(self, model, profile) -> list[tuple[list[int], float]]:
        """(actuator ids, factor) per key: a group.side's muscles, or the muscle by its name."""
        self.muscle_names(profile.muscle_groups)
        out = []
        for key, factor in self.muscle_force_scale.items():
            group, dot, side = key.partition(".")
            ids = (list(profile.muscle_groups[group][side]) if dot
                   else [object_id(model, "muscle", key, f"condition {self.name}")])
            out.append((ids, float(factor)))
        return out


INJURY = {"rectus_femoris.left": 0.3}  # the left rectus femoris's force capacity scaled (docs/data.md)
BUILTIN_CONDITIONS = {"healthy": Condition("healthy"), "injured": Condition("injured", INJURY)}


def condition_by_name(name: str) -> Condition:
    if name not in BUILTIN_CONDITIONS:
        raise HbcError(f"unknown condition {name!r} (known: {', '.join(BUILTIN_CONDITIONS)})")
    return BUILTIN_CONDITIONS[name]
