"""The controllers that need no training, behind one interface (hbc/control/interface.py:
reset per trial, then one control step per physics step, writing data.ctrl).

- `HBC`: the paper's method. MPPI over target joint coordinates z (and the exoskeleton's
  pelvis-tilt target, with one) plans every `planner.execution` seconds from the measured
  state; the low-level controller drives the muscles toward the lengths of the plan's mean.
- `PostureHold`: the low-level controller holding the natural posture, no planner.
- `Passive`: no muscle control.
"""


from __future__ import annotations

import math

import mujoco
import numpy as np

from hbc.control.cost import BalanceCost
from hbc.control.device_policy import ExoPolicy
from hbc.control.interface import Controller
from hbc.control.low_level import LowLevelController
from hbc.control.mppi import MPPI
from hbc.control.rollout_model import rollout_model
from hbc.control.rollouts import Rollouts
from hbc.model.mujoco_tools import muscle_actuators


class Passive(Controller):
    def __init__(self, setup):
        self.muscles = muscle_actuators(setup.model)

    def step(self, data):
        data.ctrl[self.muscles] = 0.0


class MuscleLengthTracking(Controller):
    """The low-level controller driving every muscle toward a target length."""

    def __init__(self, setup):
        self.setup = setup
        self.kinematics = setup.kinematics
        self.low_level = LowLevelController(setup.model, setup.config.controller, setup.model.opt.timestep,
                                            setup.believed)
        self.ids = self.low_level.ids
        weakened = [setup.model.actuator(m).id for m in setup.weakened]
        self.watched = np.flatnonzero(np.isin(self.ids, weakened))  # positions among the driven muscles
        self.target_length = None

    def lengths_at(self, z: np.ndarray) -> np.ndarray:
        """(n, muscles) muscle lengths of the postures whose planned joints are z (n, nz)."""
        k = self.kinematics
        return k.actuator_lengths(k.target_qpos(z))[:, self.ids]

    def reset(self, data, rng):
        self.saturated_steps = self.controlled_steps = 0

    def track(self, data) -> None:
        data.ctrl[self.ids], demanded = self.low_level.control_data(self.target_length, data)
        if len(self.watched):
            self.saturated_steps += bool((demanded[self.watched] >= 1.0).any())
            self.controlled_steps += 1

    def weakened_saturation(self):
        return self.saturated_steps / self.controlled_steps if self.controlled_steps else None


class PostureHold(MuscleLengthTracking):
    def __init__(self, setup):
        super().__init__(setup)
        p = setup.profile
        self.posture_length = self.lengths_at(p.q_ref[p.planned_qpos][None])[0]

    def reset(self, data, rng):
        super().reset(data, rng)
        self.target_length = self.posture_length

    def step(self, data):
        self.track(data)


class HBC(MuscleLengthTracking):
    """The planner owns its rollouts, its kinematics and its warm start (the mean it carries
    from plan to plan)."""

    def __init__(self, setup):
        super().__init__(setup)
        model, profile, config, exo = setup.model, setup.profile, setup.config, setup.condition.exo
        self.model, self.profile, self.config = model, profile, config
        self.exo = ExoPolicy(model, profile, exo) if exo else None
        p = config.planner
        rm = self.rollout_model = rollout_model(model, profile, p.rollout_timestep, p.rollout_arms, exo, *setup.source)
        if not p.rollout_noslip:
            rm.model.opt.noslip_iterations = 0
        cost = (BalanceCost.for_model(rm.model, rm.profile, config.cost, setup.cost.standing_height,
                                      setup.cost.stance_width) if rm.reduced else setup.cost)
        rollout_exo = ExoPolicy(rm.model, rm.profile, exo) if exo and rm.reduced else self.exo
        self.rollouts = Rollouts(rm.model, rm.profile, config, cost, rollout_exo, rm.believed(setup.believed))
        self.nz = profile.nz  # z = planned joint targets, then the pelvis-tilt target with an exoskeleton
        lo, hi = profile.planned_range.T
        self.sigma0 = profile.planned_sigma
        self.start_mean = profile.q_ref[profile.planned_qpos].copy()
        if exo:
            lo, hi = np.append(lo, -exo.tilt_range), np.append(hi, exo.tilt_range)
            self.sigma0 = np.append(self.sigma0, exo.tilt_sigma)
            self.start_mean = np.append(self.start_mean, 0.0)
        self.lower, self.upper = lo, hi
        self.exec_steps = max(1, int(round(p.execution / model.opt.timestep)))
        self.state = np.empty(mujoco.mj_stateSize(rm.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        self.on_deviation = p.replan == "on_deviation"
        r = self.rollouts
        self.trace = np.empty((r.steps, p.particles, 3)) if self.on_deviation else None
        self.trace_age = np.arange(r.steps + 1) * r.model.opt.timestep  # ages of the predicted CoM path

    def reset(self, data, rng):
        super().reset(data, rng)
        self.planner = MPPI(self.config.planner, self.sigma0, self.lower, self.upper, rng)
        self.mean = self.start_mean.copy()
        self.sigma = None
        self.exo_target = None
        self.plan_cost = math.nan
        self.steps = 0
        self.plans = 0
        self.planned_at = -math.inf
        self.predicted = None  # (steps + 1, 3) the plan's CoM path, from the state it planned from

    def exo_targets(self, z: np.ndarray):
        """Per sample: the exoskeleton's hip-flexion targets (n, 2) and pelvis-tilt target (n,)."""
        return (self.exo.hip_targets(z[:, :self.nz]), z[:, self.nz]) if self.exo else None

    def plan(self, data) -> None:
        """MPPI from the measured state. A push is a disturbance the planner does not know of."""
        model = self.model
        applied = data.xfrc_applied.copy()
        data.xfrc_applied[:] = 0
        self.rollout_model.state(model, data, self.state)
        data.xfrc_applied[:] = applied
        columns = self.rollout_model.muscles  # the rollouts' muscles among the driven ones

        def score(z):
            return self.rollouts.costs(self.state, self.lengths_at(z[:, :self.nz])[:, columns],
                                       exo_targets=self.exo_targets(z), com_trace=self.trace)

        p = self.config.planner
        result = self.planner.optimise(score, self.mean, self.sigma if p.warm_start else None)
        if p.warm_start:
            self.mean, self.sigma = result.mean, (result.sigma if p.carry_sigma else None)
        executed = result.mean if p.execute == "mean" else self.planner.draw(result.mean, result.sigma)
        self.plan_cost = result.best_cost
        self.target_length = self.lengths_at(executed[None, :self.nz])[0]
        self.exo_target = self.exo_targets(executed[None])
        self.plans += 1
        self.planned_at = data.time
        if self.on_deviation:
            self.predicted = np.vstack([data.subtree_com[0], np.einsum("n,snk->sk", result.weights, self.trace)])

    def should_replan(self, data) -> bool:
        """Whether to plan now, at a multiple of t_e: always, or (on_deviation) when the CoM is
        off the plan's prediction, or the plan is at its longest interval."""
        if not self.on_deviation or self.predicted is None:
            return True
        age = data.time - self.planned_at
        if age >= self.config.planner.replan_max_interval - 1e-9:
            return True
        p, ages, path = self.config.planner, self.trace_age, self.predicted
        dt = ages[1]
        position = np.array([np.interp(age, ages, path[:, k]) for k in range(3)])
        velocity = np.array([np.interp(age + dt, ages, path[:, k]) - np.interp(age - dt, ages, path[:, k])
                             for k in range(2)]) / (2 * dt)
        mujoco.mj_subtreeVel(self.model, data)
        return bool(np.linalg.norm(data.subtree_com[0] - position) > p.replan_tolerance
                    or np.linalg.norm(data.subtree_linvel[0, :2] - velocity) > p.replan_velocity_tolerance)

    def step(self, data):
        if self.steps % self.exec_steps == 0 and self.should_replan(data):
            self.plan(data)
        self.steps += 1
        self.track(data)
        if self.exo:
            p = self.profile.pelvis
            data.ctrl[self.exo.ids] = self.exo.torque(data.qpos, data.qvel, data.xmat[p], data.cvel[p, :3],
                                                      *self.exo_target)[0]
