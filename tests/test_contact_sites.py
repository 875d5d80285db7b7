"""A contact on a long bone takes the clinical site of the nearer end: the knee end of the
femur is the knee, its hip end the hip; the elbow end of the humerus is the elbow."""

import pytest

from hbc.model.build import build
from hbc.model.mujoco_tools import posed
from hbc.trial.summary import contact_site


@pytest.fixture(scope="module")
def built():
    model, profile, _ = build("myofullbody")
    return model, profile, posed(model, profile.q_ref)


@pytest.mark.parametrize("bone, proximal, distal, near, far", [
    ("femur_r", "femur_r", "tibia_r", "hip_pelvis", "knee_shin"),
    ("femur_l", "femur_l", "tibia_l", "hip_pelvis", "knee_shin"),
    ("humerus_r", "humerus_r", "ulna_r", "shoulder_upper_arm", "elbow_forearm"),
    ("radius_l", "ulna_l", "lunate_l", "elbow_forearm", "hand_wrist"),
])
def test_the_nearer_end_of_a_long_bone_names_the_site(built, bone, proximal, distal, near, far):
    model, profile, data = built
    a, b = data.xpos[model.body(proximal).id], data.xpos[model.body(distal).id]
    body = model.body(bone).id
    for share, site in ((0.1, near), (0.45, near), (0.55, far), (0.95, far), (1.05, far)):
        got, fraction = contact_site(model, profile, body, a + share * (b - a), profile.q_ref)
        assert got == site and fraction == pytest.approx(share, abs=1e-9), (share, got)


def test_other_bodies_take_their_region_s_clinical_site(built):
    model, profile, data = built
    assert contact_site(model, profile, model.body("pelvis").id, data.xpos[model.body("pelvis").id],
                        profile.q_ref) == ("hip_pelvis", None)
    assert contact_site(model, profile, model.body("head").id, [0, 0, 1.7], profile.q_ref) == ("head", None)
    assert contact_site(model, profile, model.body("tibia_r").id, [0, 0, 0.4], profile.q_ref) == ("knee_shin", None)
