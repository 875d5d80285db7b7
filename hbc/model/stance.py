"""The natural standing posture q_ref, balanced over the feet.

A model's keyframe need not stand: MyoFullBody's puts the CoM 5-7 cm behind the centre
of its feet, so it tips backwards under any posture-holding control. With
`posture.lean: auto` the profile's posture is leaned about the ankles (ankles flexed by
δ, the root turned back by δ so the feet stay flat) until the CoM lies over the support
centroid plus `posture.com_offset` metres along the facing direction.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from hbc.core.errors import ProfileError
from hbc.model.mujoco_tools import object_id, posed
from hbc.model.profile import Profile, root_joints
from hbc.model.support import support_point_positions


def _rotate_root(model, q: np.ndarray, axis: np.ndarray, angle: float) -> None:
    for j in root_joints(model):
        adr = model.jnt_qposadr[j]
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            rot = np.zeros(4)
            mujoco.mju_axisAngle2Quat(rot, axis, angle)
            out = np.zeros(4)
            mujoco.mju_mulQuat(out, rot, q[adr + 3: adr + 7])
            q[adr + 3: adr + 7] = out
            return
    d = posed(model, q)
    hinges = [j for j in root_joints(model) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    if not hinges:
        raise ProfileError("posture.lean needs a free root joint or a root hinge about the lateral axis")
    j = max(hinges, key=lambda j: abs(d.xaxis[j] @ axis))
    q[model.jnt_qposadr[j]] += angle * np.sign(d.xaxis[j] @ axis)


def leaned(model, profile: Profile, ankles: list[int], delta: float) -> np.ndarray:
    q = profile.q_ref.copy()
    d = posed(model, q)
    lateral = np.cross([0.0, 0.0, 1.0], profile.forward)
    lateral /= np.linalg.norm(lateral)
    for j in ankles:
        # undo, at the foot, the root's turn by delta about the lateral axis
        q[model.jnt_qposadr[j]] -= delta * np.sign(d.xaxis[j] @ lateral)
    _rotate_root(model, q, lateral, delta)
    return q


def com_offset(model, profile: Profile, q: np.ndarray) -> float:
    """(CoM − support centroid) along the facing direction, at posture q."""
    d = posed(model, q, com=True)
    points = support_point_positions(profile, d.xpos[None], d.xmat[None])[0]
    return float((d.subtree_com[0, :2] - points[:, :2].mean(axis=0)) @ profile.forward[:2])


def ground_gap(model, data, bodies) -> float:
    """Smallest distance from the collision geoms of a body (or of several) to the floor,
    at the positions of `data` (forward kinematics done)."""
    bodies = {int(bodies)} if np.ndim(bodies) == 0 else {int(b) for b in bodies}
    fromto = np.zeros(6)
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] in bodies
             and (model.geom_contype[g] or model.geom_conaffinity[g])]
    if not geoms:
        names = ", ".join(model.body(b).name for b in sorted(bodies))
        raise ProfileError(f"bodies {names} have no collision geoms to stand on")
    # the floor: world geoms these can collide with (a decorative backdrop cannot)
    pairs = [(f, g) for f in range(model.ngeom) if model.geom_bodyid[f] == 0 for g in geoms
             if model.geom_contype[f] & model.geom_conaffinity[g] or model.geom_contype[g] & model.geom_conaffinity[f]]
    if not pairs:
        names = ", ".join(model.body(b).name for b in sorted(bodies))
        raise ProfileError(f"no geom of the world can collide with bodies {names} (contype/conaffinity): no floor")
    gap = min(mujoco.mj_geomDistance(model, data, f, g, FLOOR_REACH, fromto) for f, g in pairs)
    if gap >= FLOOR_REACH:
        raise ProfileError(f"the floor is out of reach: over {FLOOR_REACH:g} m from the model's feet")
    return gap


FLOOR_REACH = 10.0  # m: a model placed farther from its floor than this is an error


def _bisect(f, lo: float, hi: float, iterations: int, no_root: str) -> float:
    """A root of f in [lo, hi] (f changes sign there), else ProfileError(no_root)."""
    f_lo, f_hi = f(lo), f(hi)
    if f_lo * f_hi > 0:
        raise ProfileError(no_root)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        if f_mid * f_lo > 0:
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _id(model, profile: Profile, kind: str, name: str) -> int:
    return object_id(model, kind, name, f"profile {profile.name}", ProfileError)


def flatten_feet(model, profile: Profile, feet: list[dict]) -> Profile:
    """Turn each ankle until its heel and toe bodies are equally far from the floor: a
    keyframe may stand on its forefoot with the heel up (MS-Human-700's does, by 1.3 cm)."""
    q = profile.q_ref.copy()
    d = mujoco.MjData(model)
    for foot in feet:
        adr = model.jnt_qposadr[_id(model, profile, "joint", foot["ankle"])]
        heel, toe = _id(model, profile, "body", foot["heel_body"]), _id(model, profile, "body", foot["toe_body"])

        def tilt(delta):
            d.qpos[:] = q
            d.qpos[adr] += delta
            mujoco.mj_kinematics(model, d)
            return ground_gap(model, d, heel) - ground_gap(model, d, toe)

        if abs(tilt(0.0)) > 1e-4:
            q[adr] += _bisect(tilt, -0.4, 0.4, 40,
                              f"profile {profile.name}: flattening {foot['ankle']}: no solution within [-0.4, 0.4] rad")
    return dataclasses.replace(profile, q_ref=q)


def balanced(model, profile: Profile) -> Profile:
    posture = profile.raw.get("posture") or {}
    if posture.get("flat_feet"):
        profile = flatten_feet(model, profile, posture["flat_feet"])
    if posture.get("lean") != "auto":
        return profile
    names = posture.get("lean_joints")
    if not names:
        raise ProfileError(f"profile {profile.name}: posture.lean auto needs posture.lean_joints (the ankles)")
    ankles = [_id(model, profile, "joint", n) for n in names]
    want = float(posture.get("com_offset", 0.0))

    def off_target(delta):
        return com_offset(model, profile, leaned(model, profile, ankles, delta)) - want

    delta = _bisect(off_target, -0.3, 0.3, 50,
                    f"profile {profile.name}: no lean within ±0.3 rad puts the CoM over the feet")
    return dataclasses.replace(profile, q_ref=leaned(model, profile, ankles, delta))
