"""Paired comparison of two settings' seeded trials (rows written by standing_rate.py).

python benchmarks/paired_rates.py OLD.csv NEW.csv [--seeds 1-20]
python benchmarks/paired_rates.py RUN.csv RUN.csv --variants none tuned  (rows of exo_mechanisms.py)

Per setting: how many stood, with the 95 % Wilson interval. Paired by seed (the last row of
a seed counts): the seeds NEW lost and saved, the exact McNemar p on the discordant pairs,
and the standing time NEW − OLD with its t interval and the Wilcoxon signed-rank p. A
trial that diverged counts as fallen.
"""

import argparse
import csv
import sys

from scipy import stats

from hbc.analysis.statistics import paired_outcomes, wilson

from rows import seed_list


def read(path: str, seeds: set[int] | None, variant: str | None = None) -> dict[int, dict]:
    with open(path, newline="") as f:
        rows = {int(r["seed"]): r for r in csv.DictReader(f) if variant is None or r.get("variant") == variant}
    return {s: r for s, r in rows.items() if seeds is None or s in seeds}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=lambda t: set(seed_list(t)), help="e.g. 1-20 or 1,4,7 (default: every seed in both)")
    ap.add_argument("--variants", nargs=2, metavar=("OLD", "NEW"),
                    help="compare these values of the files' `variant` column")
    a = ap.parse_args()
    old_variant, new_variant = a.variants or (None, None)
    old, new = read(a.old, a.seeds, old_variant), read(a.new, a.seeds, new_variant)
    common = sorted(old.keys() & new.keys())
    if not common:
        sys.exit("paired_rates: the two files share no seed")
    stood = {name: {s for s in common if rows[s]["outcome"] in ("quiet", "stood")} for name, rows in (("old", old), ("new", new))}
    for name, seeds in stood.items():
        w = wilson(len(seeds), len(common))
        print(f"{name}: {len(seeds)} of {len(common)} stood [{w['ci_low']:.2f}, {w['ci_high']:.2f}], seeds {sorted(seeds)}")
    pairs = [{"outcome_without": old[s]["outcome"], "outcome_with": new[s]["outcome"],
              "standing_without": float(old[s]["standing_time"]), "standing_with": float(new[s]["standing_time"])}
             for s in common]
    r = paired_outcomes(pairs)
    lost, saved = sorted(stood["old"] - stood["new"]), sorted(stood["new"] - stood["old"])
    diff = [p["standing_with"] - p["standing_without"] for p in pairs]
    wp = stats.wilcoxon(diff).pvalue if any(diff) else 1.0
    print(f"new against old, {r['pairs']} pairs: lost {lost}, saved {saved}, exact McNemar p = {r['mcnemar_p']:.2g}; "
          f"standing time {r['standing_gain_mean']:+.2f} s [{r['standing_gain_low']:+.2f}, "
          f"{r['standing_gain_high']:+.2f}], Wilcoxon p = {wp:.2g}")


if __name__ == "__main__":
    main()
