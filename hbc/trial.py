"""One seeded trial: place the body, plan and control it, record frames."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from typing import Callable

import mujoco
import numpy as np

from . import support
from .config import HbcConfig
from .controller import LowLevelController
from .errors import HbcError
from .exo import ExoPolicy, Exoskeleton
from .cost import BalanceCost, state_from_arrays, support_point_positions
from .impacts import GroundTouches, forces_per_body, ground_hits
from .model import place_on_ground
from .planner import MPPI
from .posture import PostureKinematics, pelvis_forward_local
from .profile import Profile
from .push import Push
from .rollout import Rollouts

_BAD = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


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


@dataclass
class TrialResult:
    frames: Frames
    diverged: bool
    wall_time: float
    start_support_points: np.ndarray
    steps: int
    touches: GroundTouches  # non-foot body–ground touches of every physics step
    body_weight: float  # N
    # share of controlled steps on which a weakened muscle was asked for activation >= 1
    weakened_saturation: float | None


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
    touching = {mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, c["body"]) for c in contacts}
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
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if body < 0:
        raise HbcError(f"push body {name!r}: the model has no such body")
    return body


def standing_height(model: mujoco.MjModel, profile: Profile) -> float:
    """Head height above the feet in the natural standing posture (the cost's C_H target)."""
    ref = mujoco.MjData(model)
    ref.qpos[:] = profile.q_ref
    place_on_ground(model, ref, profile)
    mujoco.mj_kinematics(model, ref)
    ref_points = support_point_positions(profile, ref.xpos[None], ref.xmat[None])[0]
    return float(ref.xpos[profile.head, 2] - ref_points[:, 2].mean())


CONTROLS = ("hbc", "passive", "posture")


def run_trial(model: mujoco.MjModel, profile: Profile, config: HbcConfig, seed: int, duration: float,
              progress: Callable | None = None, push: Push | None = None,
              exo: Exoskeleton | None = None, stop_requested: Callable[[], bool] | None = None,
              controls: str | Callable[[mujoco.MjData], np.ndarray] = "hbc",
              weakened: tuple[str, ...] = (), believed=None) -> TrialResult:
    """stop_requested: polled every step; when it says so the trial raises KeyboardInterrupt
    there (a Ctrl-C handler sets it, so the interrupt never lands inside numpy or MuJoCo).
    controls: "hbc" (the planner over the low-level controller), the baselines "passive" (no
    muscle control) and "posture" (the low-level controller holding the natural posture,
    no planner), or a policy of one's own: data -> muscle controls, called every step.
    weakened: muscle actuators the condition weakened, whose saturation is counted.
    believed: the muscle parameters the low-level controllers invert, if not the model's own."""
    if isinstance(controls, str) and controls not in CONTROLS:
        raise HbcError(f"unknown controls {controls!r} (known: {', '.join(CONTROLS)}, or a policy)")
    planning = controls == "hbc"
    start_wall = time.perf_counter()
    rng = np.random.default_rng(seed)
    pushes = push.schedule(seed) if push else []
    pushed = push_body(model, profile, push.body) if push else -1
    kin = PostureKinematics(model, profile)
    data = seeded_start(model, profile, rng, kin)

    cost = BalanceCost(profile, config.cost, standing_height(model, profile))
    controller = LowLevelController(model, config.controller, model.opt.timestep, believed)
    policy = ExoPolicy(model, profile, exo) if exo else None
    rollouts = Rollouts(model, profile, config, cost, policy, believed)
    lo, hi = profile.planned_range.T
    sigma0 = profile.planned_sigma
    nzp = profile.nz  # z = planned joint targets, then the pelvis-tilt target with an exoskeleton
    if exo:
        lo, hi = np.append(lo, -exo.tilt_range), np.append(hi, exo.tilt_range)
        sigma0 = np.append(sigma0, exo.tilt_sigma)
    planner = MPPI(config.planner, sigma0, lo, hi, rng)

    dt = model.opt.timestep
    nsteps = int(round(duration / dt))
    exec_steps = max(1, int(round(config.planner.execution / dt)))
    frame_stride = max(1, int(round(1.0 / (config.frame_rate * dt))))
    nstate = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION)
    state = np.empty(nstate)
    mean = profile.q_ref[profile.planned_qpos].copy()
    if exo:
        mean = np.append(mean, 0.0)
    sigma = None
    target_length = None
    exo_target = None
    best_cost = float("nan")
    frames = Frames()
    start_points = support_point_positions(profile, data.xpos[None], data.xmat[None])[0]
    diverged = False
    ids = controller.ids
    if controls == "posture":
        target_length = kin.actuator_lengths(kin.target_qpos(profile.q_ref[profile.planned_qpos][None]))[0, ids]

    def exo_targets(z):
        return (policy.hip_targets(z[:, :nzp]), z[:, nzp]) if policy else None

    def plan():
        nonlocal mean, sigma, target_length, best_cost, exo_target
        applied = data.xfrc_applied.copy()
        data.xfrc_applied[:] = 0  # a push is a disturbance the planner does not know of
        mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        data.xfrc_applied[:] = applied

        def score(z):
            return rollouts.costs(state, kin.actuator_lengths(kin.target_qpos(z[:, :nzp]))[:, ids],
                                  exo_targets=exo_targets(z))

        result = planner.optimise(score, mean, sigma if config.planner.warm_start else None)
        if config.planner.warm_start:
            mean, sigma = result.mean, None
        best_cost = result.best_cost
        target_length = kin.actuator_lengths(kin.target_qpos(result.mean[None, :nzp]))[0, ids]
        exo_target = exo_targets(result.mean[None])

    touches = GroundTouches(model, profile)
    forward_local = pelvis_forward_local(model, profile)

    def heading(d) -> np.ndarray:
        """The pelvis's forward direction, horizontal unit vector (world x, y)."""
        f = (d.xmat[profile.pelvis].reshape(3, 3) @ forward_local)[:2]
        return f / max(float(np.linalg.norm(f)), 1e-12)

    def record_state():
        """The frame's state, after mj_step1: positions, velocities, activations, CoM, cost."""
        mujoco.mj_subtreeVel(model, data)
        com = data.subtree_com[0].copy()
        frames.time.append(float(data.time))
        frames.com.append(com)
        frames.com_velocity.append(data.subtree_linvel[0, :2].copy())
        frames.support_points.append(support_point_positions(profile, data.xpos[None], data.xmat[None])[0])
        frames.qpos.append(data.qpos.copy())
        frames.qvel.append(data.qvel.copy())
        frames.activation.append(data.act[controller.act_adr].astype(np.float32))
        frames.plan_cost.append(best_cost)
        frames.cost.append(float(cost(state_from_arrays(profile, data.xpos[None], data.xmat[None],
                                                        data.subtree_com[None], data.qpos[None],
                                                        data.subtree_linvel[None, 0, :2]))[0]))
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
        frames.muscle_force.append(data.actuator_force[ids].astype(np.float32))
        if policy:
            torque = data.actuator_force[policy.ids].copy()
            frames.exo_torque.append(torque.astype(np.float32))
            frames.exo_power.append((torque * frames.qvel[-1][policy.dadr]).astype(np.float32))

    # positions in the controlled muscles of those the condition weakened
    watched = np.flatnonzero(np.isin(ids, [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, m)
                                           for m in weakened]))
    saturated_steps = controlled_steps = 0
    stop_at = np.inf
    step = 0
    for step in range(nsteps):
        if stop_requested is not None and stop_requested():
            raise KeyboardInterrupt
        if pushes:
            force = sum((f for t0, t1, f in pushes if t0 <= data.time < t1), np.zeros(3))
            data.xfrc_applied[pushed, :3] = force
        if planning and step % exec_steps == 0:
            plan()
        mujoco.mj_step1(model, data)
        recording = step % frame_stride == 0
        if recording:
            record_state()
        touching = touches.before_forces(data)
        if target_length is not None:
            data.ctrl[ids], demanded = controller.control_data(target_length, data)
            if len(watched):
                saturated_steps += bool((demanded[watched] >= 1.0).any())
                controlled_steps += 1
        elif controls == "passive":
            data.ctrl[ids] = 0.0
        else:
            data.ctrl[ids] = controls(data)
        if policy:
            data.ctrl[policy.ids] = policy.torque(data.qpos, data.qvel, data.xmat[profile.pelvis],
                                                  data.cvel[profile.pelvis, :3], *exo_target)[0]
        mujoco.mj_step2(model, data)
        touches.after_forces(data)
        if recording:
            record_forces()
        if any(data.warning[w].number for w in _BAD) or not np.isfinite(data.qpos).all():
            diverged = True
            break
        if progress is not None:
            progress(data.time, best_cost)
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
        progress(data.time, best_cost, final=True)
    return TrialResult(frames=frames, diverged=diverged, wall_time=time.perf_counter() - start_wall,
                       start_support_points=start_points, steps=step + 1, touches=touches,
                       weakened_saturation=saturated_steps / controlled_steps if controlled_steps else None,
                       body_weight=mujoco.mj_getTotalmass(model) * float(np.linalg.norm(model.opt.gravity)))
