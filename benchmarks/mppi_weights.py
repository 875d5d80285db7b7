"""How much the MPPI update averages: per plan, the softmax weight of the best sample and whether
the current mean (particle 0) was the best, over one seeded trial per setting.

python benchmarks/mppi_weights.py --seed 109 --duration 3 --set planner.temperature=0.1 --set planner.temperature=1

With a temperature far below the cost gaps between the top-k samples, the update moves μ onto
the best sample (weight near 1): a greedy jump of one sampling spread in every planned joint,
also in the directions the cost hardly sees, so μ walks there from plan to plan
(docs/experiments/long-standing.md, "Standing to 60 s: the planner's temperature").
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hbc.control import mppi  # noqa: E402
from hbc.core.config import apply_overrides  # noqa: E402
from hbc.study import registry  # noqa: E402
from hbc.trial.loop import run_trial  # noqa: E402
from hbc.trial.setup import prepare  # noqa: E402


def measure(model: str, seed: int, duration: float, setting: str | None, model_path: str | None = None) -> dict:
    plans = []
    update = mppi.MPPI.update

    def recording(self, z, costs):
        out = update(self, z, costs)
        if out is not None:
            finite = np.sort(costs[np.isfinite(costs)])
            # z[0] is the mean the plan started from (include_mean); out[0] the mean it moves to
            step = float(np.sqrt(np.mean(((out[0] - z[0]) / self.sigma0) ** 2)))
            plans.append((out[3].max(), costs[0] <= finite[0], finite[1] - finite[0], finite[2] - finite[0], step))
        return out

    mppi.MPPI.update = recording
    try:
        values = apply_overrides({}, ["planner.threads=1"] + ([setting] if setting else []))
        setup = prepare(model, values=values, model_path=model_path)
        run_trial(setup, registry.make("hbc", setup), seed, duration)
    finally:
        mppi.MPPI.update = update
    a = np.array(plans, dtype=float)
    return {"setting": setting or "defaults", "plans": len(a),
            "top_weight_median": float(np.median(a[:, 0])), "top_weight_over_0.9": float(np.mean(a[:, 0] > 0.9)),
            "mean_particle_best": float(np.mean(a[:, 1])), "gap_2nd_median": float(np.median(a[:, 2])),
            "gap_3rd_median": float(np.median(a[:, 3])), "mean_step_rms": float(np.sqrt(np.mean(a[:, 4] ** 2)))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path", help="MJCF file of the model (ms-human-700)")
    ap.add_argument("--seed", type=int, default=109)
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--set", action="append", default=[], help="one setting per run, e.g. planner.temperature=1")
    args = ap.parse_args()
    for setting in args.set or [None]:
        r = measure(args.model, args.seed, args.duration, setting, args.model_path)
        print(f"{r['setting']:28s} plans {r['plans']:4d}  best sample's weight: median {r['top_weight_median']:.4f}, "
              f"over 0.9 in {100 * r['top_weight_over_0.9']:.0f} %  mean particle best in "
              f"{100 * r['mean_particle_best']:.0f} %  cost gap to 2nd, 3rd (median) "
              f"{r['gap_2nd_median']:.2f}, {r['gap_3rd_median']:.2f}  μ's step per plan (RMS, in σ0) "
              f"{r['mean_step_rms']:.2f}")


if __name__ == "__main__":
    main()
