"""Building a model for a trial: load it by profile, apply the named condition."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from hbc.core.config import parse_override
from hbc.core.errors import ConfigError, HbcError
from hbc.model.condition import Condition
from hbc.model.device import Exoskeleton, add_actuators
from hbc.model.mujoco_tools import posed
from hbc.model.profile import Profile, load_profile_file, resolve, root_joints
from hbc.model.stance import balanced, ground_gap
from hbc.model.support import stance_widths, support_point_positions


def model_xml_path(raw_profile: dict, path: str | os.PathLike | None) -> Path:
    spec = raw_profile.get("model") or {}  # how to find the model; --model-path replaces it
    name = raw_profile["name"]
    if path is not None:
        p = Path(path)
    elif "package_model" in spec:
        import musclemimic_models

        return Path(musclemimic_models.get_xml_path(spec["package_model"]))
    elif spec.get("path_env") and os.environ.get(spec["path_env"]):
        p = Path(os.environ[spec["path_env"]])
    else:
        env = spec.get("path_env")
        hint = f" or set {env}" if env else ""
        raise HbcError(f"model {name!r} needs its MJCF file: pass --model-path (model_path in a study config){hint}")
    if p.is_dir():
        xmls = sorted(p.glob("*.xml"))
        if len(xmls) != 1:
            raise HbcError(f"model path {p} is a folder; name its entry .xml file")
        p = xmls[0]
    if not p.is_file():
        raise HbcError(f"model file not found: {p}")
    # MuJoCo resolves mesh paths like "../Geometry/x.stl" wrongly under a path that starts with "../"
    return p.resolve()


CONE = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
CONTACT_OPTIONS = ("cone", "impratio", "noslip_iterations", "feet_condim")


def contact_options(raw_profile: dict) -> dict:
    """The profile's `contact:` settings (MuJoCo's friction cone, impratio and noslip
    iterations, and the feet geoms' condim, over what the model file sets), checked; {} when
    it has none."""
    given = raw_profile.get("contact") or {}
    where = f"profile {raw_profile.get('name')}: contact"
    if not isinstance(given, dict) or set(given) - set(CONTACT_OPTIONS):
        raise HbcError(f"{where} takes only {', '.join(CONTACT_OPTIONS)}, got {given!r}")
    if "cone" in given and given["cone"] not in CONE:
        raise HbcError(f"{where}.cone must be one of {', '.join(CONE)}, got {given['cone']!r}")
    if "impratio" in given and not (isinstance(given["impratio"], (int, float)) and given["impratio"] >= 1):
        raise HbcError(f"{where}.impratio must be a number >= 1, got {given['impratio']!r}")
    if "noslip_iterations" in given and not (isinstance(given["noslip_iterations"], int)
                                             and given["noslip_iterations"] >= 0):
        raise HbcError(f"{where}.noslip_iterations must be an integer >= 0, got {given['noslip_iterations']!r}")
    if "feet_condim" in given and given["feet_condim"] not in (1, 3, 4, 6):
        raise HbcError(f"{where}.feet_condim must be 1, 3, 4 or 6, got {given['feet_condim']!r}")
    return dict(given)


def contact_changes(items: list[str], raw_profile: dict, flag: str = "--contact") -> dict:
    """KEY=VALUE items (a command line's) as contact settings {key: value}, checked as the
    profile's `contact:` section with them would be, before any compute."""
    changes = {}
    for item in items:
        path, value = parse_override(item)
        if len(path) != 1:
            raise ConfigError(f"{flag} {item}: expected KEY=VALUE with one of the contact keys")
        changes[path[0]] = value
    contact_options({**raw_profile, "contact": {**(raw_profile.get("contact") or {}), **changes}})
    return changes


def model_spec(raw_profile: dict, path=None, exo: Exoskeleton | None = None) -> mujoco.MjSpec:
    """The model file a profile names, with the profile's contact settings and the hip
    exoskeleton's actuators if given (the trial model and its rollout model both start here)."""
    contact = contact_options(raw_profile)
    spec = mujoco.MjSpec.from_file(str(model_xml_path(raw_profile, path)))
    if "cone" in contact:
        spec.option.cone = CONE[contact["cone"]]
    if "impratio" in contact:
        spec.option.impratio = float(contact["impratio"])
    if "noslip_iterations" in contact:
        spec.option.noslip_iterations = int(contact["noslip_iterations"])
    if "feet_condim" in contact:  # torsional (4) and rolling (6) friction at the feet, as the geoms' friction gives
        for name in raw_profile["bodies"]["feet"]:
            body = spec.body(name)
            if body is None:
                raise HbcError(f"profile {raw_profile['name']}: no body named {name!r} for contact.feet_condim")
            for geom in body.geoms:
                geom.condim = int(contact["feet_condim"])
    if exo is not None:
        add_actuators(spec, raw_profile["hip_flexion"], exo)
    return spec


def contact_record(model: mujoco.MjModel) -> dict:
    """The foot-floor contact solver settings a model runs with, for the records."""
    cone = {int(v): k for k, v in CONE.items()}[int(model.opt.cone)]
    return {"cone": cone, "impratio": float(model.opt.impratio), "noslip_iterations": int(model.opt.noslip_iterations),
            "condim": sorted({int(c) for c in model.geom_condim})}


def load_model(profile: str = "myofullbody", path=None, *, exo: Exoskeleton | None = None) -> mujoco.MjModel:
    """Compile the model a profile names, with the hip exoskeleton's actuators if given."""
    raw = load_profile_file(profile)
    xml = model_xml_path(raw, path)
    try:
        model = model_spec(raw, xml, exo).compile()
    except HbcError:
        raise
    except Exception as e:  # mujoco raises ValueError with multi-line messages
        raise HbcError(f"cannot load model {xml}: {str(e).splitlines()[0]}") from None
    return model


def apply_condition(model: mujoco.MjModel, profile: Profile, condition: Condition) -> dict[str, float]:
    """Scale muscle force capacity in place; return actuator name -> factor applied."""
    applied = {}
    for ids, factor in condition.scaled_actuators(model, profile):
        for i in ids:
            for prm in (model.actuator_gainprm, model.actuator_biasprm):
                # force < 0 means "derive from scale / acc0": scale that instead
                col = 2 if prm[i, 2] > 0 else 3
                prm[i, col] *= factor
            applied[model.actuator(int(i)).name] = float(factor)
    return applied


def profile_source(profile_name: str | None, profile_path: str | None) -> str:
    """What names the profile: a profile file of one's own, else a shipped name (MyoFullBody's by default)."""
    return profile_path or profile_name or "myofullbody"


def build(profile_name: str | None = None, path=None, condition: Condition | None = None,
          profile_path: str | None = None):
    """(model, profile, applied changes) for a trial."""
    raw = load_profile_file(profile_source(profile_name, profile_path))
    if profile_path and profile_name and raw["name"] != profile_name:
        raise HbcError(f"--model {profile_name} but the profile {profile_path} is for {raw['name']!r}: "
                       "give one of them, or both for the same model")
    condition = condition or Condition()
    model = load_model(profile_source(profile_name, profile_path), path, exo=condition.exo)
    profile = balanced(model, resolve(raw, model))
    applied = apply_condition(model, profile, condition)
    return model, profile, applied


def vertical_root_dof(model: mujoco.MjModel) -> int:
    """qpos address that moves the whole body up."""
    d = posed(model, model.qpos0)
    for j in root_joints(model):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.jnt_qposadr[j]) + 2
    for j in root_joints(model):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and abs(d.xaxis[j][2]) > 0.9:
            return int(model.jnt_qposadr[j])
    raise HbcError("cannot find a vertical root joint to place the model on the ground")


def place_on_ground(model: mujoco.MjModel, data: mujoco.MjData, profile: Profile) -> None:
    """Shift the body vertically so its lowest foot geom is `ground_clearance` above the floor."""
    adr = vertical_root_dof(model)
    sign = 1.0
    d = posed(model, data.qpos)
    j = [j for j in root_joints(model) if model.jnt_qposadr[j] == adr or model.jnt_type[j] == 0][0]
    if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE:
        sign = float(np.sign(d.xaxis[j][2]))
    gap = ground_gap(model, d, profile.feet)
    data.qpos[adr] += sign * (profile.ground_clearance - gap)


def natural_stance(model: mujoco.MjModel, profile: Profile) -> tuple[float, float | None]:
    """The cost's targets from the natural standing posture placed on the floor: the head's
    height above the feet (C_H), and the horizontal distance between the feet's support-point
    centroids (the stance term; None when the profile does not say which point is which foot)."""
    placed = mujoco.MjData(model)
    placed.qpos[:] = profile.q_ref
    place_on_ground(model, placed, profile)
    ref = posed(model, placed.qpos)
    points = support_point_positions(profile, ref.xpos[None], ref.xmat[None])
    height = float(ref.xpos[profile.top, 2] - points[0, :, 2].mean())
    return height, (float(stance_widths(profile, points)[0]) if profile.feet_points is not None else None)
