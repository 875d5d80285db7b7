"""A seeded trial from names to records: build the model, run, find events, write Parquet."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from . import records
from .config import HbcConfig, effective_config
from .errors import HbcError
from .events import fall_events
from .model import Condition, build
from .trial import Progress, run_trial


def trial_id(model: str, condition: str, seed: int) -> str:
    return f"{model}/{condition}/{seed}"


def nonfoot_contact(frames, feet_parts=("foot",)):
    """Per frame: the largest non-foot body–ground force and that contact."""
    force = np.zeros(len(frames.time))
    which = [None] * len(frames.time)
    for i, contacts in enumerate(frames.contacts):
        for c in contacts:
            if c["part"] not in feet_parts and c["force"] >= force[i]:
                force[i], which[i] = max(c["force"], 1e-12), c
    return force, which


def condition_changes(condition: Condition, applied: dict, seed: int) -> dict:
    """What the condition changed in this trial: muscle factors applied, pushes given."""
    changes = {"muscle_force_scale": applied}
    if condition.exo:
        changes["exo"] = condition.exo.to_dict()
    if condition.push:
        changes["push"] = {**condition.push.to_dict(),
                           "directions_deg": np.degrees(condition.push.directions(seed)).round(3).tolist()}
    return changes


def summarise(result, model_name: str, condition: Condition, applied: dict, seed: int,
              duration: float, config: HbcConfig) -> dict:
    f = result.frames
    force, which = nonfoot_contact(f)
    ev = fall_events(np.array(f.time), np.array(f.com_inside, bool), force, result.diverged)
    hit = which[ev.contact_frame] if ev.contact_frame is not None else None
    p = config.planner
    return {
        "trial_id": trial_id(model_name, condition.name, seed), "model": model_name,
        "condition": condition.name,
        "condition_changes": json.dumps(condition_changes(condition, applied, seed), sort_keys=True),
        "seed": seed, "duration": duration, "outcome": ev.outcome, "standing_time": ev.standing_time,
        "fall_onset_time": ev.fall_onset_time, "contact_time": ev.contact_time,
        "fall_duration": ev.fall_duration,
        "contact_body": hit["body"] if hit else None, "contact_body_part": hit["part"] if hit else None,
        "contact_x": hit["pos"][0] if hit else None, "contact_y": hit["pos"][1] if hit else None,
        "contact_z": hit["pos"][2] if hit else None,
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
    """values: settings as a mapping (config file and --set); the profile's settings fill in."""
    if duration <= 0:
        raise HbcError(f"bad value --duration {duration}: must be > 0")
    model, profile, applied = build(model_name, model_path, condition, profile_path)
    config = effective_config(profile.raw.get("settings"), values)
    progress = Progress(duration) if show_progress else None
    result = run_trial(model, profile, config, seed, duration, progress, push=condition.push, exo=condition.exo,
                       stop_requested=stop_requested)
    row = summarise(result, profile.name, condition, applied, seed, duration, config)
    meta = {**frame_metadata(model, profile), "start_support_points": result.start_support_points.tolist()}
    frames = records.with_metadata(records.frames_table(row["trial_id"], result.frames), meta)
    # frames first: a summary file on disk means the whole record is there
    records.write_atomic(frames, records.frames_path(out))
    records.write_atomic(records.with_metadata(records.trial_table([row]), meta), out)
    return row
