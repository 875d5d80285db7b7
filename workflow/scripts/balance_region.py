"""Balance region: the densest CoM region of standing trials, per condition."""

import polars as pl

from hbc import analysis, database, figures
from hbc.records import file_metadata, write_frame_atomic

i, o, p = snakemake.input, snakemake.output, snakemake.params  # noqa: F821
forward = file_metadata(i.frames[0])["forward"]
con = database.connect(i.trials, i.frames)
rows = database.run_sql_file(con, i.sql, {"settle": p.settle, "conditions": list(p.conditions)})
regions, table = analysis.balance_regions(rows, forward, p.mass, p.bin)
write_frame_atomic(pl.DataFrame(table), o.table)
grid = [
    {
        "condition": c,
        "ap_mm": ap,
        "ml_mm": ml,
        "frames": int(r["counts"][a, b]),
        "density": float(r["density"][a, b]),
        "in_region": bool(r["mask"][a, b]),
    }
    for c, r in regions.items()
    for a, ap in enumerate(0.5 * (r["edges"][0][:-1] + r["edges"][0][1:]))
    for b, ml in enumerate(0.5 * (r["edges"][1][:-1] + r["edges"][1][1:]))
    if r["density"][a, b] > 1e-9
]
write_frame_atomic(pl.DataFrame(grid), o.data)
figures.save(figures.balance_regions(regions, p.reference, p.mass), o.png, o.pdf)
