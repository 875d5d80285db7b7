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
    contacts = np.asarray(contacts, dtype=int)
    local = np.zeros((len(contacts), 6))
    for k, i in enumerate(contacts):
        mujoco.mj_contactForce(model, data, int(i), local[k])
    con = data.contact  # one view of the contact arrays: each access to data.contact builds one
    frames = con.frame[contacts].reshape(-1, 3, 3)  # rows: normal, tangent 1, tangent 2
    sign = np.where(model.geom_bodyid[con.geom1[contacts]] == 0, 1.0, -1.0)[:, None]
    return (sign * np.einsum("nji,nj->ni", frames, local[:, :3]),
            sign * np.einsum("nji,nj->ni", frames, local[:, 3:]))


def floor_wrenches(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, ...]:
    """Every body–floor contact: its body, the floor's force and torque on it (world axes)
    and the contact's position."""
    hit, bodies = ground_hits(model, data)
    forces, torques = contact_wrenches(model, data, hit)
    return bodies, forces, torques, data.contact.pos[hit] if len(hit) else np.zeros((0, 3))


def foot_reactions(model: mujoco.MjModel, data: mujoco.MjData, foot_side: np.ndarray, floor=None) -> np.ndarray:
    """(3, 6) the right foot's, the left foot's and both feet's COMPONENTS. foot_side: every
    body's index in SIDES, -1 off the feet (foot_sides); floor: the frame's floor_wrenches,
    where already read. A foot off the floor has zero force and a NaN centre of pressure."""
    bodies, forces, torques, positions = floor if floor is not None else floor_wrenches(model, data)
    out = np.full((3, 6), np.nan)
    side = foot_side[bodies]
    for row, mask in enumerate((side == 0, side == 1, side >= 0)):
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


def foot_sides(profile, model) -> np.ndarray:
    """Every body's foot, as an index in SIDES (the profile's feet, by their names' _r/_l
    suffix), -1 for a body of neither foot."""
    side = np.full(model.nbody, -1)
    for b in profile.feet:
        name = model.body(b).name
        if name.endswith(("_r", "_l")):
            side[b] = SIDES.index("right" if name.endswith("_r") else "left")
    return side
