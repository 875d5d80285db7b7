"""The ground reaction under each foot, as a force plate measures it: the force the floor
exerts on the foot in world axes (normal and friction, from every foot-floor contact's full
force), the centre of pressure on the floor and the free moment about the vertical.

Read after mj_step2 (or mj_forward), like every force. The floor is the plane z = 0 of the
world body; a contact's force acts at its position, so on a flat floor the centre of
pressure is the contacts' positions weighted by their vertical forces, and the free moment
is what the forces' horizontal parts (and any torsional friction) turn about the vertical
through it.
"""

from __future__ import annotations

import mujoco
import numpy as np

from hbc.trial.impacts import ground_hits

SIDES = ("right", "left")
# per side and for both feet together: Fx, Fy, Fz (N, world), CoP x, y (m), free moment Tz (N·m)
COMPONENTS = ("fx", "fy", "fz", "cop_x", "cop_y", "tz")


def contact_wrenches(model: mujoco.MjModel, data: mujoco.MjData, contacts) -> tuple[np.ndarray, np.ndarray]:
    """The floor's force (n, 3) and torque (n, 3) on the other geom of each contact, world axes.
    MuJoCo's contact force acts on geom2 along the contact frame, whose normal points from
    geom1 to geom2: on the foot when the floor is geom1, opposite when the foot is."""
    forces, torques = np.zeros((len(contacts), 3)), np.zeros((len(contacts), 3))
    f6 = np.zeros(6)
    for k, i in enumerate(contacts):
        mujoco.mj_contactForce(model, data, int(i), f6)
        frame = data.contact.frame[i].reshape(3, 3)  # rows: normal, tangent 1, tangent 2
        sign = 1.0 if model.geom_bodyid[data.contact.geom1[i]] == 0 else -1.0
        forces[k] = sign * (frame.T @ f6[:3])
        torques[k] = sign * (frame.T @ f6[3:])
    return forces, torques


def foot_reactions(model: mujoco.MjModel, data: mujoco.MjData, foot_bodies: dict[str, np.ndarray]) -> np.ndarray:
    """(3, 6) the right foot's, the left foot's and both feet's COMPONENTS. foot_bodies: side ->
    the ids of that foot's bodies. A foot off the floor has zero force and a NaN centre of
    pressure."""
    hit, bodies = ground_hits(model, data)
    forces, torques = contact_wrenches(model, data, hit)
    positions = data.contact.pos[hit] if len(hit) else np.zeros((0, 3))
    out = np.full((3, 6), np.nan)
    masks = [np.isin(bodies, foot_bodies[side]) for side in SIDES]
    for row, mask in enumerate(masks + [masks[0] | masks[1]]):
        out[row] = reaction(forces[mask], torques[mask], positions[mask])
    return out


def reaction(forces: np.ndarray, torques: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """COMPONENTS of a set of contact forces (n, 3) and torques (n, 3) acting at positions (n, 3)."""
    total = forces.sum(axis=0) if len(forces) else np.zeros(3)
    out = np.array([*total, np.nan, np.nan, 0.0])
    if total[2] <= 1e-9:
        return out
    cop = (forces[:, 2:3] * positions[:, :2]).sum(axis=0) / total[2]
    arm = positions[:, :2] - cop
    out[3:5] = cop
    out[5] = float((arm[:, 0] * forces[:, 1] - arm[:, 1] * forces[:, 0]).sum() + torques[:, 2].sum())
    return out


def foot_bodies_of(profile, model) -> dict[str, np.ndarray]:
    """side -> the ids of that foot's bodies (the profile's feet, by their names' _r/_l suffix)."""
    names = {b: model.body(b).name for b in profile.feet}
    return {"right": np.array([b for b, n in names.items() if n.endswith("_r")], dtype=int),
            "left": np.array([b for b, n in names.items() if n.endswith("_l")], dtype=int)}
