"""Quiet standing per arm of standing_rate.py rows (one CSV or several), paired by seed with a
reference arm. An arm is the rows' `contact`, `settings` and `held` together.

python benchmarks/quiet_standing.py contact_5s.csv [more.csv] [--reference ""] [--out summary.csv]

Per arm: trials, how many stood (quiet or not, with the 95 % Wilson interval) and how many
stood quietly; per quiet-standing column the median and range; against the reference arm,
paired over the seeds both ran, the median of the per-seed differences with its 95 %
bootstrap interval (10,000 resamples of the seeds, seeded) and the Wilcoxon signed-rank p;
and the simulated seconds per CPU second as a ratio of the reference's medians.
"""

import argparse
import csv
import math
import sys

import numpy as np
from scipy import stats

from hbc.analysis.statistics import wilson
from hbc.trial.standing import COLUMNS

MEASURES = ("foot_slip",) + COLUMNS


def arm_of(row: dict) -> str:
    """The rows' contact, settings, held joints (`standing_rate.py --hold`) and planned joints'
    spreads (`--spread`), as one name."""
    held, spread = row.get("held", ""), row.get("spread", "")
    return " ".join(x for x in (row.get("contact", ""), row.get("settings", ""), held and f"hold {held}",
                                spread and f"spread {spread}") if x) or "defaults"


def number(text: str) -> float:
    return float(text) if text not in ("", None) else math.nan


def paired(reference: dict, arm: dict, column: str, rng) -> dict:
    seeds = sorted(s for s in reference.keys() & arm.keys()
                   if math.isfinite(number(reference[s][column])) and math.isfinite(number(arm[s][column])))
    d = np.array([number(arm[s][column]) - number(reference[s][column]) for s in seeds])
    if len(d) < 2:
        return {"pairs": len(d), "median_diff": math.nan, "ci_low": math.nan, "ci_high": math.nan, "p": math.nan}
    boot = np.median(d[rng.integers(0, len(d), (10_000, len(d)))], axis=1)
    p = stats.wilcoxon(d).pvalue if np.any(d != 0) else 1.0
    return {"pairs": len(d), "median_diff": float(np.median(d)), "ci_low": float(np.quantile(boot, 0.025)),
            "ci_high": float(np.quantile(boot, 0.975)), "p": float(p)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("rows", nargs="+")
    ap.add_argument("--reference", default="defaults", help="the reference arm (default: the rows with no change)")
    ap.add_argument("--out", help="also write the summary rows here (CSV)")
    a = ap.parse_args()
    arms: dict[str, dict[int, dict]] = {}
    for path in a.rows:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                arms.setdefault(arm_of(row), {})[int(row["seed"])] = row  # a seed's last row counts
    if a.reference not in arms:
        print(f"no rows of the reference arm {a.reference!r} (arms: {', '.join(arms)})", file=sys.stderr)
        return 2
    reference, rng, out = arms[a.reference], np.random.default_rng(0), []
    speed_ref = np.median([number(r["sim_s_per_cpu_s"]) for r in reference.values()])
    for name, rows in arms.items():
        outcomes = [r["outcome"] for r in rows.values()]
        stood = sum(o in ("quiet", "stood") for o in outcomes)
        w = wilson(stood, len(outcomes))
        speed = np.median([number(r["sim_s_per_cpu_s"]) for r in rows.values()])
        print(f"{name}: {len(outcomes)} trials, stood {stood} ({100 * w['ci_low']:.0f}-{100 * w['ci_high']:.0f} %), "
              f"quiet {outcomes.count('quiet')}; speed {speed / speed_ref:.2f}x the reference's")
        for column in MEASURES:
            values = np.array([number(r[column]) for r in rows.values()])
            values = values[np.isfinite(values)]
            if not len(values):
                continue
            c = paired(reference, rows, column, rng) if name != a.reference else None
            versus = (f"; paired {c['median_diff']:+.4g} [{c['ci_low']:+.4g}, {c['ci_high']:+.4g}], p = {c['p']:.3g}"
                      f" (n = {c['pairs']})") if c else ""
            print(f"  {column}: median {np.median(values):.4g} ({values.min():.4g}-{values.max():.4g}){versus}")
            out.append({"arm": name, "trials": len(outcomes), "stood": stood, "quiet": outcomes.count("quiet"),
                        "stood_ci_low": w["ci_low"], "stood_ci_high": w["ci_high"], "speed_ratio": speed / speed_ref,
                        "measure": column, "median": float(np.median(values)), "min": float(values.min()),
                        "max": float(values.max()), **({f"paired_{k}": v for k, v in c.items()} if c else {})})
    if a.out:
        fields = list(dict.fromkeys(k for row in out for k in row))
        with open(a.out, "w", newline="") as f:
            writer = csv.DictWriter(f, fields)
            writer.writeheader()
            writer.writerows(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
