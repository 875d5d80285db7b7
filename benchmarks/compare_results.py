"""Compare two results folders' Parquet files column by column: a code change that should
leave the records as they were (a refactoring) leaves every column equal but the wall times,
and the metadata equal but each file's record id and its shard key (which holds the code
version).

snakemake --cores 2 --config study=config/tiny.yaml && cp -a results /tmp/before
(change the code) snakemake --cores 2 --config study=config/tiny.yaml
python benchmarks/compare_results.py /tmp/before results
"""

import argparse
import sys
from pathlib import Path

import polars as pl
import pyarrow.parquet as pq

EXPECTED_COLUMNS = {"wall_time"}  # measured, not simulated
EXPECTED_METADATA = {"hbc.record_id", "hbc.shard_key"}  # a fresh id per write; the code version


def same_values(a, b) -> bool:
    """Two columns hold the same values, NaN equal to NaN (a foot off the ground has no centre of
    pressure: pyarrow's equals counts NaN unequal to itself)."""
    return a.equals(b) or pl.from_arrow(a).equals(pl.from_arrow(b))


def differences(before: Path, after: Path) -> dict[str, tuple[list[str], list[str]]]:
    """Per file both folders hold: the columns and the metadata keys that differ."""
    out = {}
    for path in sorted(before.rglob("*.parquet")):
        rel = path.relative_to(before)
        if not (after / rel).exists():
            continue
        a, b = pq.read_table(path), pq.read_table(after / rel)
        columns = [c for c in a.column_names if c not in b.column_names or not same_values(a[c], b[c])]
        columns += [c for c in b.column_names if c not in a.column_names]
        ma, mb = a.schema.metadata or {}, b.schema.metadata or {}
        meta = sorted(k.decode() for k in set(ma) | set(mb) if ma.get(k) != mb.get(k))
        out[str(rel)] = (columns, meta)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    a = ap.parse_args()
    names = {p.relative_to(a.before) for p in a.before.rglob("*.parquet")}
    other = {p.relative_to(a.after) for p in a.after.rglob("*.parquet")}
    same = not (names ^ other)
    for rel in sorted(names ^ other):
        print(f"{rel}: only in {a.before if rel in names else a.after}")
    for rel, (columns, meta) in differences(a.before, a.after).items():
        unexpected = sorted(set(columns) - EXPECTED_COLUMNS) + sorted(set(meta) - EXPECTED_METADATA)
        same &= not unexpected
        print(f"{rel}: {'same' if not unexpected else 'differs in ' + ', '.join(unexpected)}"
              + (f" (as expected: {', '.join(sorted(set(columns + meta)))})" if columns or meta else ""))
    print("the records are the same" if same else "the records differ")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
