"""Which tuning objective tells devices apart: each one's noise (the same gains evaluated
again on other seeds) against its signal (the difference between two devices).

python benchmarks/tuning_noise.py --gains '{"kp_e": 86.8, "kd_e": 16.2, "kp_t": 285, "w": 0.87}' \
    --repeats 4 --trials 5 --duration 3 --csv results/tuning_noise.csv

For the zero-torque reference and the given gains, `repeats` evaluations of `trials` seeded
trials each (disjoint seed sets, the same sets for both devices, as the tuning's common random
numbers), with the push of config/config.yaml's tuning. Every trial gives both objectives
(hbc/tuning/exo.py: −cumulative cost, standing time). Per objective: the SD of an
evaluation over repeats (noise), the mean paired difference between the devices (signal)
and their ratio; the one with the larger ratio separates devices in fewer evaluations.
"""

import argparse
import dataclasses
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from rows import write_rows

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> int:
    from hbc.core.config import read_yaml
    from hbc.model.device import Exoskeleton
    from hbc.model.push import Push
    from hbc.study.design import trial_seed
    from hbc.tuning.exo import OBJECTIVES, candidate_objective, trial_scores

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gains", required=True, help="JSON of the device's gains to compare with zero torque")
    ap.add_argument("--repeats", type=int, default=4)
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--study", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--csv", default="results/tuning_noise.csv")
    a = ap.parse_args()
    study = read_yaml(a.study, "study config")
    exo = study["exoskeleton"]
    device = Exoskeleton.from_spec("exoskeleton.device", exo.get("device", {}))
    push = Push.from_spec("exoskeleton.tuning.push", exo["tuning"]["push"])
    devices = {"reference": dataclasses.replace(device, **exo["tuning"]["reference"]),
               "gains": dataclasses.replace(device, **json.loads(a.gains))}
    seeds = [[trial_seed(study["base_seed"], "tuning_noise", r * a.trials + i) for i in range(a.trials)]
             for r in range(a.repeats)]
    jobs = [(name, r, s) for name in devices for r in range(a.repeats) for s in seeds[r]]
    scores = []
    with ProcessPoolExecutor(a.workers) as pool:
        for score in pool.map(trial_scores, *zip(*[(study["model"], study.get("model_path"), devices[n], push, s,
                                                    a.duration, study.get("settings")) for n, _, s in jobs])):
            scores.append(score)
            print(f"{len(scores)}/{len(jobs)} trials", file=sys.stderr, flush=True)
    rows = [{"device": n, "repeat": r, "seed": s, **sc} for (n, r, s), sc in zip(jobs, scores)]
    Path(a.csv).parent.mkdir(parents=True, exist_ok=True)
    write_rows(a.csv, rows)
    for objective in OBJECTIVES:
        per = {n: np.array([candidate_objective(np.array([x[objective] for x in rows if x["device"] == n
                                                           and x["repeat"] == r]), objective)
                            for r in range(a.repeats)]) for n in devices}
        diff = per["gains"] - per["reference"]
        noise = np.sqrt((per["gains"].var(ddof=1) + per["reference"].var(ddof=1)) / 2)
        print(f"{objective:14s} reference {per['reference'].mean():9.3f} ± {per['reference'].std(ddof=1):7.3f}   "
              f"gains {per['gains'].mean():9.3f} ± {per['gains'].std(ddof=1):7.3f}   paired difference "
              f"{diff.mean():+8.3f} ± {diff.std(ddof=1):7.3f}   signal/noise {abs(diff.mean()) / noise:6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
