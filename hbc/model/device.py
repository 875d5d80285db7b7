"""Hip exoskeleton: its settings and its torque actuators at both hip-flexion joints (its
policy, hbc/control/device_policy.py).

Per side i: τ_i = (1 − w)·(kp_e·(q*_i − q_i) − kd_e·q̇_i) + w·(kp_t·(q*_t − q_t) − kd_t·q̇_t),
q_i the hip flexion angle, q_t the pelvis tilt (anterior positive, zero in the natural
standing posture). The planner plans q*_t with the joint targets; q*_i are its hip-flexion
targets. The torque is clipped to ±torque_limit.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from hbc.core.errors import ConfigError, HbcError
from hbc.core.limits import check_range
from hbc.model.mujoco_tools import object_id

GAINS = ("kp_e", "kd_e", "kp_t", "kd_t", "w")
SIDES = ("left", "right")


# every setting's range (hbc/core/limits.py)
EXO_RANGES = {"torque_limit": "torque", "kp_e": "gain", "kd_e": "gain", "kp_t": "gain", "kd_t": "gain",
              "w": "share", "tilt_sigma": "angle", "tilt_range": "angle"}


@dataclass(frozen=True)
class Exoskeleton:
    torque_limit: float = 60.0  # N·m per side
    kp_e: float = 50.0  # N·m/rad on the hip-flexion error
    kd_e: float = 5.0  # N·m·s/rad
    kp_t: float = 200.0  # N·m/rad on the pelvis-tilt error
    kd_t: float = 20.0  # N·m·s/rad
    w: float = 0.5  # weight of the pelvis-tilt term
    tilt_sigma: float = 0.03  # rad, the planner's sampling spread of q*_t
    tilt_range: float = 0.3  # rad, |q*_t| at most this

    @classmethod
    def from_spec(cls, where: str, spec: dict) -> "Exoskeleton":
        known = {f.name for f in dataclasses.fields(cls)}
        for key, value in spec.items():
            if key not in known:
                raise ConfigError(f"unknown config key {where}.{key} (known: {', '.join(sorted(known))})")
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(f"bad config value {where}.{key}={value!r}: expected a number")
        exo = cls(**{k: float(v) for k, v in spec.items()})
        for k, kind in EXO_RANGES.items():
            check_range(f"{where}.{k}", getattr(exo, k), kind, label="bad config value")
        return exo

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def actuator_name(side: str) -> str:
    return f"exo_hip_flexion_{side}"


def add_actuators(spec: mujoco.MjSpec, hip_joints: dict[str, str], exo: Exoskeleton) -> None:
    """A torque motor on each hip-flexion joint, ctrl in N·m within ±torque_limit."""
    names = {j.name for j in spec.joints}
    for side in SIDES:
        joint = hip_joints[side]
        if joint not in names:
            raise HbcError(f"exoskeleton: the model has no hip-flexion joint {joint!r}")
        spec.add_actuator(name=actuator_name(side), target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[1.0] + [0.0] * 9, ctrllimited=True,
                          ctrlrange=[-exo.torque_limit, exo.torque_limit],
                          forcelimited=True, forcerange=[-exo.torque_limit, exo.torque_limit])


def exo_actuators(model: mujoco.MjModel) -> np.ndarray:
    """The exoskeleton's two actuators (left, right)."""
    return np.array([object_id(model, "actuator", actuator_name(s), "exoskeleton (built without its actuators?)")
                     for s in SIDES])
