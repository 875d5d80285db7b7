"""Body–ground touches on every physics step, for the contact event and the impact measures.

A stiff impact can peak between two recorded frames, so the trial runner watches every
step. `before_forces` runs after mj_step1 (contacts, positions and velocities of the
step's state are known), `after_forces` after mj_step2, whose constraint solve gave the
forces of that same state before it integrated it forward.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from hbc.model.profile import Profile


def ground_hits(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the contacts that press a body against the ground (the world body), and
    that body for each."""
    if data.ncon == 0:
        return np.zeros(0, int), np.zeros(0, int)
    bodies = model.geom_bodyid[data.contact.geom]  # (ncon, 2)
    ground = bodies == 0
    other = np.where(ground[:, 0], bodies[:, 1], bodies[:, 0])
    hit = np.flatnonzero(ground[:, 0] != ground[:, 1])
    return hit, other[hit]


def forces_per_body(model: mujoco.MjModel, data: mujoco.MjData, hit, bodies) -> dict[int, list]:
    """body -> [summed normal force, summed contact position, contacts] over the given contacts;
    the forces of the current state only after mj_step2 or mj_forward."""
    per_body: dict[int, list] = {}
    f6 = np.zeros(6)
    for i, b in zip(hit, bodies):
        mujoco.mj_contactForce(model, data, int(i), f6)
        entry = per_body.setdefault(int(b), [0.0, np.zeros(3), 0])
        entry[0] += abs(f6[0])
        entry[1] += data.contact.pos[i]
        entry[2] += 1
    return per_body


@dataclass
class FirstTouch:
    time: float
    velocity: np.ndarray  # (3,) world m/s of the body's centre of mass, before any contact force acted


class GroundTouches:
    """Every step on which a body other than the feet touches the ground: the time, the most
    loaded such body, its summed normal force and mean contact position, and the CoM velocity;
    and each body's first touch."""

    def __init__(self, model: mujoco.MjModel, profile: Profile):
        self.model = model
        self.nonfoot = np.ones(model.nbody, bool)
        self.nonfoot[0] = False
        self.nonfoot[list(profile.feet)] = False
        self.first: dict[int, FirstTouch] = {}
        self.time: list[float] = []
        self.body: list[int] = []
        self.force: list[float] = []
        self.pos: list[np.ndarray] = []
        self.com_velocity: list[np.ndarray] = []
        self._vel = np.zeros(6)
        self._pending: tuple | None = None

    def before_forces(self, data: mujoco.MjData) -> bool:
        """After mj_step1: which contacts press a non-foot body against the ground. True if any."""
        self._pending = None
        hit, bodies = ground_hits(self.model, data)
        keep = self.nonfoot[bodies]
        hit, bodies = hit[keep], bodies[keep]
        if len(hit) == 0:
            return False
        t = float(data.time)
        for b in np.unique(bodies):
            if int(b) not in self.first:
                mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_BODY, int(b), self._vel, 0)
                self.first[int(b)] = FirstTouch(t, self._vel[3:].copy())
        mujoco.mj_subtreeVel(self.model, data)
        self._pending = (t, hit, bodies, data.subtree_linvel[0].copy())
        return True

    def discard_pending(self) -> None:
        """The step diverged: MuJoCo reset the state, so the contacts found are gone."""
        self._pending = None

    def after_forces(self, data: mujoco.MjData) -> None:
        """After mj_step2: the forces of the contacts found by before_forces."""
        if self._pending is None:
            return
        t, hit, bodies, com_velocity = self._pending
        self._pending = None
        per_body = forces_per_body(self.model, data, hit, bodies)
        body, (force, pos, k) = max(per_body.items(), key=lambda kv: kv[1][0])
        self.time.append(t)
        self.body.append(body)
        self.force.append(force)
        self.pos.append(pos / k)
        self.com_velocity.append(com_velocity)

    def first_touch_time(self, bodies) -> float | None:
        times = [self.first[b].time for b in bodies if b in self.first]
        return min(times) if times else None
