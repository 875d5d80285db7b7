"""The rollouts' model with the arms welded (hbc/control/rollout_model.py) and replanning on deviation."""

import mujoco
import numpy as np
import pytest

from hbc.control.rollout_model import rollout_model
from hbc.model.condition import Condition
from hbc.model.muscle import MuscleParams
from hbc.model.start import seeded_start
from hbc.study.runner import run_seed
from hbc.trial.setup import prepare

FAST = {"planner": {"particles": 4, "top_k": 2, "horizon": 0.04, "execution": 0.02, "threads": 1}}


@pytest.fixture(scope="module")
def injured():
    return prepare("myofullbody", Condition("injured", {"rectus_femoris.left": 0.1}), FAST)


def test_welded_arms_keep_the_legs_and_trunk_as_the_trial_has_them(injured):
    s = injured
    rm = rollout_model(s.model, s.profile, 0.004, "welded", None, *s.source)
    m = rm.model
    assert m.nq < s.model.nq and m.nu < s.model.nu and m.opt.timestep == 0.004
    assert set(s.profile.planned_joints) <= {m.joint(j).name for j in range(m.njnt)}
    # every kept muscle has the trial's peak force (the injury included), length range and dynamics
    trial, own = MuscleParams.from_model(s.model), MuscleParams.from_model(m)
    np.testing.assert_allclose(own.peak_force(), trial.peak_force()[rm.muscles], rtol=1e-12)
    np.testing.assert_array_equal(own.lengthrange, trial.lengthrange[rm.muscles])
    rf = m.actuator("recfem_l").id
    healthy = prepare("myofullbody", values=FAST)
    healthy_rm = rollout_model(healthy.model, healthy.profile, 0.004, "welded", None, *healthy.source)
    healthy_rf = MuscleParams.from_model(healthy_rm.model).peak_force()[list(own.ids).index(rf)]
    # the compiled structure is shared between setups; each gets its own trial's muscles
    assert healthy_rm.model is not m and healthy_rm.model.nq == m.nq
    assert own.peak_force()[list(own.ids).index(rf)] == pytest.approx(0.1 * healthy_rf)
    assert healthy_rf == pytest.approx(MuscleParams.from_model(healthy.model).peak_force()[
        list(trial.ids).index(s.model.actuator("recfem_l").id)])
    # at the start (arms at the natural posture) the rollout model's state is the trial's, its CoM too
    data = seeded_start(s.model, s.profile, np.random.default_rng(3), s.kinematics)
    state = np.empty(mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_INTEGRATION))
    rm.state(s.model, data, state)
    d = mujoco.MjData(m)
    mujoco.mj_setState(m, d, state, mujoco.mjtState.mjSTATE_INTEGRATION)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.subtree_com[0], data.subtree_com[0], atol=1e-9)
    np.testing.assert_allclose(d.qpos, data.qpos[rm.qpos])
    # every geom that can collide is there and the visual ones are gone; every body keeps its
    # mass and inertia
    def colliding(model):
        return int(((model.geom_contype != 0) | (model.geom_conaffinity != 0)).sum())
    assert colliding(m) == colliding(s.model) and m.ngeom < s.model.ngeom and m.nmesh == 0
    trial_body = [s.model.body(m.body(b).name).id for b in range(m.nbody)]
    np.testing.assert_array_equal(m.body_mass, s.model.body_mass[trial_body])
    np.testing.assert_array_equal(m.body_inertia, s.model.body_inertia[trial_body])


def test_moving_arms_are_the_trial_model_itself(injured):
    rm = rollout_model(injured.model, injured.profile, 0.004, "moving")
    assert not rm.reduced and rm.model.nq == injured.model.nq and rm.model.opt.timestep == 0.004


def test_planning_on_deviation_with_no_tolerance_plans_every_execution():
    every = prepare("myofullbody", values=FAST)
    tight = every.with_values({"planner": {**FAST["planner"], "replan": "on_deviation", "replan_tolerance": 1e-12,
                                           "replan_velocity_tolerance": 1e-12, "replan_max_interval": 0.04}})
    loose = every.with_values({"planner": {**FAST["planner"], "replan": "on_deviation", "replan_tolerance": 1e3,
                                           "replan_velocity_tolerance": 1e3, "replan_max_interval": 0.04}})
    a, b = run_seed(every, 2, 0.12), run_seed(tight, 2, 0.12)
    np.testing.assert_array_equal(np.array(a.frames.qpos), np.array(b.frames.qpos))
    assert a.plans == b.plans == 6
    assert run_seed(loose, 2, 0.12).plans == 3  # only at the longest interval


def test_a_terminal_term_adds_its_steps_and_changes_the_scores(injured):
    from hbc.core.config import apply_overrides
    from hbc.study import registry
    costs = {}
    for t in (0.0, 0.02):
        s = injured.with_values(apply_overrides(FAST, [f"planner.terminal_time={t}"]))
        hbc = registry.make("hbc", s)
        data = seeded_start(s.model, s.profile, np.random.default_rng(3), s.kinematics)
        rm, ro = hbc.rollout_model, hbc.rollouts
        state = np.empty(mujoco.mj_stateSize(rm.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        rm.state(s.model, data, state)
        z = np.repeat(s.profile.q_ref[s.profile.planned_qpos][None], ro.batch.nsim, axis=0)
        costs[t] = ro.costs(state, hbc.lengths_at(z)[:, rm.muscles])
        assert ro.terminal_steps == round(t / ro.model.opt.timestep)
    assert np.all(np.isfinite(costs[0.0])) and not np.allclose(costs[0.0], costs[0.02])


def test_the_heading_joint_velocity_stance_foot_travel_and_foot_tilt_terms_reach_the_rollouts_welded_model(injured):
    """The same targets roll out the same motion, so each optional term can only add to the
    paper's cost; in the welded model it reads the rollout model's own pelvis and joints."""
    from hbc.core.config import apply_overrides
    from hbc.study import registry
    costs = {}
    paper = ["cost.heading=0", "cost.stance=0"]  # MyoFullBody's profile sets both
    for extra in ([], ["cost.heading=10"], ["cost.joint_velocity=3"], ["cost.stance=100"], ["cost.foot_travel=300"],
                  ["cost.foot_tilt=10000"]):
        s = injured.with_values(apply_overrides(FAST, paper + extra))
        hbc = registry.make("hbc", s)
        assert hbc.rollout_model.reduced
        data = seeded_start(s.model, s.profile, np.random.default_rng(3), s.kinematics)
        rm, ro = hbc.rollout_model, hbc.rollouts
        state = np.empty(mujoco.mj_stateSize(rm.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        rm.state(s.model, data, state)
        z = np.repeat(s.profile.q_ref[s.profile.planned_qpos][None], ro.batch.nsim, axis=0)
        costs[tuple(extra)] = ro.costs(state, hbc.lengths_at(z)[:, rm.muscles])
    paper = costs[()]
    assert np.all(np.isfinite(paper))
    for extra in (("cost.heading=10",), ("cost.joint_velocity=3",), ("cost.stance=100",), ("cost.foot_travel=300",),
                  ("cost.foot_tilt=10000",)):
        assert np.all(costs[extra] > paper)
