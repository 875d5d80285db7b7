"""The model the planner's rollouts step: the trial's model at the rollout timestep, with the
arms and hands welded where `planner.rollout_arms: welded`.

Balance is planned with the legs and trunk (the planned joints); the arms only hang there,
held by the low-level controller near the natural posture. Welding them in the rollouts
(every joint of the profile's hand, forearm and upper-arm bodies fixed at its natural-posture
angle, the muscles that act on those joints alone removed with their tendons) halves the
cost of a rollout step on MyoFullBody. Every other muscle keeps the trial model's own force,
length range and activation dynamics (a condition's weakening included), and the bodies keep
their masses, so the rollouts' CoM and contacts are the trial's with the arms rigid.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field

import mujoco
import numpy as np

from hbc.model.build import model_spec, profile_source
from hbc.model.mujoco_tools import joint_widths, muscle_actuators, posed
from hbc.model.muscle import MuscleParams
from hbc.model.profile import Profile, load_profile_file, resolve

ARMS = ("hand", "forearm", "upper_arm")  # body regions whose joints `welded` fixes
_MUSCLE_PRM = ("actuator_gainprm", "actuator_biasprm", "actuator_dynprm", "actuator_lengthrange",
               "actuator_ctrlrange", "actuator_ctrllimited")


@dataclass
class RolloutModel:
    model: mujoco.MjModel
    profile: Profile  # resolved on this model, with the trial's natural posture
    muscles: np.ndarray  # for each muscle of this model (MuscleParams order), its column in the trial's
    reduced: bool
    qpos: np.ndarray | None = None  # trial qpos address of each qpos of this model
    dofs: np.ndarray | None = None  # trial dof of each dof
    acts: np.ndarray | None = None  # trial act address of each act
    actuators: np.ndarray | None = None  # trial actuator id of each actuator
    equalities: np.ndarray | None = None  # trial equality id of each equality
    _data: mujoco.MjData | None = field(default=None, repr=False)  # scratch for state()

    def state(self, trial_model, data: mujoco.MjData, out: np.ndarray) -> np.ndarray:
        """The integration state of `data` (of the trial's model) in this model's layout."""
        if not self.reduced:
            mujoco.mj_getState(trial_model, data, out, mujoco.mjtState.mjSTATE_INTEGRATION)
            return out
        d = self._data
        d.time = data.time
        d.qpos[:] = data.qpos[self.qpos]
        d.qvel[:] = data.qvel[self.dofs]
        d.act[:] = data.act[self.acts]
        d.qacc_warmstart[:] = data.qacc_warmstart[self.dofs]
        d.ctrl[:] = data.ctrl[self.actuators]
        d.eq_active[:] = data.eq_active[self.equalities]
        mujoco.mj_getState(self.model, d, out, mujoco.mjtState.mjSTATE_INTEGRATION)
        return out

    def believed(self, params: MuscleParams | None) -> MuscleParams | None:
        """The trial's believed muscle parameters for this model's muscles."""
        if params is None or not self.reduced:
            return params
        own = MuscleParams.from_model(self.model)
        rows = self.muscles
        return dataclasses.replace(own, gainprm=params.gainprm[rows], biasprm=params.biasprm[rows],
                                   dynprm=params.dynprm[rows], lengthrange=params.lengthrange[rows],
                                   acc0=params.acc0[rows], ctrlrange=params.ctrlrange[rows])


def _effective_force(model: mujoco.MjModel, prm: np.ndarray, ids: np.ndarray) -> np.ndarray:
    """Peak force of muscles whose force MuJoCo derives from scale / acc0, made explicit."""
    force = prm[ids, 2]
    return np.where(force < 0, prm[ids, 3] / np.maximum(mujoco.mjMINVAL, model.actuator_acc0[ids]), force)


@dataclass(frozen=True)
class _Welded:
    """The welded model as compiled (before the trial's muscle parameters go in) and where
    each of its elements sits in the trial's model."""

    model: mujoco.MjModel
    profile: Profile  # resolved on it, without a natural posture
    qpos: np.ndarray
    dofs: np.ndarray
    acts: np.ndarray
    actuators: np.ndarray
    equalities: np.ndarray


# compiled once per process and model source: MjSpec.delete takes about 8 ms an element, and
# the exoskeleton's tuning builds a controller for every trial it runs
_WELDED: dict[tuple, _Welded] = {}


def _welded(model: mujoco.MjModel, profile: Profile, exo, source: tuple) -> _Welded:
    key = (source, exo.torque_limit if exo is not None else None, profile.q_ref.tobytes())
    if key not in _WELDED:
        _WELDED[key] = _compile_welded(model, profile, exo, source)
    return _WELDED[key]


def _compile_welded(model: mujoco.MjModel, profile: Profile, exo, source: tuple) -> _Welded:
    model_name, model_path, profile_path = source
    # the arms' bodies whose joints are all hinges or slides (a body keeping a ball joint is not fixed)
    scalar = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))

    def joints_of(b):
        return range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])

    bodies = [b for b in range(model.nbody) if profile.body_region[b] in ARMS and model.body_jntnum[b]
              and all(int(model.jnt_type[j]) in scalar for j in joints_of(b))]
    weld = {j for b in bodies for j in joints_of(b)}
    d = posed(model, profile.q_ref)
    mujoco.mj_comPos(model, d)
    mujoco.mj_tendon(model, d)
    mujoco.mj_transmission(model, d)
    moment = np.zeros((model.nu, model.nv))
    mujoco.mju_sparse2dense(moment, d.actuator_moment, d.moment_rownnz, d.moment_rowadr, d.moment_colind)
    kept_dofs = np.setdiff1d(np.arange(model.nv), model.jnt_dofadr[sorted(weld)])
    trial_muscles = muscle_actuators(model)
    arm_only = [int(a) for a in trial_muscles if np.abs(moment[a, kept_dofs]).max() < 1e-9]  # structural zeros
    # couplings of the welded joints go with them
    coupling = [e for e in range(model.neq) if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT
                and {model.eq_obj1id[e], model.eq_obj2id[e]} & weld]

    raw = load_profile_file(profile_source(model_name, profile_path))
    spec = model_spec(raw, model_path, exo)
    # geoms that neither collide nor guide a tendon do nothing in a rollout (masses and
    # inertias compile the same; trajectories are bit-identical) but cost every step and make
    # each delete below slower
    spec.discard_visual()
    for b in bodies:  # fix each welded body where the natural posture puts it
        parent = model.body_parentid[b]
        rel_quat, conj = np.zeros(4), np.zeros(4)
        mujoco.mju_negQuat(conj, d.xquat[parent])
        mujoco.mju_mulQuat(rel_quat, conj, d.xquat[b])
        body = spec.body(model.body(b).name)
        body.pos = d.xmat[parent].reshape(3, 3).T @ (d.xpos[b] - d.xpos[parent])
        body.quat = rel_quat
        body.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    for a in arm_only:
        tendon = int(model.actuator_trnid[a, 0]) if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_TENDON else -1
        spec.delete(spec.actuator(model.actuator(a).name))
        if tendon >= 0:
            spec.delete(spec.tendon(model.tendon(tendon).name))
    for e in reversed(coupling):
        spec.delete(spec.equalities[e])
    for j in sorted(weld):
        spec.delete(spec.joint(model.joint(j).name))
    for key in list(spec.keys):
        spec.delete(key)
    spec.compiler.LRopt.mode = mujoco.mjtLRMode.mjLRMODE_NONE  # the trial model's length ranges are copied in
    m = spec.compile()

    actuators = np.array([model.actuator(m.actuator(i).name).id for i in range(m.nu)])
    qpos, dofs = np.empty(m.nq, int), np.empty(m.nv, int)
    for j in range(m.njnt):
        tj = model.joint(m.joint(j).name).id
        nq, nv = joint_widths(m.jnt_type[j])
        qpos[m.jnt_qposadr[j]: m.jnt_qposadr[j] + nq] = np.arange(nq) + model.jnt_qposadr[tj]
        dofs[m.jnt_dofadr[j]: m.jnt_dofadr[j] + nv] = np.arange(nv) + model.jnt_dofadr[tj]
    acts = np.array([model.actuator_actadr[t] for i, t in enumerate(actuators) if m.actuator_actadr[i] >= 0], int)
    equalities = np.array([e for e in range(model.neq) if e not in set(coupling)], int)
    assert len(equalities) == m.neq
    return _Welded(m, resolve({**raw, "posture": {}}, m), qpos, dofs, acts, actuators, equalities)


def rollout_model(model: mujoco.MjModel, profile: Profile, timestep: float, arms: str, exo=None,
                  model_name=None, model_path=None, profile_path=None) -> RolloutModel:
    """model: the trial's (a condition's changes applied)."""
    trial_muscles = muscle_actuators(model)
    if arms == "moving":
        m = copy.copy(model)
        m.opt.timestep = max(timestep, model.opt.timestep)
        return RolloutModel(m, profile, np.arange(len(trial_muscles)), reduced=False)
    w = _welded(model, profile, exo, (model_name, model_path, profile_path))
    m = copy.copy(w.model)
    m.opt.timestep = max(timestep, model.opt.timestep)
    # every kept actuator as the trial model has it: its force, length range and dynamics
    for name in _MUSCLE_PRM:
        getattr(m, name)[:] = getattr(model, name)[w.actuators]
    m.actuator_gainprm[:, 2] = _effective_force(model, model.actuator_gainprm, w.actuators)
    m.actuator_biasprm[:, 2] = _effective_force(model, model.actuator_biasprm, w.actuators)
    rp = dataclasses.replace(w.profile, q_ref=profile.q_ref[w.qpos], forward=profile.forward)
    column = {int(t): k for k, t in enumerate(trial_muscles)}
    muscles = np.array([column[int(t)] for t in w.actuators[muscle_actuators(m)]])
    return RolloutModel(m, rp, muscles, reduced=True, qpos=w.qpos, dofs=w.dofs, acts=w.acts, actuators=w.actuators,
                        equalities=w.equalities, _data=mujoco.MjData(m))
