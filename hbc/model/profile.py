"""Model profiles: the bodies, points, joints, muscles and regions HBC uses, by name.

A profile is a YAML file (shipped ones live in hbc/model/profiles/); resolving it against a
compiled model turns names into ids and fails on the first name the model lacks.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import functools
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import yaml

from hbc.core.config import config_from_dict, read_yaml
from hbc.core.errors import ConfigError, ProfileError
from hbc.model.mujoco_tools import object_id

# the profile's body regions against the regions of the clinical fall studies (data/reference)
CLINICAL_REGION = {
    "head": "head", "trunk": "torso_shoulder", "pelvis": "hip_pelvis", "upper_arm": "shoulder_upper_arm",
    "forearm": "elbow_forearm", "hand": "hand_wrist", "thigh": "hip_pelvis", "shank": "knee_shin",
    "foot": "foot",
}
MEASURED_JOINT_GROUPS = ("hip_flexion", "hip_rotation", "knee", "lumbar")  # the standing measures' joints
REGIONS = ("head", "trunk", "pelvis", "upper_arm", "forearm", "hand", "thigh", "shank", "foot")
_REQUIRED = ("name", "bodies", "support_points", "planned_joints", "posture", "start",
             "muscles", "emg_muscles", "hip_flexion", "regions")


def builtin_profiles() -> list[str]:
    return sorted(p.name[:-5] for p in resources.files("hbc.model.profiles").iterdir() if p.name.endswith(".yaml"))


def load_profile_file(name_or_path: str | Path) -> dict[str, Any]:
    """The raw profile mapping of a shipped profile name or a YAML path."""
    text = str(name_or_path)
    if text in builtin_profiles():
        source = resources.files("hbc.model.profiles").joinpath(f"{text}.yaml")
        where = f"profile {text}"
    else:
        source = Path(text)
        where = f"profile {text}"
        if source.suffix not in (".yaml", ".yml"):
            raise ProfileError(f"unknown model or profile {text!r} (known: {', '.join(builtin_profiles())}, or a .yaml path)")
        if not source.is_file():
            raise ProfileError(f"{where}: file not found")
    try:
        raw = read_yaml(source, "profile")
    except ConfigError as e:
        raise ProfileError(str(e)) from None
    if not isinstance(raw, dict):
        raise ProfileError(f"{where}: expected a mapping at the top level")
    for key in _REQUIRED:
        if key not in raw:
            raise ProfileError(f"{where}: missing key {key!r}")
    return raw


def contact_variant(name_or_path: str | Path, changes: dict | None, folder: str | Path) -> Path:
    """The profile written into `folder` with its `contact:` settings updated by `changes`, or
    without the section (changes None: the contact as the model file loads), for a measurement
    of one contact against another. The copy keeps the profile's name."""
    raw = load_profile_file(name_or_path)
    if changes is None:
        raw.pop("contact", None)
    else:
        raw["contact"] = {**(raw.get("contact") or {}), **changes}
    path = Path(folder) / f"{raw['name']}.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


@dataclass(frozen=True)
class SupportPoint:
    name: str
    body: int
    pos: np.ndarray  # position in the body's frame (a site's, or the profile's pos)
    contact_bodies: tuple[int, ...]


@dataclass(frozen=True)
class Profile:
    """A profile resolved against one compiled model."""

    name: str
    raw: dict[str, Any]
    forward: np.ndarray
    head: int | None  # None: a profile without a head (legs and pelvis); C_R then tilts the pelvis
    pelvis: int
    feet: tuple[int, ...]
    support_points: tuple[SupportPoint, ...]
    planned_joints: tuple[str, ...]
    planned_qpos: np.ndarray  # qpos address of each planned joint
    planned_range: np.ndarray  # (nz, 2) joint limits
    planned_sigma: np.ndarray
    q_ref: np.ndarray  # natural standing posture, full qpos
    imitation_qpos: np.ndarray  # qpos addresses compared with q_ref in C_I
    imitation_dof: np.ndarray  # the same joints' dof addresses (the joint-velocity term)
    perturbation_std: float
    ground_clearance: float
    muscle_groups: dict[str, dict[str, np.ndarray]]  # group -> side -> actuator ids
    emg_muscles: tuple[str, ...]
    hip_flexion: dict[str, int]  # side -> joint id
    body_region: tuple[str, ...]  # region of every body ("world" for body 0)
    # the quiet-standing measures' heel points (indices of support_points) and joint groups
    # (group -> qpos addresses); empty when the profile has no standing_measures section
    heel_points: tuple[int, ...] = ()
    # long bones whose contacts take the clinical site of the nearer end: body -> (the bone's
    # proximal and distal landmark bodies, whose origins are the joint centres, and the two sites)
    long_bones: dict[int, tuple[int, int, str, str]] = dataclasses.field(default_factory=dict)
    measured_joints: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)

    @property
    def nz(self) -> int:
        return len(self.planned_joints)

    @property
    def top(self) -> int:
        """The body whose height C_H scores: the head, or the pelvis in a profile without one."""
        return self.pelvis if self.head is None else self.head

    @functools.cached_property
    def support_bodies(self) -> np.ndarray:
        return np.array([p.body for p in self.support_points])

    @functools.cached_property
    def support_body_set(self) -> np.ndarray:
        """The distinct bodies the support points are on (heel, toes), in id order."""
        return np.unique(self.support_bodies)

    @functools.cached_property
    def support_local(self) -> np.ndarray:
        """(m, 3) each support point in its body's frame."""
        return np.stack([p.pos for p in self.support_points])

    @functools.cached_property
    def feet_points(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Support points of the right and of the left foot (by the names' _r/_l suffix), or
        None when the names do not say."""
        right = [i for i, p in enumerate(self.support_points) if p.name.endswith("_r")]
        left = [i for i, p in enumerate(self.support_points) if p.name.endswith("_l")]
        return (np.array(right), np.array(left)) if right and left else None

    def muscle_ids(self, group: str, side: str | None = None) -> np.ndarray:
        sides = self.muscle_groups[group]
        if side is None:
            return np.concatenate([sides["left"], sides["right"]])
        return sides[side]


def _id(model, kind: str, name: str, where: str) -> int:
    return object_id(model, kind, name, f"profile {where}", ProfileError)


def root_joints(model: mujoco.MjModel) -> np.ndarray:
    """Joints that move the whole body: a free joint, or the joints of the first
    body under the world that carry no muscle moment (MS-Human-700's pelvis_t*/tilt...)."""
    roots = [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if roots:
        return np.array(roots)
    first = [j for j in range(model.njnt) if model.body_parentid[model.jnt_bodyid[j]] == 0]
    return np.array(first, dtype=int)


def resolve(raw: dict[str, Any], model: mujoco.MjModel) -> Profile:
    """The profile's names as the model's ids, one section after another; the first name the
    model lacks is an error."""
    where = raw.get("name", "?")
    head, pelvis, feet = _bodies(raw, model, where)
    points = _support_points(raw, model, where)
    planned, qadr, limits = _planned_joints(raw, model, where)
    q_ref = _posture(raw, model, where)
    imitation, imitation_dof = _imitated_joints(model)
    _check_settings(raw, where)
    start = raw["start"] or {}
    groups, emg = _muscles(raw, model, where)
    hip = {s: _id(model, "joint", raw["hip_flexion"][s], where) for s in ("left", "right")}
    regions = _body_regions(raw, model, where)
    heels, measured = _standing_measures(raw, model, points, where)
    bones = _long_bones(raw, model, where)
    return Profile(
        name=str(raw["name"]), raw=raw, forward=np.asarray(raw.get("forward", [1, 0, 0]), float),
        head=head, pelvis=pelvis, feet=feet, support_points=points,
        planned_joints=tuple(planned), planned_qpos=qadr, planned_range=limits,
        planned_sigma=np.array([float(s) for s in planned.values()]), q_ref=q_ref,
        imitation_qpos=imitation, imitation_dof=imitation_dof,
        perturbation_std=float(start.get("perturbation_std", 0.0)),
        ground_clearance=float(start.get("ground_clearance", 0.0)),
        muscle_groups=groups, emg_muscles=emg, hip_flexion=hip, body_region=regions,
        heel_points=heels, measured_joints=measured, long_bones=bones,
    )


def _bodies(raw: dict, model, where: str) -> tuple[int | None, int, tuple[int, ...]]:
    b = raw["bodies"]
    for key in ("pelvis", "feet"):
        if key not in b:
            raise ProfileError(f"profile {where}: bodies.{key} missing")
    head = _id(model, "body", b["head"], where) if b.get("head") is not None else None
    pelvis = _id(model, "body", b["pelvis"], where)
    if head == pelvis:  # C_R would be the constant 300 · (1 − 0)
        raise ProfileError(f"profile {where}: bodies.head and bodies.pelvis are the same body {b['head']!r}; "
                           "the rotation cost needs the head-minus-pelvis direction (a model without a head: "
                           "leave bodies.head out, and the rotation cost tilts the pelvis's own up axis)")
    return head, pelvis, tuple(_id(model, "body", n, where) for n in b["feet"])


def _support_points(raw: dict, model, where: str) -> tuple[SupportPoint, ...]:
    points = []
    for p in raw["support_points"]:
        if "site" in p:
            site = _id(model, "site", p["site"], where)
            body, pos = int(model.site_bodyid[site]), model.site_pos[site].copy()
        elif "body" in p and "pos" in p:
            body, pos = _id(model, "body", p["body"], where), np.asarray(p["pos"], float)
        else:
            raise ProfileError(f"profile {where}: support point {p.get('name')!r} needs a site, or a body and pos")
        contact = tuple(_id(model, "body", n, where) for n in p.get("contact_bodies", []))
        if not contact:
            raise ProfileError(f"profile {where}: support point {p.get('name')!r} needs contact_bodies")
        points.append(SupportPoint(str(p.get("name", f"point{len(points)}")), body, pos, contact))
    if len(points) < 3:
        raise ProfileError(f"profile {where}: needs at least 3 support points, got {len(points)}")
    return tuple(points)


def _planned_joints(raw: dict, model, where: str) -> tuple[dict, np.ndarray, np.ndarray]:
    """The planned joints' spreads, qpos addresses and ranges (a joint without limits: ±π)."""
    planned = raw["planned_joints"]
    if not isinstance(planned, dict) or not planned:
        raise ProfileError(f"profile {where}: planned_joints must map joint names to sampling spreads")
    jids = [_id(model, "joint", n, where) for n in planned]
    for n, s in planned.items():
        if not isinstance(s, (int, float)) or s <= 0:
            raise ProfileError(f"profile {where}: planned_joints.{n} spread must be a positive number, got {s!r}")
    qadr = np.array([model.jnt_qposadr[j] for j in jids])
    limits = np.array([model.jnt_range[j] if model.jnt_limited[j] else (-np.pi, np.pi) for j in jids], float)
    return planned, qadr, limits


def _posture(raw: dict, model, where: str) -> np.ndarray:
    """The natural standing posture q_ref: the keyframe (or qpos0) with the profile's overrides."""
    posture = raw["posture"] or {}
    q_ref = model.qpos0.copy()
    key = posture.get("keyframe")
    if key is not None:
        if not (0 <= int(key) < model.nkey):
            raise ProfileError(f"profile {where}: posture.keyframe {key} not in the model (nkey={model.nkey})")
        q_ref = model.key_qpos[int(key)].copy()
    for n, v in (posture.get("qpos") or {}).items():
        q_ref[model.jnt_qposadr[_id(model, "joint", n, where)]] = float(v)
    return q_ref


def _imitated_joints(model) -> tuple[np.ndarray, np.ndarray]:
    """C_I's joints: every hinge and slide but the root's, as qpos and dof addresses."""
    roots = set(root_joints(model).tolist())
    scalar = [j for j in range(model.njnt) if model.jnt_type[j] in (2, 3) and j not in roots]
    return (np.array([model.jnt_qposadr[j] for j in scalar], dtype=int),
            np.array([model.jnt_dofadr[j] for j in scalar], dtype=int))


def _check_settings(raw: dict, where: str) -> None:
    if raw.get("settings") is not None:
        try:
            config_from_dict(raw["settings"])
        except ConfigError as e:
            raise ProfileError(f"profile {where}: settings: {e}") from None


def _muscles(raw: dict, model, where: str) -> tuple[dict, tuple[str, ...]]:
    groups = {}
    for g, sides in (raw["muscles"] or {}).items():
        if not isinstance(sides, dict) or set(sides) != {"left", "right"}:
            raise ProfileError(f"profile {where}: muscles.{g} needs left and right lists")
        groups[g] = {s: np.array([_id(model, "actuator", n, where) for n in names]) for s, names in sides.items()}
    emg = tuple(raw["emg_muscles"])
    for g in emg:
        if g not in groups:
            raise ProfileError(f"profile {where}: emg muscle group {g!r} is not under muscles")
    return groups, emg


def _body_regions(raw: dict, model, where: str) -> tuple[str, ...]:
    """Every body's region ("world" for body 0, "other" for a body no pattern matches)."""
    regions = raw["regions"]
    for r in regions:
        if r not in REGIONS:
            raise ProfileError(f"profile {where}: unknown body region {r!r} (known: {', '.join(REGIONS)})")
    names = [model.body(i).name for i in range(model.nbody)]
    body_region = ["world"] + ["other"] * (model.nbody - 1)
    for region, patterns in regions.items():
        for pat in patterns:
            hits = [i for i in range(1, model.nbody) if fnmatch.fnmatchcase(names[i], pat)]
            if not hits:
                raise ProfileError(f"profile {where}: regions.{region} pattern {pat!r} matches no body of the model")
            for i in hits:
                if body_region[i] == "other":
                    body_region[i] = region
    return tuple(body_region)



def _standing_measures(raw: dict, model, points, where: str) -> tuple[tuple[int, ...], dict[str, np.ndarray]]:
    """The heel points and joint groups the quiet-standing columns measure."""
    spec = raw.get("standing_measures") or {}
    names = [p.name for p in points]
    heels = []
    for name in spec.get("heels") or []:
        if name not in names:
            raise ProfileError(f"profile {where}: standing_measures.heels names {name!r}, not a support point")
        heels.append(names.index(name))
    if heels and len(heels) != 2:
        raise ProfileError(f"profile {where}: standing_measures.heels needs the two heel points, got {len(heels)}")
    joints = {}
    for group, members in (spec.get("joints") or {}).items():
        if group not in MEASURED_JOINT_GROUPS:
            raise ProfileError(f"profile {where}: standing_measures.joints.{group}: unknown group "
                               f"(known: {', '.join(MEASURED_JOINT_GROUPS)})")
        joints[group] = np.array([model.jnt_qposadr[_id(model, "joint", n, where)] for n in members], dtype=int)
    return tuple(heels), joints


def _long_bones(raw: dict, model, where: str) -> dict[int, tuple[int, int, str, str]]:
    """The contact_sites section: each long bone's bodies, its proximal and distal landmark
    bodies and the clinical sites of its two halves."""
    sites = set(CLINICAL_REGION.values())
    bones = {}
    for k, bone in enumerate(raw.get("contact_sites") or []):
        here = f"contact_sites[{k}]"
        if not isinstance(bone, dict) or set(bone) != {"bodies", "from", "to", "sites"}:
            raise ProfileError(f"profile {where}: {here} needs bodies, from, to and sites")
        if len(bone["sites"]) != 2 or not set(bone["sites"]) <= sites:
            raise ProfileError(f"profile {where}: {here}.sites must be two of {', '.join(sorted(sites))}")
        ends = (_id(model, "body", bone["from"], where), _id(model, "body", bone["to"], where))
        for name in bone["bodies"]:
            bones[_id(model, "body", name, where)] = (*ends, *bone["sites"])
    return bones
