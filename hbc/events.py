"""Trial outcome and fall events from recorded frames.

stood: no body part but the feet touched the ground and the CoM is inside the live
support polygon at the end. A fall starts when the CoM leaves the polygon (the start of
the outside stretch that leads to the contact) and ends at the contact event: the peak
body–ground force of a non-foot body within `impact_window` s of its first touch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class FallEvents:
    outcome: str  # stood | fell | diverged
    fall_onset_time: float | None
    contact_time: float | None
    fall_duration: float | None
    contact_frame: int | None
    standing_time: float  # time until the fall starts, or the whole trial


def fall_events(time: np.ndarray, com_inside: np.ndarray, nonfoot_force: np.ndarray,
                diverged: bool = False, impact_window: float = 0.5) -> FallEvents:
    time = np.asarray(time, float)
    inside = np.asarray(com_inside, bool)
    force = np.asarray(nonfoot_force, float)
    end = float(time[-1]) if len(time) else 0.0
    touched = np.flatnonzero(force > 0)
    contact = None
    if len(touched):
        first = touched[0]
        window = np.flatnonzero((time >= time[first]) & (time <= time[first] + impact_window))
        contact = int(window[np.argmax(force[window])])
    if diverged:
        outcome = "diverged"
    elif contact is None and len(inside) and inside[-1]:
        return FallEvents("stood", None, None, None, None, end)
    else:
        outcome = "fell"
    last = contact if contact is not None else len(time) - 1
    if last < 0:
        return FallEvents(outcome, None, None, None, None, end)
    was_inside = np.flatnonzero(inside[: last + 1])
    if len(was_inside) == 0:
        onset = 0
    elif was_inside[-1] < last:
        onset = int(was_inside[-1]) + 1
    else:
        onset = last if contact is not None else None
    if onset is None:  # diverged while inside and untouched
        return FallEvents(outcome, None, None, None, None, end)
    onset_t = float(time[onset])
    contact_t = float(time[contact]) if contact is not None else None
    duration = contact_t - onset_t if contact_t is not None else None
    return FallEvents(outcome, onset_t, contact_t, duration, contact, onset_t)
