"""Two arms of learned_baselines.py runs compared over training seeds: each policy's median
standing time over its evaluation seeds, paired by agent and training seed.

python benchmarks/training_seed_stats.py docs/measurements/learned_baselines_4000_8_training_seeds_ratio_80_4.csv \
    docs/measurements/learned_baselines_4000_8_training_seeds.csv

For each agent: the per-policy medians of arm Y (the first file) and of arm X (the second), the
mean of Y − X over the training seeds both have, its t interval, how many policies of Y are
longer, and the exact sign-flip p (every sign pattern of the differences; scipy's
permutation_test). With --reference ROWS, each arm is also compared with a controller that
needs no training (passive by default): for each policy, the median over its evaluation seeds of
its standing time less the controller's on the same seed, tested over the policies as above. The training seed is the unit, so n is the number of policies,
not of trials; the share of the arm's variance that lies between training seeds (ICC(1)) is
printed too.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy import stats

from rows import read_rows


def policy_times(rows: list[dict], agent: str) -> dict[int, dict[int, float]]:
    """training seed -> {evaluation seed: standing time} of that agent's policy."""
    times = {}
    for r in rows:
        if r["agent"] == agent:
            times.setdefault(int(r["train_seed"]), {})[int(r["seed"])] = float(r["standing_time"])
    return dict(sorted(times.items()))


def policy_medians(rows: list[dict], agent: str) -> dict[int, float]:
    """training seed -> the median standing time of that policy over its evaluation seeds."""
    return {k: float(np.median(list(t.values()))) for k, t in policy_times(rows, agent).items()}


def reference_differences(rows: list[dict], agent: str, reference: dict[int, float]) -> dict[int, float]:
    """training seed -> the median over the policy's evaluation seeds of its standing time less
    the reference controller's on the same seed."""
    return {k: float(np.median([v - reference[s] for s, v in t.items() if s in reference]))
            for k, t in policy_times(rows, agent).items() if set(t) & set(reference)}


def between_seed_share(rows: list[dict], agent: str) -> float:
    """The share of the standing time's variance that lies between training seeds: the one-way
    random-effects intraclass correlation ICC(1), (MSB − MSW) / (MSB + (k − 1) MSW), with k
    evaluation seeds a policy."""
    groups = [np.array(list(t.values())) for t in policy_times(rows, agent).values()]
    k = len(groups[0])
    if len(groups) < 2 or k < 2 or any(len(g) != k for g in groups):
        return float("nan")
    grand = np.concatenate(groups).mean()
    msb = k * sum((g.mean() - grand) ** 2 for g in groups) / (len(groups) - 1)
    msw = sum(((g - g.mean()) ** 2).sum() for g in groups) / (len(groups) * (k - 1))
    return float((msb - msw) / (msb + (k - 1) * msw)) if msb + (k - 1) * msw > 0 else float("nan")


def paired_over_seeds(y: dict[int, float], x: dict[int, float]) -> dict:
    keys = sorted(set(y) & set(x))
    d = np.array([y[k] - x[k] for k in keys])
    n = len(d)
    out = {"n": n, "effect": float(d.mean()) if n else float("nan"), "ci_low": float("nan"),
           "ci_high": float("nan"), "longer": int((d > 0).sum()), "p_value": float("nan")}
    if n < 2:
        return out
    out["ci_low"], out["ci_high"] = (float(v) for v in stats.t.interval(0.95, n - 1, d.mean(), stats.sem(d))
                                     ) if d.std() > 0 else (float(d.mean()),) * 2
    out["p_value"] = float(stats.permutation_test((d,), np.mean, permutation_type="samples",
                                                  n_resamples=np.inf).pvalue) if np.any(d != 0) else 1.0
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("arm_y", type=Path)
    ap.add_argument("arm_x", type=Path)
    ap.add_argument("--reference", type=Path, help="rows of controllers without training (agent, seed, standing_time)")
    ap.add_argument("--against", default="passive")
    a = ap.parse_args()
    for p in (a.arm_y, a.arm_x, a.reference):
        if p is not None and not p.is_file():
            ap.error(f"{p}: no such file")
    y_rows, x_rows = read_rows(a.arm_y), read_rows(a.arm_x)
    ref = {}
    if a.reference is not None:
        ref = {int(r["seed"]): float(r["standing_time"]) for r in read_rows(a.reference) if r["agent"] == a.against}
        if not ref:
            ap.error(f"--against {a.against}: no rows of that agent in {a.reference}")
    for agent in sorted({r["agent"] for r in y_rows} & {r["agent"] for r in x_rows}):
        y, x = policy_medians(y_rows, agent), policy_medians(x_rows, agent)
        r = paired_over_seeds(y, x)
        print(f"{agent}: Y − X {r['effect']:+.3f} s [{r['ci_low']:+.3f}, {r['ci_high']:+.3f}], {r['longer']} of "
              f"{r['n']} policies longer, exact sign-flip p = {r['p_value']:.2g}; medians of the policies' medians "
              f"Y {np.median(list(y.values())):.3f} s, X {np.median(list(x.values())):.3f} s; between training seeds "
              f"Y {between_seed_share(y_rows, agent):.0%}, X {between_seed_share(x_rows, agent):.0%} of the variance")
        for name, rows in (("Y", y_rows), ("X", x_rows)):
            if ref:
                d = reference_differences(rows, agent, ref)
                r = paired_over_seeds(d, dict.fromkeys(d, 0.0))
                print(f"  {name} against {a.against}: {r['effect']:+.3f} s [{r['ci_low']:+.3f}, {r['ci_high']:+.3f}], "
                      f"{r['longer']} of {r['n']} policies longer, exact sign-flip p = {r['p_value']:.2g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
