"""A model of legs and pelvis only runs through a profile with no code change: MyoFullBody with
its upper body removed (MjSpec), a profile that leaves `head` out (the rotation cost then tilts
the pelvis's own up axis, the height cost scores the pelvis)."""

import mujoco
import numpy as np
import pytest
import yaml

from hbc.control.cost import BalanceCost, state_from_arrays
from hbc.core.config import CostWeights
from hbc.model.build import model_xml_path
from hbc.model.profile import load_profile_file
from hbc.study.runner import run_seeds
from hbc.trial.setup import prepare

UPPER_BODY = "sacrum"  # MyoFullBody's spine, trunk, arms and head hang from it, the legs from the pelvis
UPPER_REGIONS = ("head", "hand", "forearm", "upper_arm")
UPPER_JOINTS = ("flex_extension", "lat_bending")


def legs_and_pelvis(path) -> None:
    """Write MyoFullBody without its upper body, and the muscles whose paths crossed it, to path."""
    source = model_xml_path(load_profile_file("myofullbody"), None)
    spec = mujoco.MjSpec.from_file(str(source))
    full = spec.compile()
    removed = set()

    def collect(body):
        removed.add(body.name)
        for child in body.bodies:
            collect(child)

    collect(spec.body(UPPER_BODY))
    ids = {full.body(n).id for n in removed}
    dead = set()
    for t in range(full.ntendon):
        for w in range(full.tendon_adr[t], full.tendon_adr[t] + full.tendon_num[t]):
            kind, obj = full.wrap_type[w], full.wrap_objid[w]
            body = {mujoco.mjtWrap.mjWRAP_SITE: lambda o: full.site_bodyid[o],
                    mujoco.mjtWrap.mjWRAP_JOINT: lambda o: full.jnt_bodyid[o],
                    mujoco.mjtWrap.mjWRAP_SPHERE: lambda o: full.geom_bodyid[o],
                    mujoco.mjtWrap.mjWRAP_CYLINDER: lambda o: full.geom_bodyid[o]}.get(kind)
            if body is not None and body(obj) in ids:
                dead.add(full.tendon(t).name)
    joints = {full.joint(j).name for j in range(full.njnt) if full.jnt_bodyid[j] in ids}
    for a in list(spec.actuators):
        if a.target in dead or a.target in joints:
            spec.delete(a)
    for t in list(spec.tendons):
        if t.name in dead:
            spec.delete(t)
    for e in list(spec.equalities):
        if {e.name1, e.name2} & (joints | removed):
            spec.delete(e)
    for x in list(spec.excludes):
        if {x.bodyname1, x.bodyname2} & removed:
            spec.delete(x)
    for item in list(spec.sensors) + list(spec.keys):
        spec.delete(item)
    spec.delete(spec.body(UPPER_BODY))
    spec.meshdir = str((source.parent / spec.meshdir).resolve())
    spec.texturedir = str((source.parent / spec.texturedir).resolve())
    path.write_text(spec.to_xml())


def legs_profile(path) -> dict:
    raw = load_profile_file("myofullbody")
    raw["name"] = "myofullbody-legs"
    del raw["bodies"]["head"]
    for joint in UPPER_JOINTS:
        del raw["planned_joints"][joint]
    del raw["posture"]["keyframe"]  # the model's qpos0, as MyoFullBody's keyframe 0 is
    for region in UPPER_REGIONS:
        del raw["regions"][region]
    raw["regions"]["trunk"] = ["Full Body"]
    del raw["standing_measures"]["joints"]["lumbar"]
    raw["contact_sites"] = [bone for bone in raw["contact_sites"] if bone["from"].startswith("femur")]
    path.write_text(yaml.safe_dump(raw))
    return raw


@pytest.fixture(scope="module")
def legs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("legs")
    legs_and_pelvis(folder / "legs.xml")
    legs_profile(folder / "legs.yaml")
    return folder / "legs.xml", folder / "legs.yaml"


def test_a_legs_and_pelvis_model_stands_a_short_trial_through_its_profile(legs, tmp_path):
    xml, profile = legs
    setup = prepare(None, None, {"planner": {"particles": 4, "top_k": 2, "horizon": 0.048, "execution": 0.02,
                                             "threads": 1}}, xml, str(profile))
    assert setup.profile.head is None and setup.profile.top == setup.profile.pelvis
    assert setup.model.nbody < 20 and setup.model.nu < 100  # the upper body and its muscles are gone
    assert setup.cost.pelvis_up is not None
    rows = run_seeds(setup, [1], 0.1, trials_out=tmp_path / "trials.parquet")
    assert rows[0]["outcome"] in ("quiet", "stood", "fell") and rows[0]["model"] == "myofullbody-legs"
    assert np.isfinite(rows[0]["standing_time"])


def test_without_a_head_the_rotation_cost_tilts_the_pelvis(legs):
    xml, profile = legs
    setup = prepare(None, None, {"planner": {"threads": 1}}, xml, str(profile))
    model, p = setup.model, setup.profile
    cost = BalanceCost.for_model(model, p, CostWeights(), setup.cost.standing_height, setup.cost.stance_width)
    data = mujoco.MjData(model)
    data.qpos[:] = p.q_ref
    mujoco.mj_kinematics(model, data)
    upright = cost.terms(_state(p, data), ("rotation",))["rotation"][0]
    tilt = 0.3  # rad about the world x axis, the whole body turned
    root = data.qpos[3:7].copy()
    turn = np.zeros(4)
    mujoco.mju_axisAngle2Quat(turn, np.array([1.0, 0.0, 0.0]), tilt)
    mujoco.mju_mulQuat(data.qpos[3:7], turn, root)
    mujoco.mj_kinematics(model, data)
    tilted = cost.terms(_state(p, data), ("rotation",))["rotation"][0]
    assert upright == pytest.approx(0.0, abs=1e-9)
    assert tilted == pytest.approx(1.0 - np.cos(tilt), rel=1e-6)


def _state(profile, data):
    return state_from_arrays(profile, data.xpos[None], data.xmat[None], data.subtree_com[None], data.qpos[None],
                             np.zeros((1, 2)))
