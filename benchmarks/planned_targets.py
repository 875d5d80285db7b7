"""The planner's executed targets z against the joints' angles, over seeded standing trials.

python benchmarks/planned_targets.py --seeds 1,2 --duration 5 --set cost.pelvis_tilt=1000 --out rows.csv

At each plan, the target of every planned joint (the mean the planner executes) and the
joint's angle, both off the natural posture q_ref; a row per trial and planned joint with the
medians after the settle time (degrees): `target_off_ref_deg`, `angle_off_ref_deg` and
`angle_off_target_deg`, and the targets' median over the last second
(`target_off_ref_last_second_deg`). A posture the planner chooses shows in the first; one the
body sinks into under its targets (a joint the low-level controller cannot hold) in the
third; targets that wander further over the trial in the last.
"""

import argparse
import os
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor, as_completed

from rows import seed_list, variant_profile, write_rows


def one(model, model_path, seed, duration, overrides, contact):
    import numpy as np

    from hbc.core.config import apply_overrides
    from hbc.study import registry
    from hbc.trial.loop import run_trial
    from hbc.trial.setup import prepare
    from hbc.trial.standing import SETTLE_TIME

    with tempfile.TemporaryDirectory(prefix="hbc-targets-") as folder:
        profile_path = variant_profile(model, None, contact, folder)
        setup = prepare(model, None, apply_overrides({"planner": {"threads": 1}}, overrides), model_path,
                        profile_path)
        controller = registry.make("hbc", setup)
        profile = setup.profile
        planned = []
        plan = controller.plan

        def recorded_plan(data):
            plan(data)
            planned.append((data.time, controller.mean[:profile.nz].copy(), data.qpos[profile.planned_qpos].copy()))

        controller.plan = recorded_plan
        result = run_trial(setup, controller, seed, duration)
    time = np.array([t for t, _, _ in planned])
    target = np.array([z for _, z, _ in planned])
    angle = np.array([q for _, _, q in planned])
    ref = profile.q_ref[profile.planned_qpos]
    settled = time >= SETTLE_TIME
    last = time >= time[-1] - 1.0
    rows = []
    for k, joint in enumerate(profile.planned_joints):
        rows.append({"model": model, "seed": seed, "duration": duration, "joint": joint,
                     "target_off_ref_deg": float(np.degrees(np.median(target[settled, k] - ref[k]))),
                     "angle_off_ref_deg": float(np.degrees(np.median(angle[settled, k] - ref[k]))),
                     "angle_off_target_deg": float(np.degrees(np.median(angle[settled, k] - target[settled, k]))),
                     "target_off_ref_last_second_deg": float(np.degrees(np.median(target[last, k] - ref[k]))),
                     "plans": int(settled.sum()), "diverged": result.diverged,
                     "settings": " ".join(overrides), "contact": " ".join(contact)})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--contact", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--out", default="results/planned_targets.csv")
    a = ap.parse_args()
    from hbc.core.errors import HbcError

    with tempfile.TemporaryDirectory() as folder:  # bad contact settings say so before any trial runs
        try:
            variant_profile(a.model, None, tuple(a.contact), folder)
        except HbcError as e:
            ap.error(str(e))
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    seeds = seed_list(a.seeds)
    with ProcessPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(one, a.model, a.model_path, s, a.duration, a.set, tuple(a.contact)) for s in seeds]
        trials = []
        for fut in as_completed(futs):
            trials.append(fut.result())
            print(f"[{len(trials)}/{len(seeds)}] seed {trials[-1][0]['seed']}", flush=True)
    write_rows(a.out, [r for rows in sorted(trials, key=lambda t: t[0]["seed"]) for r in rows])
    return 0


if __name__ == "__main__":
    sys.exit(main())
