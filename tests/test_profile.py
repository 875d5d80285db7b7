import mujoco
import numpy as np
import pytest
import yaml

from hbc.core.errors import HbcError, ProfileError
from hbc.model.build import build, place_on_ground
from hbc.model.profile import builtin_profiles, load_profile_file
from hbc.model.stance import com_offset, ground_gap


def test_shipped_profiles():
    assert {"myofullbody", "ms-human-700"} <= set(builtin_profiles())


def test_myofullbody_profile_resolves_everything():
    model, p, applied = build("myofullbody")
    assert applied == {}
    assert model.nu == 416 and p.nz == 12
    assert model.body(p.head).name == "head"
    assert {p.body_region[b] for b in p.feet} == {"foot"}
    assert p.body_region[model.body("humerus_l").id] == "upper_arm"
    assert p.body_region[model.body("3distph_r").id] == "hand"
    assert len(p.muscle_ids("gluteus_maximus")) == 6
    assert model.joint(p.hip_flexion["left"]).name == "hip_flexion_l"


def test_ms_human_700_profile(ms_human_path):
    if ms_human_path is None:
        pytest.skip("MS-Human-700 not found")
    model, p, _ = build("ms-human-700", ms_human_path)
    assert model.nu == 700
    assert p.body_region[model.body("head_neck").id] == "head"
    assert model.actuator(int(p.muscle_ids("rectus_femoris", "left")[0])).name == "recfem_l"


def test_profile_settings_sit_between_defaults_and_the_user(ms_human_path):
    from hbc.core.config import effective_config

    if ms_human_path is None:
        pytest.skip("MS-Human-700 not found")
    _, p, _ = build("ms-human-700", ms_human_path)
    assert effective_config(p.raw.get("settings"), {}).planner.rollout_timestep == 0.002
    user = effective_config(p.raw.get("settings"), {"planner": {"rollout_timestep": 0.003}})
    assert user.planner.rollout_timestep == 0.003 and user.planner.particles == 24  # the profile's
    assert user.planner.horizon == 0.6 and user.planner.terminal_time == 0.2  # the profile's
    assert user.planner.top_k == 3 and user.planner.sigma_scale == 1.0  # the defaults


def test_ms_human_700_needs_a_path(monkeypatch):
    monkeypatch.delenv("HBC_MS_HUMAN_700", raising=False)
    with pytest.raises(HbcError, match="--model-path"):
        build("ms-human-700")


def _edited(tmp_path, edit):
    raw = load_profile_file("myofullbody")
    edit(raw)
    path = tmp_path / "custom.yaml"
    path.write_text(yaml.safe_dump(raw))
    return str(path)


@pytest.mark.parametrize("edit, message", [
    (lambda r: r["bodies"].update(head="skull"), "no body named 'skull'"),
    (lambda r: r["planned_joints"].update(wing_flap=0.1), "no joint named 'wing_flap'"),
    (lambda r: r["muscles"]["soleus"].update(left=["soleus_x"]), "no actuator named 'soleus_x'"),
    (lambda r: r["support_points"][0].update(site="nowhere"), "no site named 'nowhere'"),
    (lambda r: r["regions"].update(tail=["femur_r"]), "unknown body region 'tail'"),
    (lambda r: r["regions"]["head"].append("antenna*"), "matches no body"),
    (lambda r: r.pop("hip_flexion"), "missing key 'hip_flexion'"),
    (lambda r: r.update(settings={"planner": {"horizon": -1}}), "settings: bad config value planner.horizon"),
])
def test_a_profile_naming_what_the_model_lacks_fails_at_load(tmp_path, edit, message):
    with pytest.raises(ProfileError, match=message):
        build("myofullbody", profile_path=_edited(tmp_path, edit))


def test_a_stance_term_needs_support_points_that_name_their_foot(tmp_path):
    from hbc.core.errors import ConfigError
    from hbc.trial.setup import prepare

    def unnamed(r):
        for i, point in enumerate(r["support_points"]):
            point["name"] = f"point{i}"
        del r["standing_measures"]["heels"]

    path = _edited(tmp_path, unnamed)
    with pytest.raises(ConfigError, match="cost.stance=100.0: the stance term needs"):
        prepare("myofullbody", profile_path=path)  # the profile's own settings weigh it
    assert prepare("myofullbody", values={"cost": {"stance": 0}}, profile_path=path).cost.stance_width is None


@pytest.mark.parametrize("name", ["myofullbody", "ms-human-700"])
def test_natural_posture_has_flat_feet_and_the_com_over_them(name, ms_human_path):
    if name == "ms-human-700" and ms_human_path is None:
        pytest.skip("MS-Human-700 not found")
    model, p, _ = build(name, ms_human_path if name == "ms-human-700" else None)
    assert com_offset(model, p, p.q_ref) == pytest.approx(0.0, abs=1e-4)
    d = mujoco.MjData(model)
    d.qpos[:] = p.q_ref
    place_on_ground(model, d, p)
    mujoco.mj_kinematics(model, d)
    gaps = [ground_gap(model, d, model.body(b).id) for b in ("calcn_r", "toes_r", "calcn_l", "toes_l")]
    np.testing.assert_allclose(gaps, p.ground_clearance, atol=1e-3)  # heels and toes on the floor


def test_keyframes_do_not_stand_as_they_load(ms_human_path):
    model, p, _ = build("myofullbody")
    assert com_offset(model, p, model.key_qpos[0]) < -0.03  # CoM behind the centre of the feet
    if ms_human_path is not None:
        model, p, _ = build("ms-human-700", ms_human_path)
        d = mujoco.MjData(model)
        d.qpos[:] = model.key_qpos[0]
        mujoco.mj_kinematics(model, d)
        heel, toe = (ground_gap(model, d, model.body(b).id) for b in ("calcn_r", "toes_r"))
        assert heel - toe > 0.01  # stands on the forefoot, heel up


def test_standing_measures_name_heel_points_and_known_joint_groups(tmp_path):
    model, p, _ = build("myofullbody")
    assert [p.support_points[i].name for i in p.heel_points] == ["heel_r", "heel_l"]
    assert set(p.measured_joints) == {"hip_flexion", "hip_rotation", "knee", "lumbar"}
    assert model.jnt_qposadr[model.joint("knee_angle_l").id] in p.measured_joints["knee"]
    for edit, message in [(lambda r: r["standing_measures"].update(heels=["heel_r", "toe_x"]), "not a support point"),
                          (lambda r: r["standing_measures"]["joints"].update(wrist=["hip_flexion_r"]), "unknown group")]:
        with pytest.raises(ProfileError, match=message):
            build("myofullbody", profile_path=_edited(tmp_path, edit))
