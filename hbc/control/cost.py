"""The balance cost C = w_H·C_H + w_R·C_R + w_Pc·C_Pc + w_Vc·C_Vc + w_I·C_I, vectorised
over simulations (leading axis), and four terms the paper does not have, off by default
(both shipped profiles set the heading and the stance term): w_heading·|pelvis yaw from the
start's facing|, w_qvel·|q̇| over the same joints as C_I, w_stance·|distance between the feet
− the natural posture's| (docs/experiments/long-standing.md, "Standing to 60 s: heading and stance terms"), and
w_travel·(mean horizontal travel of the support points since the rollout began), which only
a rollout has (0 for a recorded frame; "the planner's temperature"), and w_tilt·(1 − the
vertical component of the pelvis's natural-posture up axis) (docs/experiments/feet.md,
"posture on the planted feet"), and w_foot_tilt·(the same of the support points' bodies,
averaged) (docs/experiments/feet.md, "the feet's tilt in the cost")."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hbc.core.config import CostWeights
from hbc.core.errors import ConfigError
from hbc.model.posture import pelvis_forward, pelvis_forward_local, pelvis_up_local, up_local
from hbc.model.profile import Profile
from hbc.model.support import norm as _norm
from hbc.model.support import stance_widths, support_point_positions

TERMS = ("height", "rotation", "com_position", "com_velocity", "imitation", "heading", "joint_velocity", "stance",
         "foot_travel", "pelvis_tilt", "foot_tilt")


@dataclass
class BalanceState:
    """What the cost reads, for n simulations."""

    head: np.ndarray  # (n, 3) the head's position; the pelvis's in a profile without a head
    pelvis: np.ndarray  # (n, 3)
    support_points: np.ndarray  # (n, m, 3) heel and toe points
    com: np.ndarray  # (n, 3)
    com_velocity: np.ndarray  # (n, 2) horizontal
    qpos: np.ndarray  # (n, nq)
    pelvis_rotation: np.ndarray | None = None  # (n, 9) row-major, for the heading term
    qvel: np.ndarray | None = None  # (n, nv), for the joint-velocity term
    support_start: np.ndarray | None = None  # (n, m, 2) where the support points stood when the rollout began
    support_rotation: np.ndarray | None = None  # (n, k, 9) row-major, of Profile.support_body_set


def state_from_arrays(profile: Profile, xpos, xmat, subtree_com, qpos, com_velocity, qvel=None,
                      support_start=None) -> BalanceState:
    return BalanceState(
        head=xpos[:, profile.top], pelvis=xpos[:, profile.pelvis],
        support_points=support_point_positions(profile, xpos, xmat),
        com=subtree_com[:, 0], com_velocity=com_velocity, qpos=qpos,
        pelvis_rotation=xmat[:, profile.pelvis], qvel=qvel, support_start=support_start,
        support_rotation=xmat[:, profile.support_body_set],
    )


def at_capture_point(s: BalanceState, g: float) -> BalanceState:
    """The state with its CoM moved horizontally to the capture point, CoM + v·sqrt(z/g):
    where the body would come to rest as a linear inverted pendulum."""
    z = np.maximum(s.com[:, 2:3], 1e-6)
    com = np.column_stack([s.com[:, :2] + s.com_velocity * np.sqrt(z / g), s.com[:, 2]])
    return dataclasses.replace(s, com=com)


class BalanceCost:
    def __init__(self, profile: Profile, weights: CostWeights, standing_height: float,
                 pelvis_forward: np.ndarray | None = None, stance_width: float | None = None,
                 pelvis_up: np.ndarray | None = None, feet_up: np.ndarray | None = None):
        """pelvis_forward: the pelvis-fixed direction that faces the profile's `forward` in the
        natural posture (hbc.model.posture.pelvis_forward_local); the heading term needs it.
        stance_width: the natural posture's (hbc.model.build.natural_stance); the stance term needs it.
        pelvis_up: the pelvis-fixed direction that points up in the natural posture
        (hbc.model.posture.pelvis_up_local); the rotation term of a profile without a head needs it.
        feet_up: (k, 3) the same of the support points' bodies (hbc.model.posture.up_local); the
        foot-tilt term needs it."""
        self.profile = profile
        self.weights = weights
        self.standing_height = standing_height  # head-to-feet height of the natural posture
        self.w = np.array([getattr(weights, t) for t in TERMS])
        self.weighted = tuple((t, w) for t, w in zip(TERMS, self.w) if w)
        self.imitation_ref = profile.q_ref[profile.imitation_qpos]
        if weights.heading and pelvis_forward is None:
            raise ValueError("the heading term needs the pelvis's forward direction")  # a caller's slip
        self.pelvis_forward = pelvis_forward
        if (profile.head is None and weights.rotation or weights.pelvis_tilt) and pelvis_up is None:
            raise ValueError("the pelvis's up direction is needed")  # a caller's slip
        self.pelvis_up = pelvis_up if profile.head is None else None  # the rotation term's, without a head
        self.pelvis_up_tilt = pelvis_up
        if weights.foot_tilt and feet_up is None:
            raise ValueError("the feet's up directions are needed")  # a caller's slip
        self.feet_up = feet_up
        if weights.stance and stance_width is None:
            raise ConfigError(f"bad config value cost.stance={weights.stance!r}: the stance term needs the natural "
                              "stance width, and the profile's support points do not say which foot they are on "
                              "(names ending _r and _l)")
        self.stance_width = stance_width
        facing = np.asarray(profile.forward, float)[:2]
        self.facing = facing / np.linalg.norm(facing)

    @classmethod
    def for_model(cls, model, profile: Profile, weights: CostWeights, standing_height: float,
                  stance_width: float | None) -> "BalanceCost":
        """The cost with the pelvis's natural-posture directions read from the model."""
        return cls(profile, weights, standing_height, pelvis_forward_local(model, profile), stance_width,
                   pelvis_up_local(model, profile) if profile.head is None or weights.pelvis_tilt else None,
                   up_local(model, profile, profile.support_body_set) if weights.foot_tilt else None)

    def heading(self, s: BalanceState) -> np.ndarray:
        """|yaw| (rad) of the pelvis's forward direction from the profile's `forward`."""
        f = pelvis_forward(s.pelvis_rotation, self.pelvis_forward)
        cross = self.facing[0] * f[:, 1] - self.facing[1] * f[:, 0]
        return np.abs(np.arctan2(cross, f[:, :2] @ self.facing))

    def terms(self, s: BalanceState, names: tuple[str, ...] = TERMS) -> dict[str, np.ndarray]:
        out = {}
        feet = s.support_points
        if "height" in names:
            out["height"] = np.abs((s.head[:, 2] - feet[..., 2].mean(axis=-1)) - self.standing_height)
        if "rotation" in names and self.pelvis_up is None:
            t = s.head - s.pelvis
            t = t / np.maximum(_norm(t)[:, None], 1e-12)
            out["rotation"] = 1.0 - t[:, 2]
        elif "rotation" in names and s.pelvis_rotation is not None:
            out["rotation"] = 1.0 - (np.reshape(s.pelvis_rotation, (-1, 3, 3)) @ self.pelvis_up)[:, 2]
        if "com_position" in names:
            out["com_position"] = _norm(s.com[:, :2] - feet[..., :2].mean(axis=-2))
        if "com_velocity" in names:
            out["com_velocity"] = _norm(s.com_velocity)
        if "imitation" in names:
            out["imitation"] = _norm(s.qpos[:, self.profile.imitation_qpos] - self.imitation_ref)
        if "heading" in names and self.pelvis_forward is not None and s.pelvis_rotation is not None:
            out["heading"] = self.heading(s)
        if "joint_velocity" in names and s.qvel is not None:
            out["joint_velocity"] = _norm(s.qvel[:, self.profile.imitation_dof])
        if "stance" in names and self.stance_width is not None:
            out["stance"] = np.abs(stance_widths(self.profile, feet) - self.stance_width)
        if "pelvis_tilt" in names and self.pelvis_up_tilt is not None and s.pelvis_rotation is not None:
            out["pelvis_tilt"] = 1.0 - (np.reshape(s.pelvis_rotation, (-1, 3, 3)) @ self.pelvis_up_tilt)[:, 2]
        if "foot_tilt" in names and self.feet_up is not None and s.support_rotation is not None:
            up = np.einsum("nkij,kj->nki", np.reshape(s.support_rotation, (len(s.com), -1, 3, 3)), self.feet_up)
            out["foot_tilt"] = (1.0 - up[..., 2]).mean(axis=-1)
        if "foot_travel" in names:
            out["foot_travel"] = (np.zeros(len(s.com)) if s.support_start is None
                                  else _norm(feet[..., :2] - s.support_start).mean(axis=-1))
        return out

    def __call__(self, s: BalanceState) -> np.ndarray:
        terms = self.terms(s, tuple(t for t, _ in self.weighted))
        total = np.zeros(len(s.com))
        for t, w in self.weighted:
            if t not in terms:
                raise ValueError(f"cost term {t} is weighted but the state lacks what it reads")
            total += w * terms[t]
        return total
