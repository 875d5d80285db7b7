"""Joint moments per frame, one entry per degree of freedom (qvel's order):

- the muscles' moments: MuJoCo's actuator forces in joint space (`qfrc_actuator`) less the
  device's share;
- the net moments of inverse dynamics, as a gait lab computes them from measured motion and
  force plates: M(q)·q̈ + c(q, q̇) − Jᵀ·f_ext for the frame's accelerations, where f_ext are
  the loads from outside the body (every body–floor contact's full force and any push). They
  are what everything inside the body supplies: muscles, the device, passive joint and tendon
  forces, joint limits and the models' coupling constraints. On the free joint they are the
  residual forces and moments: zero for a state that obeys the equations of motion, so what
  remains is what the constraint solver left unconverged.

M(q)·q̈ + c is MuJoCo's recursive Newton–Euler pass (`mj_rne`, the core of `mj_inverse`), plus
the joints' armature, which MuJoCo adds to the mass matrix. Read after mj_step2, like every
force: the positions, velocities and accelerations of the frame are then those mj_step1 saw,
except qvel, which mj_step2 has integrated, so the frame's own is passed in.
"""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.trial.ground_reaction import floor_wrenches


class JointMoments:
    def __init__(self, model: mujoco.MjModel, device_actuators=None):
        self.model = model
        self.device = np.asarray(device_actuators if device_actuators is not None else [], dtype=int)
        self.bias = np.zeros(model.nv)
        self.external = np.zeros(model.nv)

    def muscle(self, data: mujoco.MjData) -> np.ndarray:
        """The muscles' generalized forces: qfrc_actuator less the device actuators' rows."""
        out = data.qfrc_actuator.copy()
        for i in self.device:  # actuator_moment is stored by rows, sparse
            start, count = data.moment_rowadr[i], data.moment_rownnz[i]
            columns = data.moment_colind[start:start + count]
            out[columns] -= data.actuator_moment[start:start + count] * data.actuator_force[i]
        return out

    def net(self, data: mujoco.MjData, frame_qvel: np.ndarray, floor=None) -> np.ndarray:
        """M(q)·q̈ + c(q, q̇) − Jᵀ·f_ext of the frame (see the module's text); floor: its
        floor_wrenches, where already read."""
        model = self.model
        integrated = data.qvel.copy()
        data.qvel[:] = frame_qvel
        try:
            mujoco.mj_rne(model, data, 1, self.bias)
        finally:
            data.qvel[:] = integrated
        total = self.bias + model.dof_armature * data.qacc
        self.external[:] = 0.0
        bodies, forces, torques, positions = floor if floor is not None else floor_wrenches(model, data)
        for force, torque, point, body in zip(forces, torques, positions, bodies):
            mujoco.mj_applyFT(model, data, force, torque, point, int(body), self.external)
        pushed = np.flatnonzero(np.any(data.xfrc_applied != 0.0, axis=1))
        for body in pushed:
            mujoco.mj_applyFT(model, data, data.xfrc_applied[body, :3], data.xfrc_applied[body, 3:],
                              data.xipos[body], int(body), self.external)
        return total - self.external

    def __call__(self, data: mujoco.MjData, frame_qvel: np.ndarray, floor=None) -> tuple[np.ndarray, np.ndarray]:
        return self.muscle(data), self.net(data, frame_qvel, floor)
