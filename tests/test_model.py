import mujoco
import numpy as np
import pytest

from hbc.core.errors import HbcError
from hbc.model.build import build, load_model
from hbc.model.condition import Condition, condition_by_name


def test_healthy_model_is_the_model_as_it_loads():
    built, _, applied = build("myofullbody", condition=condition_by_name("healthy"))
    plain = load_model("myofullbody")
    assert applied == {}
    np.testing.assert_array_equal(built.actuator_gainprm, plain.actuator_gainprm)
    np.testing.assert_array_equal(built.body_mass, plain.body_mass)
    assert built.opt.gravity[2] == plain.opt.gravity[2] == pytest.approx(-9.81)


def test_injured_scales_only_the_left_rectus_femoris():
    built, _, applied = build("myofullbody", condition=condition_by_name("injured"))
    plain = load_model("myofullbody")
    i = mujoco.mj_name2id(plain, mujoco.mjtObj.mjOBJ_ACTUATOR, "recfem_l")
    assert applied == {"recfem_l": 0.3}
    assert built.actuator_gainprm[i, 2] == pytest.approx(0.3 * plain.actuator_gainprm[i, 2])
    assert built.actuator_biasprm[i, 2] == pytest.approx(0.3 * plain.actuator_biasprm[i, 2])
    others = np.arange(plain.nu) != i
    np.testing.assert_array_equal(built.actuator_gainprm[others], plain.actuator_gainprm[others])


def test_any_muscle_list_works_and_unknown_names_fail():
    _, _, applied = build("myofullbody", condition=Condition("x", {"soleus_r": 0.5, "gluteus_medius.left": 0.8}))
    assert applied == {"soleus_r": 0.5, "glmed1_l": 0.8, "glmed2_l": 0.8, "glmed3_l": 0.8}
    with pytest.raises(HbcError, match="no muscle named 'tail_r'"):
        build("myofullbody", condition=Condition("x", {"tail_r": 0.5}))
    with pytest.raises(HbcError, match="unknown condition 'zombie'"):
        condition_by_name("zombie")


def test_a_relative_model_path_with_dotdot_loads(ms_human_path, tmp_path, monkeypatch):
    # MuJoCo resolved the meshes of "../x/model.xml" wrongly; the path is made absolute first
    if ms_human_path is None:
        pytest.skip("MS-Human-700 not found")
    import os

    from hbc.model.build import load_model

    monkeypatch.chdir(tmp_path)
    rel = os.path.relpath(ms_human_path, tmp_path)
    assert rel.startswith("..")
    assert load_model("ms-human-700", rel).nu == 700


def test_a_profiles_contact_settings_reach_the_trial_and_rollout_models(tmp_path):
    import yaml

    from hbc.control.rollout_model import rollout_model
    from hbc.model.build import contact_record
    from hbc.model.profile import load_profile_file
    from hbc.trial.setup import prepare

    raw = load_profile_file("myofullbody")
    assert contact_record(load_model("myofullbody")) == {"cone": "elliptic", "impratio": 100.0, "noslip_iterations": 0,
                                                           "condim": [3, 4]}  # the profile's
    path = tmp_path / "firm.yaml"
    path.write_text(yaml.safe_dump({k: v for k, v in raw.items() if k != "contact"}))
    assert contact_record(prepare(None, None, None, None, str(path)).model) == {
        "cone": "pyramidal", "impratio": 1.0, "noslip_iterations": 0, "condim": [3]}  # as the model file loads
    firm_contact = {"cone": "elliptic", "impratio": 10, "noslip_iterations": 2, "feet_condim": 4}
    path.write_text(yaml.safe_dump({**raw, "contact": firm_contact}))
    s = prepare(None, None, None, None, str(path))
    firm = {"cone": "elliptic", "impratio": 10.0, "noslip_iterations": 2, "condim": [3, 4]}
    assert contact_record(s.model) == firm
    assert contact_record(rollout_model(s.model, s.profile, 0.002, "welded", None, *s.source).model) == firm
    from hbc.control.controllers import HBC
    for noslip, in_rollouts in ((True, 2), (False, 0)):
        s = prepare(None, None, {"planner": {"rollout_noslip": noslip, "threads": 1}}, None, str(path))
        assert (s.model.opt.noslip_iterations, HBC(s).rollout_model.model.opt.noslip_iterations) == (2, in_rollouts)
    for bad, what in (({"cone": "round"}, "contact.cone"), ({"impratio": 0.5}, "contact.impratio"),
                      ({"friction": 2}, "contact takes only"),
                      ({"feet_condim": 5}, "contact.feet_condim")):
        path.write_text(yaml.safe_dump({**raw, "contact": bad}))
        with pytest.raises(HbcError, match=what):
            prepare(None, None, None, None, str(path))
