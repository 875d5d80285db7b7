"""Planner rollouts: every particle stepped together in a mujoco.batch.Batch, the
low-level controller and the cost vectorised across particles."""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np

from hbc.control.cost import BalanceCost, at_capture_point, state_from_arrays
from hbc.control.device_policy import ExoPolicy
from hbc.control.low_level import LowLevelController
from hbc.core.config import HbcConfig
from hbc.model.profile import Profile
from hbc.model.support import support_point_positions

VEL = mujoco.mjtStage.mjSTAGE_VEL.value
# a simulation MuJoCo had to reset because its state blew up
_BAD_WARNINGS = [int(w) for w in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                                  mujoco.mjtWarning.mjWARN_BADQACC)]


def _index(ids: np.ndarray) -> np.ndarray | slice:
    """ids as a slice when they are a contiguous ascending run."""
    if len(ids) and np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))):
        return slice(int(ids[0]), int(ids[0]) + len(ids))
    return ids


class Rollouts:
    def __init__(self, model: mujoco.MjModel, profile: Profile, config: HbcConfig, cost: BalanceCost,
                 exo: ExoPolicy | None = None, believed=None):
        """model, profile: the rollouts' own (hbc/control/rollout_model.py), at the rollout timestep."""
        p = config.planner
        self.model = model
        self.profile = profile
        self.cost = cost
        self.steps = max(1, int(round(p.horizon / self.model.opt.timestep)))
        self.terminal_steps = int(round(p.terminal_time / self.model.opt.timestep))
        self.controller = LowLevelController(self.model, config.controller, self.model.opt.timestep, believed)
        self.batch = mujoco.batch.Batch(self.model, p.particles, nthread=p.threads, persistent=True)
        b = self.batch
        self.qpos, self.act, self.ctrl = b.bind("qpos"), b.bind("act"), b.bind("ctrl")
        self.length, self.velocity = b.bind("actuator_length"), b.bind("actuator_velocity")
        self.xpos, self.xmat, self.com = b.bind("xpos"), b.bind("xmat"), b.bind("subtree_com")
        # as slices where contiguous (every actuator a muscle): views, not copies, every step
        self.ids, self.act_adr = _index(self.controller.ids), _index(self.controller.act_adr)
        self.exo = exo
        self.qvel, self.cvel = b.bind("qvel"), b.bind("cvel")
        self.cost_qvel = self.qvel if config.cost.joint_velocity else None
        self._bad_before = np.zeros(p.particles, dtype=np.int64)

    def replay(self, state: np.ndarray, controls: list[np.ndarray]) -> None:
        """Step with recorded controls, no controller or cost: the speed reference, doing
        the same physics as the rollout that recorded them."""
        self.batch.state[:] = state
        self.batch.forward(stage=VEL)
        for u in controls:
            self.ctrl[:, self.ids] = u
            self.batch.step(stage=VEL)

    def costs(self, state: np.ndarray, target_length: np.ndarray, applied_controls: list | None = None,
              exo_targets: tuple | None = None, com_trace: np.ndarray | None = None) -> np.ndarray:
        """Mean cost per step over the horizon for each particle's muscle-length target
        (`applied_controls`, if given, receives the controls of every step). exo_targets: per
        particle (hip-flexion targets (n, 2), pelvis-tilt target (n,)) of the exoskeleton.
        com_trace: (steps, n, 3), if given, receives every particle's CoM after every step."""
        b = self.batch
        b.state[:] = state
        b.forward(stage=VEL)
        n = b.nsim
        total = np.zeros(n)
        dead = np.zeros(n, bool)
        com_prev = self.com[:, 0, :2].copy()
        support_start = (support_point_positions(self.profile, self.xpos, self.xmat)[..., :2]
                         if self.cost.weights.foot_travel else None)
        dt = self.model.opt.timestep
        for k in range(self.steps):
            u = self.controller.control(target_length, self.length[:, self.ids],
                                        self.velocity[:, self.ids], self.act[:, self.act_adr])
            self.ctrl[:, self.ids] = u
            if self.exo is not None:
                p = self.profile.pelvis
                self.ctrl[:, self.exo.ids] = self.exo.torque(self.qpos, self.qvel, self.xmat[:, p],
                                                             self.cvel[:, p, :3], *exo_targets)
            if applied_controls is not None:
                applied_controls.append(u)
            try:
                b.step(stage=VEL)
            except mujoco.batch.SimulationError as e:
                dead[e.ids] = True
            com_xy = self.com[:, 0, :2]
            if com_trace is not None:
                com_trace[k] = self.com[:, 0]
            s = state_from_arrays(self.profile, self.xpos, self.xmat, self.com, self.qpos,
                                  (com_xy - com_prev) / dt, self.cost_qvel, support_start)
            com_prev = com_xy.copy()
            total += self.cost(s)
        if self.terminal_steps:
            total += self.terminal_steps * self.cost(at_capture_point(s, -self.model.opt.gravity[2]))
        bad = self.batch.warning[:, _BAD_WARNINGS, 0].sum(axis=1)
        dead |= bad > self._bad_before
        self._bad_before = bad.copy()
        dead |= ~np.isfinite(total) | ~np.isfinite(self.qpos).all(axis=1)
        return np.where(dead, np.inf, total / (self.steps + self.terminal_steps))
