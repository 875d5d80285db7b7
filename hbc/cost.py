"""The balance cost C = w_H·C_H + w_R·C_R + w_Pc·C_Pc + w_Vc·C_Vc + w_I·C_I, vectorised
over simulations (leading axis)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .config import CostWeights
from .profile import Profile

TERMS = ("height", "rotation", "com_position", "com_velocity", "imitation")


@dataclass
class BalanceState:
    """What the cost reads, for n simulations."""

    head: np.ndarray  # (n, 3)
    pelvis: np.ndarray  # (n, 3)
    support_points: np.ndarray  # (n, m, 3) heel and toe points
    com: np.ndarray  # (n, 3)
    com_velocity: np.ndarray  # (n, 2) horizontal
    qpos: np.ndarray  # (n, nq)


def support_point_positions(profile: Profile, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    """(n, m, 3) world positions of the profile's support points from body poses."""
    bodies, local = profile.support_bodies, profile.support_local
    rot = xmat[:, bodies].reshape(len(xmat), len(bodies), 3, 3)
    return xpos[:, bodies] + np.einsum("nmij,mj->nmi", rot, local)


def _norm(x: np.ndarray) -> np.ndarray:
    """np.linalg.norm(x, axis=-1), the same sums, without its dispatch (called every rollout step)."""
    return np.sqrt(np.add.reduce(x * x, axis=-1))


def state_from_arrays(profile: Profile, xpos, xmat, subtree_com, qpos, com_velocity) -> BalanceState:
    return BalanceState(
        head=xpos[:, profile.head], pelvis=xpos[:, profile.pelvis],
        support_points=support_point_positions(profile, xpos, xmat),
        com=subtree_com[:, 0], com_velocity=com_velocity, qpos=qpos,
    )


def at_capture_point(s: BalanceState, g: float) -> BalanceState:
    """The state with its CoM moved horizontally to the capture point, CoM + v·sqrt(z/g):
    where the body would come to rest as a linear inverted pendulum."""
    z = np.maximum(s.com[:, 2:3], 1e-6)
    com = np.column_stack([s.com[:, :2] + s.com_velocity * np.sqrt(z / g), s.com[:, 2]])
    return dataclasses.replace(s, com=com)


class BalanceCost:
    def __init__(self, profile: Profile, weights: CostWeights, standing_height: float):
        self.profile = profile
        self.weights = weights
        self.standing_height = standing_height  # head-to-feet height of the natural posture
        self.w = np.array([getattr(weights, t) for t in TERMS])
        self.imitation_ref = profile.q_ref[profile.imitation_qpos]

    def terms(self, s: BalanceState) -> dict[str, np.ndarray]:
        feet_z = s.support_points[..., 2].mean(axis=-1)
        height = np.abs((s.head[:, 2] - feet_z) - self.standing_height)
        t = s.head - s.pelvis
        t = t / np.maximum(_norm(t)[:, None], 1e-12)
        rotation = 1.0 - t[:, 2]
        centre = s.support_points[..., :2].mean(axis=-2)
        com_position = _norm(s.com[:, :2] - centre)
        com_velocity = _norm(s.com_velocity)
        imitation = _norm(s.qpos[:, self.profile.imitation_qpos] - self.imitation_ref)
        return dict(height=height, rotation=rotation, com_position=com_position,
                    com_velocity=com_velocity, imitation=imitation)

    def __call__(self, s: BalanceState) -> np.ndarray:
        terms = self.terms(s)
        return sum(self.w[i] * terms[t] for i, t in enumerate(TERMS))
