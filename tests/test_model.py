import mujoco
import numpy as np
import pytest

from hbc.errors import HbcError
from hbc.model import Condition, build, condition_by_name, load_model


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

    from hbc.model import load_model

    monkeypatch.chdir(tmp_path)
    rel = os.path.relpath(ms_human_path, tmp_path)
    assert rel.startswith("..")
    assert load_model("ms-human-700", rel).nu == 700
