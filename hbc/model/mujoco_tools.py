"""Small MuJoCo helpers used across hbc: a name's id (or a one-line error), the kinematics
of a posture, and which actuators are muscles."""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.core.errors import HbcError

_OBJECTS = {"body": mujoco.mjtObj.mjOBJ_BODY, "joint": mujoco.mjtObj.mjOBJ_JOINT,
            "site": mujoco.mjtObj.mjOBJ_SITE, "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR,
            "muscle": mujoco.mjtObj.mjOBJ_ACTUATOR}


def object_id(model: mujoco.MjModel, kind: str, name: str, where: str, error: type[HbcError] = HbcError) -> int:
    """The id of the body, joint, site or actuator called name; `where: the model has no
    <kind> named <name>` otherwise."""
    i = mujoco.mj_name2id(model, _OBJECTS[kind], str(name))
    if i < 0:
        raise error(f"{where}: the model has no {kind} named {name!r}")
    return i


def posed(model: mujoco.MjModel, qpos: np.ndarray, com: bool = False) -> mujoco.MjData:
    """A fresh MjData at qpos with its forward kinematics done (and the CoM, if asked)."""
    d = mujoco.MjData(model)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(model, d)
    if com:
        mujoco.mj_comPos(model, d)
    return d


def joint_widths(joint_type) -> tuple[int, int]:
    """(qpos, dof) entries of a joint of this type: free 7 and 6, ball 4 and 3, else 1 and 1."""
    return {int(mujoco.mjtJoint.mjJNT_FREE): (7, 6), int(mujoco.mjtJoint.mjJNT_BALL): (4, 3)}.get(int(joint_type), (1, 1))


def muscle_actuators(model: mujoco.MjModel) -> np.ndarray:
    """Actuator ids of the muscles (muscle gain and muscle activation dynamics)."""
    return np.flatnonzero((model.actuator_gaintype == mujoco.mjtGain.mjGAIN_MUSCLE)
                          & (model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE))
