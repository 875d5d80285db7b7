"""Replaying recorded frames with mj_forward: do their forces belong to their state?"""

import json

import mujoco
import numpy as np
import pyarrow.parquet as pq

from hbc.model.build import build
from hbc.model.condition import Condition
from hbc.model.device import Exoskeleton, actuator_name
from hbc.model.push import Push
from hbc.records.tables import GROUND_REACTION_COLUMNS
from hbc.trial.frames import ground_contacts
from hbc.trial.ground_reaction import foot_reactions, foot_sides
from hbc.trial.joint_moments import JointMoments
from hbc.trial.loop import push_body


def _condition(row) -> Condition:
    changes = json.loads(row["condition_changes"])
    push = Push.from_spec("push", {k: v for k, v in changes["push"].items() if k != "directions_deg"}) \
        if changes.get("push") else None
    exo = Exoskeleton(**changes["exo"]) if changes.get("exo") else None
    return Condition(row["condition"], changes["muscle_force_scale"], push, exo)


def force_mismatch(trials_path, frames_path) -> dict:
    """Every frame of every trial replayed with mj_forward from its recorded qpos, qvel,
    activation (and exoskeleton torque and push, where the condition has them): the share
    of body-frames whose ground force, and of frames where some muscle force, differs from
    the recorded one by more than 2 % (of at least 20 N and 5 N), and of foot-frames whose
    vertical ground reaction does (of at least 20 N) or, loaded with 20 N or more, whose
    centre of pressure moved 2 mm or more, and of frames where some joint's muscle or net moment
    differs by more than 2 % (of at least 5 N·m for the muscles', 20 N·m for the net moments)."""
    frames = pq.read_table(frames_path).to_pylist()
    bad = total = mbad = mtotal = gbad = gtotal = jbad = 0
    for row in pq.read_table(trials_path).to_pylist():
        condition = _condition(row)
        model, profile, _ = build(row["model"], condition=condition)
        data = mujoco.MjData(model)
        muscles = np.flatnonzero(model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE)
        exo = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, actuator_name(s)) for s in ("left", "right")]
        pushes = condition.push.schedule(row["seed"], profile.forward) if condition.push else []
        pushed = push_body(model, profile, condition.push.body) if condition.push else -1
        feet = foot_sides(profile, model)
        moments = JointMoments(model, exo if condition.exo else None)
        for f in (f for f in frames if f["trial_id"] == row["trial_id"]):
            data.qpos[:], data.qvel[:] = f["qpos"], f["qvel"]
            data.act[model.actuator_actadr[muscles]] = f["activation"]
            if condition.exo:
                data.ctrl[exo] = f["exo_torque"]
            data.xfrc_applied[:] = 0
            if pushes:
                data.xfrc_applied[pushed, :3] = sum((p for t0, t1, p in pushes if t0 <= f["time"] < t1), np.zeros(3))
            mujoco.mj_forward(model, data)
            true = {c["body"]: c["force"] for c in ground_contacts(model, data, profile)}
            recorded = {c["body"]: c["force"] for c in f["contacts"]}
            for body in set(true) | set(recorded):
                e, r = true.get(body, 0.0), recorded.get(body, 0.0)
                total += 1
                bad += not abs(r - e) <= 0.02 * max(e, 20.0)
            replayed = foot_reactions(model, data, feet).ravel()
            stored = np.array([f[c] for c in GROUND_REACTION_COLUMNS], float)
            for side in range(2):
                (fz, x, y), (rz, rx, ry) = replayed[6 * side + 2:6 * side + 5], stored[6 * side + 2:6 * side + 5]
                gtotal += 1
                gbad += not (abs(rz - fz) <= 0.02 * max(fz, 20.0)
                             and (fz < 20.0 or np.hypot(rx - x, ry - y) < 0.002))
            want, got = data.actuator_force[muscles], np.asarray(f["muscle_force"], float)
            mtotal += 1
            mbad += bool(np.any(~(np.abs(got - want) <= 0.02 * np.maximum(np.abs(want), 5.0))))
            # the net moments take the floor contacts' forces through their lever arms; those agree
            # to the contact check's 2 % of 20 N, and with an elliptic cone the solver's stopping
            # point moves them by tenths of a newton between the trial and a replay from another
            # warm start: hence a floor of 20 N·m (0.4 N·m) for the net moments, 5 N·m for the muscles'
            for want, got, floor in zip(moments(data, data.qvel), (f["joint_moment_muscle"], f["joint_moment_net"]),
                                        (5.0, 20.0)):
                got = np.asarray(got, float)
                jbad += bool(np.any(~(np.abs(got - want) <= 0.02 * np.maximum(np.abs(want), floor))))
    return {"body_frames": total, "contact_share": bad / max(total, 1), "frames": mtotal,
            "muscle_share": mbad / max(mtotal, 1), "foot_frames": gtotal,
            "ground_reaction_share": gbad / max(gtotal, 1),
            "moment_share": jbad / max(2 * mtotal, 1)}
