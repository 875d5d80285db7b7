"""Bytes a trial's frames file takes per simulated second: one seeded trial written as the
study writes it (run at two commits to see what a change to the frames costs).

python benchmarks/frame_bytes.py --seed 1 --duration 2 --set planner.particles=8 --set planner.top_k=2
"""

import argparse
import os
import sys
import tempfile


def main() -> int:
    from hbc.core.config import apply_overrides
    from hbc.study.runner import run_seeds
    from hbc.trial.setup import prepare

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    a = ap.parse_args()
    setup = prepare(a.model, None, apply_overrides({"planner": {"threads": 1}}, a.set), a.model_path)
    with tempfile.TemporaryDirectory() as folder:
        frames = os.path.join(folder, "trial.frames.parquet")
        row = run_seeds(setup, [a.seed], a.duration, frames_out=frames)[0]
        size = os.path.getsize(frames)
    seconds = row["sim_steps"] * setup.model.opt.timestep
    print(f"{a.model} seed {a.seed}: {size} bytes for {seconds:g} simulated s, {size / seconds / 1e6:.3f} MB per s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
