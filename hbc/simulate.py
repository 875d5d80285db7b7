"""A seeded trial from names to records: build the model, run, find events, write Parquet."""

from __future__ import annotations

import json
import uuid
from pathlib import Path

import numpy as np

from . import records
from .config import HbcConfig, effective_config
from .errors import HbcError
from .events import MIN_DURATION, direction_class, fall_direction, fall_events, feet_slide
from .model import Condition, build
from .trial import Progress, run_trial


def trial_id(model: str, condition: str, seed: int) -> str:
    return f"{model}/{condition}/{seed}"


def weakened(applied: dict[str, float]) -> tuple[str, ...]:
    """The muscles a condition weakened (factor below 1), from its applied changes."""
    return tuple(m for m, factor in applied.items() if factor < 1)


def believed_muscles(config: HbcConfig, applied: dict, condition: Condition, model_name, model_path, profile_path):
    """The muscles the controller inverts: None (the model's own) unless the controller does
    not know of the condition's weakened muscles; then those of the model before it weakened them."""
    if config.controller.knows_injury or not weakened(applied):
        return None
    from .model import load_model, profile_source
    from .muscle import MuscleParams

    return MuscleParams.from_model(load_model(profile_source(model_name, profile_path), model_path, exo=condition.exo))


def condition_changes(condition: Condition, applied: dict, seed: int) -> dict:
    """What the condition changed in this trial: muscle factors applied, pushes given."""
    changes = {"muscle_force_scale": applied}
    if condition.exo:
        changes["exo"] = condition.exo.to_dict()
    if condition.push:
        changes["push"] = {**condition.push.to_dict(),
                           "directions_deg": np.degrees(condition.push.directions(seed)).round(3).tolist()}
    return changes


TOUCH_REGIONS = ("head", "pelvis", "hand")  # first touches recorded for hip-fracture and head-injury risk


def fall_measures(result, profile) -> dict:
    """The trial row's fall columns: events, contact event, impact measures, direction, slide."""
    f, touches = result.frames, result.touches
    ev = fall_events(np.array(f.time), np.array(f.com_inside, bool), touches.time, touches.force, result.diverged)
    row = {"outcome": ev.outcome, "standing_time": ev.standing_time, "fall_onset_time": ev.fall_onset_time,
           "contact_time": ev.contact_time, "fall_duration": ev.fall_duration,
           "first_touch_time": ev.first_touch_time, "onset_to_touch": None}
    if ev.first_touch_time is not None and ev.fall_onset_time is not None:
        row["onset_to_touch"] = ev.first_touch_time - ev.fall_onset_time
    contact = dict.fromkeys(("contact_body", "contact_body_part", "contact_x", "contact_y", "contact_z",
                             "contact_force", "contact_force_bw", "impact_velocity_z", "impact_speed",
                             "contact_com_vz"))
    if ev.contact_index is not None:
        k = ev.contact_index
        body, first = touches.body[k], touches.first[touches.body[k]]
        contact.update(
            contact_body=touches.model.body(body).name, contact_body_part=profile.body_region[body],
            contact_x=touches.pos[k][0], contact_y=touches.pos[k][1], contact_z=touches.pos[k][2],
            contact_force=touches.force[k], contact_force_bw=touches.force[k] / result.body_weight,
            impact_velocity_z=float(first.velocity[2]), impact_speed=float(np.linalg.norm(first.velocity)),
            contact_com_vz=float(touches.com_velocity[k][2]))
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
    row["foot_slide"], row["stance_spread_change"] = feet_slide(np.array(f.support_points[: max(upto, 1)]))
    return row


def summarise(result, profile, condition: Condition, applied: dict, seed: int,
              duration: float, config: HbcConfig) -> dict:
    """The trial's row (records.TRIAL_SCHEMA)."""
    p = config.planner
    return {
        "trial_id": trial_id(profile.name, condition.name, seed), "model": profile.name,
        "condition": condition.name,
        "condition_changes": json.dumps(condition_changes(condition, applied, seed), sort_keys=True),
        "perturbation": "pushed" if condition.push else "quiet",
        "seed": seed, "duration": duration, **fall_measures(result, profile),
        "weakened_saturation": result.weakened_saturation,
        "wall_time": result.wall_time, "sim_steps": result.steps,
        "particles": p.particles, "iterations": p.iterations, "horizon": p.horizon,
        "execution": p.execution, "rollout_timestep": p.rollout_timestep,
        "config": json.dumps(config.to_dict(), sort_keys=True), "config_hash": config.digest(),
        "versions": json.dumps(records.package_versions(), sort_keys=True),
    }


def frame_metadata(model, profile) -> dict:
    """What the frames' list columns mean, stored with the file."""
    return {
        "muscles": [model.actuator(int(i)).name for i in np.flatnonzero(model.actuator_dyntype == 4)],
        "qpos_joints": [model.joint(j).name for j in range(model.njnt)],
        "support_points": [p.name for p in profile.support_points],
        "forward": [float(x) for x in profile.forward],
        "timestep": model.opt.timestep,
    }


def simulate(model_name: str, condition: Condition, seed: int, duration: float, values: dict | None,
             out: str | Path, model_path=None, profile_path=None, show_progress: bool = True,
             stop_requested=None) -> dict:
    """values: settings as a mapping (config file and --set); the profile's settings fill in.
    Writes out and its frames file together: both or neither, and both carry one record id."""
    check_duration(duration)
    check_seed(seed)
    for path in (out, records.frames_path(out)):
        records.writable(path)
    model, profile, applied = build(model_name, model_path, condition, profile_path)
    config = effective_config(profile.raw.get("settings"), values)
    progress = Progress(duration) if show_progress else None
    result = run_trial(model, profile, config, seed, duration, progress, push=condition.push, exo=condition.exo,
                       stop_requested=stop_requested, weakened=weakened(applied),
                       believed=believed_muscles(config, applied, condition, model_name, model_path, profile_path))
    row = summarise(result, profile, condition, applied, seed, duration, config)
    meta = {**frame_metadata(model, profile), "start_support_points": result.start_support_points.tolist(),
            "record_id": uuid.uuid4().hex}
    frames = records.with_metadata(records.frames_table(row["trial_id"], result.frames), meta)
    summary = records.with_metadata(records.trial_table([row]), meta)
    records.atomic_writes([(records.frames_path(out), records.parquet_writer(frames)),
                           (out, records.parquet_writer(summary))])
    return row


SEED_MAX = 2**63 - 1  # seeds are stored as int64


def check_duration(duration: float) -> None:
    if not (np.isfinite(duration) and duration >= MIN_DURATION):
        raise HbcError(f"bad value --duration {duration}: must be a finite number of seconds >= {MIN_DURATION} "
                       "(the body settles onto the floor over its first ~30 ms)")


def check_seed(seed: int) -> None:
    if not (isinstance(seed, int) and 0 <= seed <= SEED_MAX):
        raise HbcError(f"bad value --seed {seed}: must be an integer in [0, 2**63 - 1]")
