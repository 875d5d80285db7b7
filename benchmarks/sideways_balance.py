"""How far a standing body's centre of mass strays sideways over its feet, and how evenly the
feet share its weight.

python benchmarks/sideways_balance.py FRAMES.parquet [...] --label "Q" --out sideways_balance.csv

For each trial's frames (`standing_rate.py --frames`), from the settle time
(hbc.trial.standing.SETTLE_TIME) to the end: the CoM's horizontal offset from the feet's
midpoint along the line from the right foot to the left (the body's lateral axis, whichever way
the model faces; each foot's position is the mean of its support points, positive toward the
left foot), its median and largest size, and the median share of the vertical ground force on
the more loaded foot (0.5 is even; frames where the feet carry nothing are left out). One row
per trial, appended to --out.
"""

import os
import sys

import numpy as np
from rows import add_rows, frames_parser, parse_frames, read_frames


def sideways(right_points, left_points, com_xy, right_fz, left_fz) -> dict:
    """right_points, left_points (n, k, 3): each foot's support points; com_xy (n, 2);
    right_fz, left_fz (n,): the vertical force under each foot."""
    right, left = right_points[:, :, :2].mean(axis=1), left_points[:, :, :2].mean(axis=1)
    across = left - right
    across /= np.linalg.norm(across, axis=1, keepdims=True)
    offset = np.einsum("ij,ij->i", com_xy - (right + left) / 2, across)
    total = right_fz + left_fz
    loaded = total > 0
    share = np.maximum(right_fz, left_fz)[loaded] / total[loaded]
    return {"lateral_offset_median_mm": 1000 * float(np.median(np.abs(offset))),
            "lateral_offset_max_mm": 1000 * float(np.abs(offset).max()),
            "lateral_offset_end_mm": 1000 * float(offset[-1]),
            "load_share_median": float(np.median(share)) if share.size else float("nan")}


def trial_row(path: str, label: str) -> dict:
    from hbc.trial.standing import SETTLE_TIME

    names, t, points = read_frames(path, ["com_x", "com_y", "right_fz", "left_fz"])
    time = np.asarray(t["time"])
    i0 = int(np.searchsorted(time, SETTLE_TIME))
    points = points[i0:]
    right = [k for k, n in enumerate(names) if n.endswith("_r")]
    left = [k for k, n in enumerate(names) if n.endswith("_l")]
    com = np.column_stack([t["com_x"], t["com_y"]])[i0:]
    return {"frames": os.path.basename(path), "label": label, "end_time": float(time[-1]),
            **sideways(points[:, right], points[:, left], com, np.asarray(t["right_fz"], float)[i0:],
                       np.asarray(t["left_fz"], float)[i0:])}


def main():
    a = parse_frames(frames_parser(__doc__, "results/sideways_balance.csv"))
    rows = [trial_row(f, a.label) for f in a.frames]
    add_rows(a.out, rows)
    for r in rows:
        print(f"{r['frames']}: CoM {r['lateral_offset_median_mm']:.1f} mm to the side (median, largest "
              f"{r['lateral_offset_max_mm']:.1f}), {100 * r['load_share_median']:.0f} % on the more loaded foot")
    return 0


if __name__ == "__main__":
    sys.exit(main())
