"""The support polygon: convex hull of the heel and toe points in ground contact, and where
those points are (from the bodies' poses and a model profile's points)."""

from __future__ import annotations

import numpy as np


def support_point_positions(profile, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    """(n, m, 3) world positions of the profile's support points from body poses."""
    bodies, local = profile.support_bodies, profile.support_local
    rot = xmat[:, bodies].reshape(len(xmat), len(bodies), 3, 3)
    return xpos[:, bodies] + np.einsum("nmij,mj->nmi", rot, local)


def stance_widths(profile, support_points: np.ndarray) -> np.ndarray:
    """(n,) horizontal distance between the right and the left foot's support-point centroids."""
    right, left = profile.feet_points
    return norm(support_points[:, right, :2].mean(axis=1) - support_points[:, left, :2].mean(axis=1))


def norm(x: np.ndarray) -> np.ndarray:
    """np.linalg.norm(x, axis=-1), the same sums, without its dispatch (called every rollout step)."""
    return np.sqrt(np.add.reduce(x * x, axis=-1))


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise hull vertices of (m, 2) points (monotone chain)."""
    pts = np.unique(np.asarray(points, float), axis=0)
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def area(hull: np.ndarray) -> float:
    if len(hull) < 3:
        return 0.0
    x, y = hull[:, 0], hull[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def centroid(hull: np.ndarray) -> np.ndarray:
    """Area centroid of a hull; the mean of the points when it has no area."""
    a = area(hull)
    if abs(a) < 1e-12:
        return hull.mean(axis=0) if len(hull) else np.full(2, np.nan)
    x, y = hull[:, 0], hull[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    c = x * yn - xn * y
    return np.array([np.sum((x + xn) * c), np.sum((y + yn) * c)]) / (6 * a)


def contains(hull: np.ndarray, point) -> bool:
    """Inside or on the boundary of a counter-clockwise hull; False without area."""
    if len(hull) < 3:
        return False
    p = np.asarray(point, float)
    e = np.roll(hull, -1, axis=0) - hull
    r = p - hull
    return bool(np.all(e[:, 0] * r[:, 1] - e[:, 1] * r[:, 0] >= -1e-12))
