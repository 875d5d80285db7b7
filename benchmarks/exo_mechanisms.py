"""Why the hip exoskeleton does not help: device variants side by side on the same seeds and push.

python benchmarks/exo_mechanisms.py --variant none --variant tuned='{"kp_e": 118.5, ...}' \
    --seeds 1-20 --force 102.5 --out exo_mechanisms.csv

Each variant is `none` (no device) or NAME=JSON, an exoskeleton spec (hbc/model/device.py: gains,
torque_limit, tilt_sigma, tilt_range). Every variant gets the same seeds and the same single
push (forward, where the body faces, at --time for --push-duration s). Per trial, besides the
outcome and standing time, from the recorded frames between the push and the fall onset (or
the trial's end): the device's mean and largest |torque| and the share of frames with a
side's torque at its limit. One row per trial is appended to --out as it finishes; each
trial runs in its own process with one rollout thread (docs/experiments/pushes-and-device.md, "Why the device does
not help").
"""

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rows import append_rows, seed_list  # noqa: E402

AT_LIMIT = 0.99  # |torque| at or above this share of the limit counts as saturated


def parse_variant(text: str) -> tuple[str, dict | None]:
    if text == "none":
        return "none", None
    name, sep, spec = text.partition("=")
    if not sep:
        raise SystemExit(f"bad --variant {text!r}: expected none or NAME=JSON")
    try:
        exo = json.loads(spec)
    except json.JSONDecodeError as e:
        raise SystemExit(f"bad --variant {name}: {e}") from None
    if not isinstance(exo, dict):
        raise SystemExit(f"bad --variant {name}: expected a JSON object")
    return name, exo


def one(model, model_path, name, exo, push, seed, duration, overrides):
    import numpy as np

    from hbc.core.config import apply_overrides
    from hbc.model.condition import Condition
    from hbc.study.runner import run_seed
    from hbc.trial.setup import prepare
    from hbc.trial.summary import summarise

    spec = {"push": push, **({"exo": exo} if exo is not None else {})}
    setup = prepare(model, Condition.from_spec(name, spec), apply_overrides({"planner": {"threads": 1}}, overrides),
                    model_path)
    cpu = time.process_time()
    result = run_seed(setup, seed, duration)
    row = summarise(result, setup, seed, duration)
    out = {"variant": name, "seed": seed, "outcome": row["outcome"], "standing_time": row["standing_time"],
           "fall_onset_time": row["fall_onset_time"], "fall_direction": row["fall_direction"],
           "cpu_s": time.process_time() - cpu, "config_hash": row["config_hash"],
           "exo": json.dumps(setup.condition.exo.to_dict() if setup.condition.exo else None, sort_keys=True)}
    f = result.frames
    tau = None
    if setup.condition.exo is not None and f.exo_torque:
        t = np.asarray(f.time)
        end = row["fall_onset_time"] if row["fall_onset_time"] is not None else t[-1]
        window = (t >= push["times"][0]) & (t <= end)
        tau = np.abs(np.asarray(f.exo_torque))[window]
    if tau is not None and tau.size:  # a fall before the push leaves no frames to measure
        limit = setup.condition.exo.torque_limit
        out.update(torque_mean=float(tau.mean()), torque_max=float(tau.max()),
                   at_limit_share=float((tau >= AT_LIMIT * limit).any(axis=1).mean()) if limit > 0 else None)
    else:
        out.update(torque_mean=None, torque_max=None, at_limit_share=None)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--variant", action="append", required=True, metavar="none|NAME=JSON")
    ap.add_argument("--seeds", default="1-20", help="e.g. 1-20 or 1,4,7")
    ap.add_argument("--force", type=float, default=102.5, help="N")
    ap.add_argument("--push-duration", type=float, default=0.2, help="s")
    ap.add_argument("--time", type=float, default=1.0, help="push start, s")
    ap.add_argument("--direction", default="forward")
    ap.add_argument("--duration", type=float, default=3.0, help="trial length, s")
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    variants = [parse_variant(v) for v in a.variant]
    push = {"times": [a.time], "force": a.force, "duration": a.push_duration, "direction": a.direction}
    seeds = seed_list(a.seeds)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    jobs = [(name, exo, s) for s in seeds for name, exo in variants]  # seed-major: pairs finish together
    with ProcessPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(one, a.model, a.model_path, name, exo, push, s, a.duration, a.set) for name, exo, s in jobs]
        append_rows(futs, a.out, lambda row: f"{row['variant']} seed {row['seed']}: {row['outcome']} "
                    f"{row['standing_time']:.2f} s ({row['cpu_s']:.0f} CPU s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
