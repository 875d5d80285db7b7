"""Sliding told from stepping in a study's trials, from its frames (events.slips_and_steps).

python benchmarks/feet_motion.py --results results [--csv out.csv]

Trials written since the trial rows have `foot_slip`, `foot_step` and `foot_steps` carry them;
this recomputes them from the frames (heel and toe points and their contact flags, up to the
first touch of anything but the feet, as the trial row does), so older studies can be measured
too. Prints per condition and outcome: trials, the share that slid 1 cm or more while
planted, the median and largest slip and step, and the steps per trial.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hbc.core.errors import HbcError  # noqa: E402
from hbc.records import database  # noqa: E402
from hbc.trial.events import slips_and_steps  # noqa: E402

from rows import write_rows  # noqa: E402

SQL = """
SELECT t.trial_id, t.condition, t.outcome, f.support_points, f.points_in_contact
FROM frames f JOIN trials t USING (trial_id)
WHERE t.first_touch_time IS NULL OR f.time <= t.first_touch_time
ORDER BY t.trial_id, f.frame
"""


def per_trial(results: Path, partial: bool = False) -> list[dict]:
    con = database.connect_results(results, partial)
    rows = []
    for (tid,), g in con.sql(SQL).pl().group_by("trial_id", maintain_order=True):
        m = len(g["points_in_contact"][0])
        pts = np.array(g["support_points"].to_list(), float).reshape(len(g), m, 3)
        touching = np.array(g["points_in_contact"].to_list(), bool)
        rows.append({"trial_id": tid, "condition": g["condition"][0], "outcome": g["outcome"][0],
                     **slips_and_steps(pts, touching)})
    return rows


def summary(rows: list[dict]) -> list[dict]:
    out = []
    for key in sorted({(r["condition"], r["outcome"]) for r in rows}):
        g = [r for r in rows if (r["condition"], r["outcome"]) == key]
        slip = 1e3 * np.array([r["foot_slip"] for r in g])
        step = 1e3 * np.array([r["foot_step"] for r in g])
        out.append({"condition": key[0], "outcome": key[1], "trials": len(g),
                    "slid_1cm": int((slip >= 10).sum()), "slip_median_mm": float(np.median(slip)),
                    "slip_max_mm": float(slip.max()), "step_median_mm": float(np.median(step)),
                    "step_max_mm": float(step.max()),
                    "steps_per_trial": float(np.mean([r["foot_steps"] for r in g]))})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default="results")
    ap.add_argument("--csv", help="per-trial rows to this file")
    ap.add_argument("--partial", action="store_true",
                    help="a results folder that does not match its study plan: the shards that do")
    a = ap.parse_args()
    try:
        rows = per_trial(Path(a.results), a.partial)
    except HbcError as e:
        print(f"hbc: error: {e}", file=sys.stderr)
        return 2
    for s in summary(rows):
        print(f"{s['condition']:14s} {s['outcome']:6s} n={s['trials']:3d}  slid >= 1 cm: {s['slid_1cm']:3d}  "
              f"slip median {s['slip_median_mm']:6.1f} max {s['slip_max_mm']:6.1f} mm  "
              f"step median {s['step_median_mm']:6.1f} max {s['step_max_mm']:6.1f} mm  "
              f"steps/trial {s['steps_per_trial']:.1f}")
    if a.csv:
        write_rows(a.csv, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
