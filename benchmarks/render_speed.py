"""Rendering speed of `hbc render`: a recorded trial at 30 fps, 640x480, without and with the
muscles' tendons, side by side in one run.

    python benchmarks/render_speed.py TRIAL [--results results] [--model-path MJCF]

TRIAL is a trial id of the study (or an `hbc simulate` output). Target: a 5 s trial in
under a minute.
"""

import argparse
import os
import sys
import tempfile
import time

os.environ.setdefault("MUJOCO_GL", "egl")

from hbc.analysis.render import View, load_trial, render  # noqa: E402
from hbc.model.build import build  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trial")
    ap.add_argument("--results", default="results")
    ap.add_argument("--model-path")
    ap.add_argument("--fps", type=float, default=30.0)
    a = ap.parse_args()
    trial = load_trial(a.trial, a.results)
    print(f"{a.trial}: {trial.time[-1]:.2f} s recorded, {os.cpu_count()} cores, MUJOCO_GL={os.environ['MUJOCO_GL']}")
    timings = {}
    with tempfile.TemporaryDirectory() as tmp, open(os.devnull, "w") as quiet:
        for muscles in ("none", "all"):
            model, profile, _ = build(trial.row["model"], a.model_path)  # render settings change the model
            start = time.perf_counter()
            n = render(trial, model, profile, f"{tmp}/{muscles}.mp4", View(muscles=muscles), fps=a.fps,
                       log=quiet)
            timings[muscles] = time.perf_counter() - start
            print(f"muscles {muscles:4s}: {n} frames in {timings[muscles]:6.1f} s ({n / timings[muscles]:5.1f} frames/s)")
    print(f"ratio with tendons / without: {timings['all'] / timings['none']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
