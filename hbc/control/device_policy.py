"""The hip exoskeleton's weighted PD policy (the device, hbc/model/device.py).

Per side i: τ_i = (1 − w)·(kp_e·(q*_i − q_i) − kd_e·q̇_i) + w·(kp_t·(q*_t − q_t) − kd_t·q̇_t),
q_i the hip flexion angle, q_t the pelvis tilt (anterior positive, zero in the natural
standing posture). The planner plans q*_t with the joint targets; q*_i are its hip-flexion
targets. The torque is clipped to ±torque_limit.
"""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.model.device import SIDES, Exoskeleton, exo_actuators
from hbc.model.posture import pelvis_forward, pelvis_forward_local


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
