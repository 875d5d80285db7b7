"""Trial outcome, fall events and the measures of a fall, from recorded frames and the
non-foot ground touches of every physics step (hbc/trial/impacts.py).

stood: no body part but the feet touched the ground and the CoM is inside the live
support polygon at the end. A fall starts when the CoM leaves the polygon (the start of
the outside stretch that leads to the contact) and ends at the contact event: the peak
body–ground force of a non-foot body within `impact_window` s of the first non-foot touch,
found on every physics step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DIRECTIONS = ("forward", "left", "backward", "right")


@dataclass
class FallEvents:
    outcome: str  # stood | fell | diverged
    fall_onset_time: float | None
    contact_time: float | None
    fall_duration: float | None
    contact_index: int | None  # into the touch series
    standing_time: float  # time until the fall starts, or the whole trial
    first_touch_time: float | None = None  # first non-foot touch
    onset_frame: int | None = None


def fall_events(time: np.ndarray, com_inside: np.ndarray, touch_time: np.ndarray, touch_force: np.ndarray,
                diverged: bool = False, impact_window: float = 0.5) -> FallEvents:
    """time, com_inside: per recorded frame. touch_time, touch_force: per physics step on which
    a non-foot body touched the ground, the time and the largest such body's normal force."""
    time = np.asarray(time, float)
    inside = np.asarray(com_inside, bool)
    touch_time = np.asarray(touch_time, float)
    touch_force = np.asarray(touch_force, float)
    end = float(time[-1]) if len(time) else 0.0
    contact = first_touch = None
    if len(touch_time):
        first_touch = float(touch_time[0])
        window = np.flatnonzero(touch_time <= first_touch + impact_window)
        contact = int(window[np.argmax(touch_force[window])])
    if diverged:
        outcome = "diverged"
    elif contact is None and len(inside) and inside[-1]:
        return FallEvents("stood", None, None, None, None, end)
    else:
        outcome = "fell"
    contact_t = float(touch_time[contact]) if contact is not None else None
    # the last frame at or before the contact event (or the end)
    last = int(np.searchsorted(time, contact_t, side="right")) - 1 if contact_t is not None else len(time) - 1
    if last < 0:
        return FallEvents(outcome, None, contact_t, None, contact, end, first_touch)
    was_inside = np.flatnonzero(inside[: last + 1])
    if len(was_inside) == 0:
        onset = 0
    elif was_inside[-1] < last:
        onset = int(was_inside[-1]) + 1
    elif contact_t is not None:  # a touch with the CoM still over the feet: the fall starts there
        onset_t = contact_t
        return FallEvents(outcome, onset_t, contact_t, 0.0, contact, onset_t, first_touch, last)
    else:  # diverged while inside and untouched
        return FallEvents(outcome, None, None, None, None, end)
    onset_t = float(time[onset])
    duration = contact_t - onset_t if contact_t is not None else None
    return FallEvents(outcome, onset_t, contact_t, duration, contact, onset_t, first_touch, onset)


def direction_class(angle_deg: float) -> str:
    """forward (−45° ≤ angle < 45°), left (45° to 135°), backward, right (−135° to −45°)."""
    return DIRECTIONS[int(((angle_deg + 45.0) % 360.0) // 90.0)]


def fall_direction(com_xy: np.ndarray, centroid_xy: np.ndarray, heading: np.ndarray) -> float:
    """Angle (degrees) of the CoM from the support centroid in the body's frame: 0 forward,
    90 left, ±180 backward, −90 right. heading: the body's forward direction (unit, world x, y)."""
    d = np.asarray(com_xy, float) - np.asarray(centroid_xy, float)
    forward = np.asarray(heading, float)
    left = np.array([-forward[1], forward[0]])
    return float(np.degrees(np.arctan2(d @ left, d @ forward)))


def feet_slide(support_points: np.ndarray) -> tuple[float, float]:
    """How far the feet slid over frames (n, m, 3) of the support points, from the first frame:
    the largest horizontal displacement of any point (m), and the change of the largest
    horizontal distance between two points (m; positive: the feet moved apart)."""
    xy = np.asarray(support_points, float)[..., :2]
    moved = float(np.linalg.norm(xy - xy[0], axis=-1).max()) if len(xy) else 0.0

    def spread(p):
        return float(np.linalg.norm(p[:, None] - p[None], axis=-1).max())

    return moved, (spread(xy[-1]) - spread(xy[0])) if len(xy) else 0.0


PLANTED_HEIGHT = 0.005  # m above the point's start height: higher, the heel or toe has lifted
STEP_DISTANCE = 0.01  # m between lift-off and touch-down that count as a step


def slips_and_steps(support_points: np.ndarray, in_contact: np.ndarray) -> dict:
    """Sliding told from stepping, over frames (n, m, 3) of the heel and toe points and their
    contact flags (n, m). A point is planted when its foot touches the ground and the point is
    within PLANTED_HEIGHT of its start height (a heel rolling up is not planted). Returns:
    foot_slip, the largest horizontal distance (m) a point moved over one run of planted
    frames (sliding on the floor); foot_step, the largest horizontal distance between a point's
    last planted frame and its next (moved while lifted); foot_steps, how many such moves of a
    point were STEP_DISTANCE or more."""
    pts = np.asarray(support_points, float)
    slip, step, steps = 0.0, 0.0, 0
    if not len(pts):
        return {"foot_slip": slip, "foot_step": step, "foot_steps": steps}
    planted = np.asarray(in_contact, bool) & (pts[..., 2] - pts[0, :, 2] < PLANTED_HEIGHT)
    for xy, down in zip(np.moveaxis(pts[..., :2], 1, 0), planted.T):
        edges = np.flatnonzero(np.diff(np.r_[0, down.astype(np.int8), 0]))
        first, last = edges[::2], edges[1::2] - 1  # each planted run: frames first..last
        for a, b in zip(first, last):
            slip = max(slip, float(np.linalg.norm(xy[a:b + 1] - xy[a], axis=-1).max()))
        moves = np.linalg.norm(xy[first[1:]] - xy[last[:-1]], axis=-1)
        step = max(step, float(moves.max(initial=0.0)))
        steps += int((moves >= STEP_DISTANCE).sum())
    return {"foot_slip": slip, "foot_step": step, "foot_steps": steps}
