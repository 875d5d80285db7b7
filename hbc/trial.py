"""One seeded trial: place the body, control it, record its frames."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field, fields
from typing import Callable

import mujoco
import numpy as np

from . import support
from .controller_interface import Controller
from .cost import state_from_arrays
from .exo import exo_actuators
from .impacts import GroundTouches, forces_per_body, ground_hits
from .mj import muscle_actuators, object_id
from .model import place_on_ground
from .posture import PostureKinematics, pelvis_forward, pelvis_forward_local
from .profile import Profile
from .trial_setup import TrialSetup

_BAD = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


def _diverged(data: mujoco.MjData) -> bool:
    return any(data.warning[w].number for w in _BAD) or not np.isfinite(data.qpos).all()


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
    contacts: list = field(default_factory=list)  # list of dict(body, part, force, pos)
    plan_cost: list = field(default_factory=list)
    cost: list = field(default_factory=list)  # the balance cost of the frame's own state
    exo_torque: list = field(default_factory=list)  # (2,) N·m left, right; empty without exoskeleton
    exo_power: list = field(default_factory=list)  # (2,) W
    heading: list = field(default_factory=list)  # (2,) the pelvis's forward direction (kept in memory only)

    def drop_incomplete(self) -> None:
        """Drop a last frame whose state was recorded but not its forces."""
        n = len(self.contacts)
        for f in fields(self):
            del getattr(self, f.name)[n:]


@dataclass
class TrialResult:
    frames: Frames
    diverged: bool
    wall_time: float
    steps: int
    touches: GroundTouches  # non-foot body–ground touches of every physics step
    body_weight: float  # N
    # share of controlled steps on which a weakened muscle was asked for activation >= 1
    weakened_saturation: float | None
    plans: int  # plans the controller made


def seeded_start(model, profile: Profile, rng: np.random.Generator, kin: PostureKinematics) -> mujoco.MjData:
    data = mujoco.MjData(model)
    q = profile.q_ref.copy()
    noise = rng.normal(0.0, profile.perturbation_std, profile.nz)
    lo, hi = profile.planned_range.T
    q[profile.planned_qpos] = np.clip(q[profile.planned_qpos] + noise, lo, hi)
    data.qpos[:] = kin.couple(q[None])[0]
    place_on_ground(model, data, profile)
    mujoco.mj_forward(model, data)
    return data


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


class Progress:
    def __init__(self, duration: float, stream=sys.stderr, every: float = 2.0):
        self.duration, self.stream, self.every = duration, stream, every
        self.start = time.perf_counter()
        self.last = -np.inf

    def __call__(self, t: float, best_cost: float, final: bool = False):
        wall = time.perf_counter() - self.start
        if not final and wall - self.last < self.every:
            return
        self.last = wall
        eta = wall / t * (self.duration - t) if t > 0 else float("nan")
        self.stream.write(f"\rsim {t:6.2f}/{self.duration:.2f} s  wall {wall:7.1f} s  "
                          f"ETA {eta:6.0f} s  best cost {best_cost:9.3f}" + ("\n" if final else ""))
        self.stream.flush()


def push_body(model: mujoco.MjModel, profile: Profile, name: str) -> int:
    if name in ("pelvis", "head"):
        return getattr(profile, name)
    return object_id(model, "body", name, f"push body {name!r}")


def run_trial(setup: TrialSetup, controller: Controller, seed: int, duration: float,
              progress: Callable | None = None, stop_requested: Callable[[], bool] | None = None) -> TrialResult:
    """The trial's loop: seeded start, then per physics step the condition's pushes, the
    controller's step, the frame's record and the stop (a diverged state, or
    `stop_after_fall` seconds after the first non-foot touch).
    stop_requested: polled every step; when it says so the trial raises KeyboardInterrupt
    there (a Ctrl-C handler sets it, so the interrupt never lands inside numpy or MuJoCo)."""
    model, profile, config, push = setup.model, setup.profile, setup.config, setup.condition.push
    start_wall = time.perf_counter()
    rng = np.random.default_rng(seed)
    pushes = push.schedule(seed, profile.forward) if push else []
    pushed = push_body(model, profile, push.body) if push else -1
    data = seeded_start(model, profile, rng, setup.kinematics)  # drawn before the planner samples
    controller.reset(data, rng)

    dt = model.opt.timestep
    nsteps = int(round(duration / dt))
    frame_stride = max(1, int(round(1.0 / (config.frame_rate * dt))))
    frames = Frames()
    muscles = muscle_actuators(model)
    act_adr = model.actuator_actadr[muscles]
    exo_ids = exo_actuators(model) if setup.condition.exo else None
    exo_dofs = model.jnt_dofadr[model.actuator_trnid[exo_ids, 0]] if exo_ids is not None else None
    diverged = False
    touches = GroundTouches(model, profile)
    forward_local = pelvis_forward_local(model, profile)

    def heading(d) -> np.ndarray:
        """The pelvis's forward direction, horizontal unit vector (world x, y)."""
        f = pelvis_forward(d.xmat[profile.pelvis], forward_local)[0, :2]
        return f / max(float(np.linalg.norm(f)), 1e-12)

    def record_state():
        """The frame's state, after mj_step1: positions, velocities, activations, CoM, cost."""
        mujoco.mj_subtreeVel(model, data)
        com = data.subtree_com[0].copy()
        frames.time.append(float(data.time))
        frames.com.append(com)
        frames.com_velocity.append(data.subtree_linvel[0, :2].copy())
        frames.support_points.append(support.support_point_positions(profile, data.xpos[None], data.xmat[None])[0])
        frames.qpos.append(data.qpos.copy())
        frames.qvel.append(data.qvel.copy())
        frames.activation.append(data.act[act_adr].astype(np.float32))
        frames.plan_cost.append(controller.plan_cost)
        frames.cost.append(float(setup.cost(state_from_arrays(profile, data.xpos[None], data.xmat[None],
                                                              data.subtree_com[None], data.qpos[None],
                                                              data.subtree_linvel[None, 0, :2],
                                                              data.qvel[None]))[0]))
        frames.heading.append(heading(data))

    def record_forces():
        """The same frame's forces, after mj_step2 (or mj_forward): MuJoCo computes actuator and
        constraint forces there, for the state mj_step1 saw, before it integrates."""
        contacts = ground_contacts(model, data, profile)
        hull, in_contact = support_polygon(profile, frames.support_points[-1], contacts, model)
        frames.contacts.append(contacts)
        frames.points_in_contact.append(in_contact)
        frames.support_centroid.append(support.centroid(hull) if len(hull) else np.full(2, np.nan))
        frames.com_inside.append(support.contains(hull, frames.com[-1][:2]))
        frames.muscle_force.append(data.actuator_force[muscles].astype(np.float32))
        if exo_ids is not None:
            torque = data.actuator_force[exo_ids].copy()
            frames.exo_torque.append(torque.astype(np.float32))
            frames.exo_power.append((torque * frames.qvel[-1][exo_dofs]).astype(np.float32))

    stop_at = np.inf
    step = 0
    for step in range(nsteps):
        if stop_requested is not None and stop_requested():
            raise KeyboardInterrupt
        if pushes:
            force = sum((f for t0, t1, f in pushes if t0 <= data.time < t1), np.zeros(3))
            data.xfrc_applied[pushed, :3] = force
        mujoco.mj_step1(model, data)
        if _diverged(data):  # MuJoCo's auto-reset replaced the state: nothing of it is the trial's
            diverged = True
            break
        controller.step(data)  # the state it plans from is the one mj_step1 left unchanged
        recording = step % frame_stride == 0
        if recording:
            record_state()
        touching = touches.before_forces(data)
        mujoco.mj_step2(model, data)
        if _diverged(data):  # reset inside mj_step2: its contacts and forces are the reset state's
            touches.discard_pending()
            if recording:
                frames.drop_incomplete()
            diverged = True
            break
        touches.after_forces(data)
        if recording:
            record_forces()
        if progress is not None:
            progress(data.time, controller.plan_cost)
        if touching and config.stop_after_fall >= 0 and stop_at == np.inf:
            stop_at = touches.time[0] + config.stop_after_fall
        if data.time >= stop_at:
            break
    if not diverged:
        mujoco.mj_forward(model, data)
        record_state()
        touches.before_forces(data)
        touches.after_forces(data)
        record_forces()
    if progress is not None:
        progress(data.time, controller.plan_cost, final=True)
    return TrialResult(frames=frames, diverged=diverged, wall_time=time.perf_counter() - start_wall,
                       steps=step + 1, touches=touches, weakened_saturation=controller.weakened_saturation(),
                       plans=controller.plans,
                       body_weight=mujoco.mj_getTotalmass(model) * float(np.linalg.norm(model.opt.gravity)))
