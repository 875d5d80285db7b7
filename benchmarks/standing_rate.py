"""Standing rate of seeded healthy trials at the default settings.

python benchmarks/standing_rate.py --model myofullbody --trials 20 --duration 5 --jobs 2
python benchmarks/standing_rate.py --model ms-human-700 --model-path ../shared/models/ms-human-700/mj_fullbody_simple.xml

Each trial runs in its own process with one rollout thread; a summary row per trial is
appended to --out (CSV) as it finishes, with the CPU it ran on (`machine`: trials compare side
by side only on one kind of CPU).
"""

import argparse
import os
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor

from rows import append_rows, read_rows, seed_list, variant_profile


def one(model, model_path, seed, duration, overrides, condition, profile_path=None, frames_dir=None, contact=(),
        hold=(), spread=()):
    import json
    import time

    from hbc.core.config import apply_overrides
    from hbc.model.condition import Condition
    from hbc.records.environment import machine
    from hbc.study.runner import run_seeds
    from hbc.trial.setup import prepare
    from hbc.trial.standing import COLUMNS

    with tempfile.TemporaryDirectory(prefix="hbc-contact-") as folder:  # read again when the controller is built
        profile_path = variant_profile(model, profile_path, contact, folder, hold, spread)
        setup = prepare(model, Condition.from_spec("condition", json.loads(condition)) if condition else None,
                        apply_overrides({"planner": {"threads": 1}}, overrides), model_path, profile_path)
        cpu = time.process_time()
        frames_out = None
        if frames_dir:
            tag = os.path.splitext(os.path.basename(profile_path))[0] if profile_path else "default"
            frames_out = os.path.join(frames_dir, f"{model}-{tag}-seed{seed}.parquet")
        row = run_seeds(setup, [seed], duration, frames_out=frames_out)[0]
        cpu = time.process_time() - cpu
    out = {k: row[k] for k in ("model", "condition", "seed", "duration", "outcome", "standing_time", "fall_onset_time",
                               "contact_body_part", "foot_slip", "foot_step", "foot_steps", "foot_slide",
                               "stance_spread_change", *COLUMNS, "wall_time", "plans", "sim_steps", "config_hash")}
    return {**out, "cpu_s": cpu, "sim_s_per_cpu_s": row["sim_steps"] * setup.model.opt.timestep / cpu,
            "settings": " ".join(overrides), "contact": " ".join(contact), "held": " ".join(hold),
            "spread": " ".join(spread), "profile": "" if contact or hold or spread else profile_path or "",
            "machine": machine()["cpu"]}


def done_seeds(rows: list[dict], model: str, duration: float, settings: str, contact: str, held: str,
               spread: str = "") -> set[int]:
    """The seeds of rows run at these settings (standing_rate.py's rows)."""
    return {int(r["seed"]) for r in rows
            if (r["model"], float(r["duration"]), r["settings"], r["contact"], r.get("held", ""), r.get("spread", ""))
            == (model, duration, settings, contact, held, spread)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--seeds", help="e.g. 1-20 or 1,4,7, instead of --first-seed/--trials")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--condition", help='a condition as the study config writes it, in JSON, e.g. '
                    '\'{"push": {"times": [1.0], "force": 90, "duration": 0.2}}\' (default: healthy)')
    ap.add_argument("--profile", help="a profile YAML of your own (e.g. other contact settings)")
    ap.add_argument("--contact", action="append", default=[], metavar="KEY=VALUE",
                    help="the profile's contact settings changed, e.g. cone=elliptic, impratio=100, feet_condim=4; "
                    "none: the contact as the model file loads")
    ap.add_argument("--hold", action="append", default=[], metavar="JOINT",
                    help="a planned joint the planner leaves out: the low-level controller holds it at the "
                    "natural posture (e.g. subtalar_angle_r)")
    ap.add_argument("--spread", action="append", default=[], metavar="JOINT=RAD",
                    help="a planned joint's sampling spread changed (e.g. subtalar_angle_r=0.01), or a joint the "
                    "profile does not plan added to its planned joints (e.g. hip_rotation_r=0.04)")
    ap.add_argument("--out", default="results/standing_rate.csv")
    ap.add_argument("--frames", metavar="DIR",
                    help="also write each trial's frames to DIR/<model>-<profile>-seed<N>.parquet")
    ap.add_argument("--resume", action="store_true",
                    help="leave out the seeds --out already has a row for at these settings (a long run in parts)")
    a = ap.parse_args()
    if a.resume and (a.condition or a.profile):
        ap.error("--resume takes neither --condition nor --profile: the rows do not record them whole")
    from hbc.core.errors import HbcError

    with tempfile.TemporaryDirectory() as folder:  # bad contact settings, held joints or spreads say so before any trial runs
        try:
            path = variant_profile(a.model, a.profile, tuple(a.contact), folder, tuple(a.hold), tuple(a.spread))
            if a.spread:  # a joint added to the planned joints must be one of the model's
                from hbc.model.build import build
                build(a.model, a.model_path, profile_path=path)
        except HbcError as e:
            ap.error(str(e))
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    if a.frames:
        os.makedirs(a.frames, exist_ok=True)
    seeds = seed_list(a.seeds) if a.seeds else list(range(a.first_seed, a.first_seed + a.trials))
    if a.resume and os.path.exists(a.out):
        done = done_seeds(read_rows(a.out), a.model, a.duration, " ".join(a.set), " ".join(a.contact), " ".join(a.hold),
                          " ".join(a.spread))
        print(f"{len(done & set(seeds))} of {len(seeds)} seeds already in {a.out}")
        seeds = [s for s in seeds if s not in done]
    if not seeds:
        return 0
    with ProcessPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(one, a.model, a.model_path, s, a.duration, a.set, a.condition, a.profile, a.frames,
                          tuple(a.contact), tuple(a.hold), tuple(a.spread)) for s in seeds]
        rows = append_rows(futs, a.out, lambda row: f"seed {row['seed']}: {row['outcome']} standing "
                           f"{row['standing_time']:.2f} s ({row['plans']} plans, {row['cpu_s']:.0f} CPU s)")
    stood = sum(r["outcome"] in ("quiet", "stood") for r in rows)
    print(f"{a.model}: {stood}/{len(rows)} stood {a.duration:g} s ({100 * stood / len(rows):.0f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
