"""A trial's frames and their recording: the state after mj_step1, the same frame's forces
after mj_step2 (or mj_forward)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import mujoco
import numpy as np

from hbc.control.cost import state_from_arrays
from hbc.model import support
from hbc.model.device import exo_actuators
from hbc.model.mujoco_tools import muscle_actuators
from hbc.model.posture import pelvis_forward, pelvis_forward_local, pelvis_up_local
from hbc.model.profile import Profile
from hbc.trial.ground_reaction import floor_wrenches, foot_reactions, foot_sides
from hbc.trial.impacts import forces_per_body, ground_hits
from hbc.trial.joint_moments import JointMoments


@dataclass
class Frames:
    """Recorded frames, one entry per frame (lists become Parquet columns)."""

    time: list = field(default_factory=list)
    com: list = field(default_factory=list)
    com_velocity: list = field(default_factory=list)
    support_centroid: list = field(default_factory=list)
    com_inside: list = field(default_factory=list)
    support_points: list = field(default_factory=list)  # (m, 3) positions
    points_in_contact: list = field(default_factory=list)  # (m,) bool
    qpos: list = field(default_factory=list)
    qvel: list = field(default_factory=list)
    muscle_force: list = field(default_factory=list)
    activation: list = field(default_factory=list)
    excitation: list = field(default_factory=list)  # the muscles' controls u, beside their activations
    joint_moment_muscle: list = field(default_factory=list)  # (nv,) hbc/trial/joint_moments.py
    joint_moment_net: list = field(default_factory=list)  # (nv,) inverse dynamics
    contacts: list = field(default_factory=list)  # list of dict(body, part, force, pos)
    plan_cost: list = field(default_factory=list)
    cost: list = field(default_factory=list)  # the balance cost of the frame's own state
    exo_torque: list = field(default_factory=list)  # (2,) N·m left, right; empty without exoskeleton
    exo_power: list = field(default_factory=list)  # (2,) W
    heading: list = field(default_factory=list)  # (2,) the pelvis's forward direction (kept in memory only)
    ground_reaction: list = field(default_factory=list)  # (3, 6) right, left, both: hbc/trial/ground_reaction.py
    pelvis_up: list = field(default_factory=list)  # (3,) its natural-posture up axis, in the world (in memory only)

    def drop_incomplete(self) -> None:
        """Drop a last frame whose state was recorded but not its forces."""
        n = len(self.contacts)
        for f in fields(self):
            del getattr(self, f.name)[n:]


def ground_contacts(model, data, profile: Profile) -> list[dict]:
    """Body–ground contacts, summed per body: body id, region, normal force, mean position.
    The forces are those of the current state only after mj_step2 or mj_forward."""
    per_body = forces_per_body(model, data, *ground_hits(model, data))
    return [dict(body=model.body(b).name, part=profile.body_region[b], force=f,
                 pos=(p / k).tolist()) for b, (f, p, k) in sorted(per_body.items())]


def support_polygon(profile: Profile, points: np.ndarray, contacts: list[dict], model) -> tuple:
    touching = {model.body(c["body"]).id for c in contacts}
    in_contact = np.array([any(b in touching for b in p.contact_bodies) for p in profile.support_points])
    hull = support.convex_hull(points[in_contact, :2]) if in_contact.any() else np.zeros((0, 2))
    return hull, in_contact


class FrameRecorder:
    """Appends one frame in two halves: record_state after mj_step1, record_forces after
    mj_step2 (MuJoCo computes actuator and constraint forces there, for the state mj_step1
    saw, before it integrates)."""

    def __init__(self, setup, controller):
        model = self.model = setup.model
        self.profile, self.cost, self.controller = setup.profile, setup.cost, controller
        self.frames = Frames()
        self.muscles = muscle_actuators(model)
        self.act_adr = model.actuator_actadr[self.muscles]
        self.exo_ids = exo_actuators(model) if setup.condition.exo else None
        self.exo_dofs = model.jnt_dofadr[model.actuator_trnid[self.exo_ids, 0]] if self.exo_ids is not None else None
        self.forward_local = pelvis_forward_local(model, self.profile)
        self.up_local = pelvis_up_local(model, self.profile)
        self.foot_side = foot_sides(self.profile, model)
        self.joint_moments = JointMoments(model, self.exo_ids)

    def heading(self, data) -> np.ndarray:
        """The pelvis's forward direction, horizontal unit vector (world x, y)."""
        f = pelvis_forward(data.xmat[self.profile.pelvis], self.forward_local)[0, :2]
        return f / max(float(np.linalg.norm(f)), 1e-12)

    def record_state(self, data) -> None:
        """The frame's state: positions, velocities, activations, CoM, cost."""
        model, profile, frames = self.model, self.profile, self.frames
        mujoco.mj_subtreeVel(model, data)
        com = data.subtree_com[0].copy()
        frames.time.append(float(data.time))
        frames.com.append(com)
        frames.com_velocity.append(data.subtree_linvel[0, :2].copy())
        frames.support_points.append(support.support_point_positions(profile, data.xpos[None], data.xmat[None])[0])
        frames.qpos.append(data.qpos.copy())
        frames.qvel.append(data.qvel.copy())
        frames.activation.append(data.act[self.act_adr].astype(np.float32))
        frames.excitation.append(data.ctrl[self.muscles].astype(np.float32))
        frames.plan_cost.append(self.controller.plan_cost)
        frames.cost.append(float(self.cost(state_from_arrays(profile, data.xpos[None], data.xmat[None],
                                                             data.subtree_com[None], data.qpos[None],
                                                             data.subtree_linvel[None, 0, :2],
                                                             data.qvel[None]))[0]))
        frames.heading.append(self.heading(data))
        frames.pelvis_up.append(data.xmat[profile.pelvis].reshape(3, 3) @ self.up_local)

    def record_forces(self, data) -> None:
        """The same frame's forces."""
        model, profile, frames = self.model, self.profile, self.frames
        contacts = ground_contacts(model, data, profile)
        hull, in_contact = support_polygon(profile, frames.support_points[-1], contacts, model)
        frames.contacts.append(contacts)
        floor = floor_wrenches(model, data)  # read once: the ground reaction and the joint moments use it
        frames.ground_reaction.append(foot_reactions(model, data, self.foot_side, floor))
        frames.points_in_contact.append(in_contact)
        frames.support_centroid.append(support.centroid(hull) if len(hull) else np.full(2, np.nan))
        frames.com_inside.append(support.contains(hull, frames.com[-1][:2]))
        frames.muscle_force.append(data.actuator_force[self.muscles].astype(np.float32))
        muscle, net = self.joint_moments(data, frames.qvel[-1], floor)
        frames.joint_moment_muscle.append(muscle.astype(np.float32))
        frames.joint_moment_net.append(net.astype(np.float32))
        if self.exo_ids is not None:
            torque = data.actuator_force[self.exo_ids].copy()
            frames.exo_torque.append(torque.astype(np.float32))
            frames.exo_power.append((torque * frames.qvel[-1][self.exo_dofs]).astype(np.float32))
