"""A trial's row: what it was (model, condition, seed, settings, versions) and what happened
(the events of a fall, its contact, impact, direction and the feet's slide)."""

from __future__ import annotations

import json

import mujoco
import numpy as np

from hbc.model.build import contact_record
from hbc.model.condition import Condition
from hbc.model.mujoco_tools import posed
from hbc.model.profile import CLINICAL_REGION
from hbc.records import environment
from hbc.trial.events import direction_class, fall_direction, fall_events, feet_slide, slips_and_steps
from hbc.trial.standing import is_quiet, standing_measures


def trial_id(model: str, condition: str, seed: int) -> str:
    return f"{model}/{condition}/{seed}"


def condition_changes(condition: Condition, applied: dict, seed: int, forward=(1.0, 0.0)) -> dict:
    """What the condition changed in this trial: muscle factors applied, pushes given (their
    world directions, with the body facing `forward`)."""
    changes = {"muscle_force_scale": applied}
    if condition.exo:
        changes["exo"] = condition.exo.to_dict()
    if condition.push:
        changes["push"] = {**condition.push.to_dict(),
                           "directions_deg": np.degrees(condition.push.directions(seed, forward)).round(3).tolist()}
    return changes


TOUCH_REGIONS = ("head", "pelvis", "hand")  # first touches recorded for hip-fracture and head-injury risk


def contact_site(model, profile, body: int, position, qpos) -> tuple[str | None, float | None]:
    """The clinical site of a contact: on a long bone of the profile's contact_sites, that of
    the nearer end by where the contact point lies between the bone's two joint centres (the
    fraction of the way from the proximal one, at the frame's posture); elsewhere the clinical
    region of the body's region."""
    if body in profile.long_bones:
        proximal, distal, near, far = profile.long_bones[body]
        d = posed(model, qpos)
        a, b = d.xpos[proximal], d.xpos[distal]
        fraction = float((np.asarray(position) - a) @ (b - a) / max(float((b - a) @ (b - a)), 1e-12))
        return (near if fraction < 0.5 else far), fraction
    return CLINICAL_REGION.get(profile.body_region[body]), None


def fall_measures(result, profile) -> dict:
    """The trial row's fall columns: events, contact event, impact measures, direction, slide."""
    f, touches = result.frames, result.touches
    ev = fall_events(np.array(f.time), np.array(f.com_inside, bool), touches.time, touches.force, result.diverged)
    row = {"outcome": ev.outcome, "standing_time": ev.standing_time, "fall_onset_time": ev.fall_onset_time,
           "contact_time": ev.contact_time, "fall_duration": ev.fall_duration,
           "first_touch_time": ev.first_touch_time, "onset_to_touch": None}
    if ev.first_touch_time is not None and ev.fall_onset_time is not None:
        row["onset_to_touch"] = ev.first_touch_time - ev.fall_onset_time
    contact = dict.fromkeys(("contact_body", "contact_body_part", "contact_site", "contact_site_fraction",
                             "contact_x", "contact_y", "contact_z", "contact_force", "contact_force_bw",
                             "impact_velocity_z", "impact_speed", "contact_com_vz"))
    if ev.contact_index is not None:
        k = ev.contact_index
        body, first = touches.body[k], touches.first[touches.body[k]]
        contact.update(
            contact_body=touches.model.body(body).name, contact_body_part=profile.body_region[body],
            contact_x=touches.pos[k][0], contact_y=touches.pos[k][1], contact_z=touches.pos[k][2],
            contact_force=touches.force[k], contact_force_bw=touches.force[k] / result.body_weight,
            impact_velocity_z=float(first.velocity[2]), impact_speed=float(np.linalg.norm(first.velocity)),
            contact_com_vz=float(touches.com_velocity[k][2]))
        frame = min(int(np.searchsorted(f.time, touches.time[k])), len(f.time) - 1)
        contact["contact_site"], contact["contact_site_fraction"] = contact_site(
            touches.model, profile, body, touches.pos[k], f.qpos[frame])
    row.update(contact)
    for region in TOUCH_REGIONS:
        t = touches.first_touch_time([b for b, r in enumerate(profile.body_region) if r == region])
        row[f"{region}_touched"] = t is not None
        row[f"{region}_touch_time"] = t
    row["fall_direction_deg"] = row["fall_direction"] = None
    if ev.onset_frame is not None:
        centroids = np.array(f.support_centroid[: ev.onset_frame + 1])
        live = np.flatnonzero(np.isfinite(centroids).all(axis=1))  # the last polygon with a point in contact
        if len(live):
            angle = fall_direction(f.com[ev.onset_frame][:2], centroids[live[-1]], f.heading[ev.onset_frame])
            row["fall_direction_deg"], row["fall_direction"] = angle, direction_class(angle)
    # the feet's slide up to the first non-foot touch (the whole trial when nothing else touched)
    upto = len(f.time) if ev.first_touch_time is None else int(np.searchsorted(f.time, ev.first_touch_time, "right"))
    upto = max(upto, 1)
    row["foot_slide"], row["stance_spread_change"] = feet_slide(np.array(f.support_points[:upto]))
    row.update(slips_and_steps(np.array(f.support_points[:upto]), np.array(f.points_in_contact[:upto], bool)))
    return row


def quiet_standing(result, profile, row: dict) -> dict:
    """The quiet-standing columns (hbc/trial/standing.py) over the standing stretch, and the
    outcome `quiet` for a trial that stood within every bound."""
    f = result.frames
    measures = standing_measures(f.time, f.support_points, f.points_in_contact, f.pelvis_up, f.heading, f.qpos,
                                 profile.q_ref, profile.measured_joints, np.array(profile.heel_points, dtype=int),
                                 row["standing_time"])
    if row["outcome"] == "stood" and is_quiet(measures, tuple(profile.measured_joints)):
        return {**measures, "outcome": "quiet"}
    return measures


def summarise(result, setup, seed: int, duration: float) -> dict:
    """The trial's row (tables.TRIAL_SCHEMA)."""
    profile, condition, applied, config = setup.profile, setup.condition, setup.applied, setup.config
    p = config.planner
    return {
        "trial_id": trial_id(profile.name, condition.name, seed), "model": profile.name,
        "condition": condition.name,
        "condition_changes": json.dumps(condition_changes(condition, applied, seed, profile.forward), sort_keys=True),
        "perturbation": "pushed" if condition.push else "quiet",
        "seed": seed, "duration": duration, **_fall_and_standing(result, profile),
        "body_weight": result.body_weight,
        "weakened_saturation": result.weakened_saturation,
        "wall_time": result.wall_time, "sim_steps": result.steps, "plans": result.plans,
        "particles": p.particles, "iterations": p.iterations, "horizon": p.horizon,
        "execution": p.execution, "rollout_timestep": p.rollout_timestep,
        "config": json.dumps(config.to_dict(), sort_keys=True), "config_hash": config.digest(),
        "versions": json.dumps(environment.versions(), sort_keys=True),
    }


def _fall_and_standing(result, profile) -> dict:
    row = fall_measures(result, profile)
    return {**row, **quiet_standing(result, profile, row)}


JOINT_TYPES = {int(mujoco.mjtJoint.mjJNT_FREE): "free", int(mujoco.mjtJoint.mjJNT_BALL): "ball",
               int(mujoco.mjtJoint.mjJNT_SLIDE): "slide", int(mujoco.mjtJoint.mjJNT_HINGE): "hinge"}


def frame_metadata(model, profile) -> dict:
    """What the frames' list columns mean, stored with the file."""
    return {
        "muscles": [model.actuator(int(i)).name for i in np.flatnonzero(model.actuator_dyntype == 4)],
        "qpos_joints": [model.joint(j).name for j in range(model.njnt)],
        "qpos_address": [int(a) for a in model.jnt_qposadr],  # each joint's first entry in qpos
        "dof_address": [int(a) for a in model.jnt_dofadr],  # ... in qvel and the joint moments
        "joint_type": [JOINT_TYPES[int(t)] for t in model.jnt_type],
        "support_points": [p.name for p in profile.support_points],
        "forward": [float(x) for x in profile.forward],
        "timestep": model.opt.timestep,
        "contact": contact_record(model),
    }
