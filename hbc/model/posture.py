"""Target postures: planned joint coordinates z -> full joint vector -> muscle lengths."""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.model.mujoco_tools import posed
from hbc.model.profile import Profile


class PostureKinematics:
    def __init__(self, model: mujoco.MjModel, profile: Profile):
        self.model = model
        self.profile = profile
        self.data = mujoco.MjData(model)
        # joint equalities y = y0 + poly(x - x0), applied in model order (chains resolve
        # because a coupled joint never drives another in these models; two passes for safety)
        self.couplings = []
        for e in range(model.neq):
            if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT and model.eq_active0[e]:
                y = model.jnt_qposadr[model.eq_obj1id[e]]
                j2 = model.eq_obj2id[e]
                x = model.jnt_qposadr[j2] if j2 >= 0 else -1
                self.couplings.append((int(y), int(x), model.eq_data[e, :5].copy()))

    def couple(self, qpos: np.ndarray) -> np.ndarray:
        q0 = self.model.qpos0
        for _ in range(2):
            for y, x, a in self.couplings:
                dx = qpos[..., x] - q0[x] if x >= 0 else 0.0
                qpos[..., y] = q0[y] + a[0] + dx * (a[1] + dx * (a[2] + dx * (a[3] + dx * a[4])))
        return qpos

    def target_qpos(self, z: np.ndarray, base: np.ndarray | None = None) -> np.ndarray:
        """(n, nq) postures: base (default q_ref) with the planned joints set to z."""
        z = np.atleast_2d(z)
        base = self.profile.q_ref if base is None else base
        q = np.repeat(base[None, :], len(z), axis=0)
        q[:, self.profile.planned_qpos] = z
        return self.couple(q)

    def actuator_lengths(self, qpos: np.ndarray) -> np.ndarray:
        """(n, nu) actuator lengths at each posture (forward kinematics, no dynamics)."""
        m, d = self.model, self.data
        out = np.empty((len(qpos), m.nu))
        for i, q in enumerate(qpos):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_tendon(m, d)
            mujoco.mj_transmission(m, d)
            out[i] = d.actuator_length
        return out


def pelvis_forward_local(model: mujoco.MjModel, profile: Profile) -> np.ndarray:
    """The pelvis-fixed direction that points along the profile's `forward` in the natural posture."""
    ref = posed(model, profile.q_ref)
    forward = np.asarray(profile.forward, float)
    return ref.xmat[profile.pelvis].reshape(3, 3).T @ (forward / np.linalg.norm(forward))


def pelvis_up_local(model: mujoco.MjModel, profile: Profile) -> np.ndarray:
    """The pelvis-fixed direction that points straight up in the natural posture."""
    return up_local(model, profile, np.array([profile.pelvis]))[0]


def up_local(model: mujoco.MjModel, profile: Profile, bodies: np.ndarray) -> np.ndarray:
    """(k, 3) each body's body-fixed direction that points straight up in the natural posture."""
    return posed(model, profile.q_ref).xmat[bodies].reshape(-1, 3, 3)[:, 2, :].copy()


def pelvis_forward(pelvis_xmat: np.ndarray, forward_local: np.ndarray) -> np.ndarray:
    """(n, 3) world directions of the pelvis-fixed `forward_local` (pelvis_forward_local) from
    (n, 9) or (9,) pelvis orientation matrices."""
    return np.reshape(pelvis_xmat, (-1, 3, 3)) @ forward_local
