"""A learning curve's comparisons from its rows: each snapshot against the reference controllers
(no control, posture hold, HBC), against the snapshot before it, and the last snapshots pooled.

python benchmarks/learning_curve_stats.py docs/measurements/learning_curve_myofullbody_1M_ratio_80_4_rerun.csv \
    --reference docs/measurements/baselines_dynsyn_sac_20seeds.csv --pool-from 550000 --out stats.csv \
    --figure curve.png

The curve's rows are learning_curve.py's (agent, decisions, seed, outcome, standing_time); the
reference rows are any with agent, seed and standing_time, of which those whose agent is named by
--against are used. Every comparison pairs by evaluation seed: the mean difference, its bootstrap
interval and Wilcoxon's signed-rank p (hbc.analysis.claims.paired_difference). "Pooled" is, per seed, the
mean standing time over the agent's snapshots at --pool-from decisions or more, so one
comparison stands for the end of training rather than for one snapshot of it; with two agents,
their pooled times are compared with each other too. One row per comparison, to --out and, as
a line, to the terminal. --figure draws the snapshots' medians and quartiles beside the
reference controllers' medians, and each snapshot's difference from the first --against with its
interval (hbc.analysis.figures.learning_curve).
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from rows import read_rows, write_rows


def by_seed(rows: list[dict]) -> dict[int, float]:
    return {int(r["seed"]): float(r["standing_time"]) for r in rows}


def reference_times(reference: list[dict], against: list[str]) -> dict[str, dict[int, float]]:
    """name -> {seed: standing time} of each reference controller named in against."""
    return {name: by_seed([r for r in reference if r["agent"] == name]) for name in against}


def comparisons(curve: list[dict], reference: list[dict], against: list[str], pool_from: int | None) -> list[dict]:
    from hbc.analysis.claims import paired_difference

    refs = reference_times(reference, against)
    out, pooled_of = [], {}

    def add(agent, decisions, compared, a: dict, b: dict):
        seeds = sorted(set(a) & set(b))
        x, y = np.array([a[s] for s in seeds]), np.array([b[s] for s in seeds])
        d = paired_difference(x, y)
        out.append({"agent": agent, "decisions": decisions, "compared": compared, "n": d["n"],
                    "median": float(np.median(x)), "other_median": float(np.median(y)), "effect": d["effect"],
                    "ci_low": d["ci_low"], "ci_high": d["ci_high"], "longer": int((x > y).sum()),
                    "p_value": d["p_value"]})

    for agent in sorted({r["agent"] for r in curve}):
        rows = [r for r in curve if r["agent"] == agent]
        budgets = sorted({int(r["decisions"]) for r in rows})
        snapshot = {b: by_seed([r for r in rows if int(r["decisions"]) == b]) for b in budgets}
        for i, b in enumerate(budgets):
            for name, ref in refs.items():
                add(agent, b, name, snapshot[b], ref)
            if i:
                add(agent, b, f"snapshot {budgets[i - 1]}", snapshot[b], snapshot[budgets[i - 1]])
        late = [b for b in budgets if pool_from is not None and b >= pool_from]
        if late:
            seeds = set.intersection(*(set(snapshot[b]) for b in late))
            pooled = {s: float(np.mean([snapshot[b][s] for b in late])) for s in seeds}
            label = f"pooled {late[0]}-{late[-1]} ({len(late)} snapshots)"
            for name, ref in refs.items():
                add(agent, label, name, pooled, ref)
            for other, (other_label, other_pooled) in pooled_of.items():
                add(agent, label, f"{other} {other_label}", pooled, other_pooled)
            pooled_of[agent] = (label, pooled)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("curve", type=Path)
    ap.add_argument("--reference", type=Path, required=True, help="rows of the reference controllers")
    ap.add_argument("--against", nargs="+", default=["passive", "posture", "hbc"])
    ap.add_argument("--pool-from", type=int, help="pool every snapshot at this many decisions or more")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--figure", type=Path, help="the curve and its differences from the first --against (.png or .pdf)")
    a = ap.parse_args()
    for p in (a.curve, a.reference):
        if not p.is_file():
            ap.error(f"{p}: no such file")
    if a.figure is not None and (a.figure.suffix not in (".png", ".pdf") or not a.figure.parent.is_dir()):
        ap.error(f"--figure {a.figure}: expected a .png or .pdf path in an existing folder")
    curve, reference = read_rows(a.curve), read_rows(a.reference)
    for name in a.against:
        if not any(r["agent"] == name for r in reference):
            ap.error(f"--against {name}: no rows of that agent in {a.reference}")
    rows = comparisons(curve, reference, a.against, a.pool_from)
    for r in rows:
        print(f"{r['agent']} {r['decisions']} vs {r['compared']}: median {r['median']:.3f} s against "
              f"{r['other_median']:.3f} s, {r['effect']:+.3f} s [{r['ci_low']:+.3f}, {r['ci_high']:+.3f}], "
              f"{r['longer']} of {r['n']} longer, p = {r['p_value']:.2g}")
    if a.out:
        write_rows(a.out, rows)
    if a.figure:
        from hbc.analysis import figures

        medians = {name: float(np.median(list(t.values()))) for name, t in reference_times(reference, a.against).items()}
        figures.save(figures.learning_curve(curve, rows, medians, a.against[0]), a.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
