"""Hip exoskeleton: torque actuators at both hip-flexion joints and their weighted PD policy.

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

from .errors import ConfigError, HbcError
from .limits import check_range
from .mj import object_id
from .posture import pelvis_forward, pelvis_forward_local

GAINS = ("kp_e", "kd_e", "kp_t", "kd_t", "w")
SIDES = ("left", "right")


# every setting's range (hbc/limits.py)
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


class ExoPolicy:
    """The policy, vectorised over simulations (leading axis n)."""

    def __init__(self, model: mujoco.MjModel, profile, exo: Exoskeleton):
        self.exo = exo
        self.ids = exo_actuators(model)
        joints = [model.joint(profile.raw["hip_flexion"][s]) for s in SIDES]
        self.qadr = np.array([int(j.qposadr[0]) for j in joints])
        self.dadr = np.array([int(j.dofadr[0]) for j in joints])
        planned = list(profile.planned_qpos)
        # where the planner's z holds each hip-flexion target (-1: not planned, hold q_ref)
        self.z_col = np.array([planned.index(a) if a in planned else -1 for a in self.qadr])
        self.q_ref_hip = profile.q_ref[self.qadr]
        self.pelvis = profile.pelvis
        forward = np.asarray(profile.forward, float)
        self.forward = forward / np.linalg.norm(forward)
        self.left = np.cross([0.0, 0.0, 1.0], self.forward)
        self.forward_local = pelvis_forward_local(model, profile)

    def tilt(self, pelvis_xmat: np.ndarray) -> np.ndarray:
        """Pelvis tilt (rad, anterior positive) from (n, 9) orientation matrices."""
        f = pelvis_forward(pelvis_xmat, self.forward_local)
        return np.arctan2(-f[:, 2], f @ self.forward)

    def tilt_rate(self, pelvis_angvel: np.ndarray) -> np.ndarray:
        """rad/s about the body's left axis: positive tips the pelvis forward."""
        return np.asarray(pelvis_angvel).reshape(-1, 3) @ self.left

    def hip_targets(self, z: np.ndarray) -> np.ndarray:
        z = np.atleast_2d(z)
        return np.where(self.z_col >= 0, z[:, np.maximum(self.z_col, 0)], self.q_ref_hip)

    def torque(self, qpos, qvel, pelvis_xmat, pelvis_angvel, hip_target, tilt_target) -> np.ndarray:
        """(n, 2) torques, left then right."""
        e = self.exo
        q, qd = np.atleast_2d(qpos)[:, self.qadr], np.atleast_2d(qvel)[:, self.dadr]
        joint = e.kp_e * (hip_target - q) - e.kd_e * qd
        tilt = e.kp_t * (np.asarray(tilt_target) - self.tilt(pelvis_xmat)) - e.kd_t * self.tilt_rate(pelvis_angvel)
        tau = (1 - e.w) * joint + e.w * tilt[:, None]
        return np.clip(tau, -e.torque_limit, e.torque_limit)
