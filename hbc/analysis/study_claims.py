"""The study's claims table: one row per finding of the paper, tested on the study's records
(hbc/analysis/claims.py holds the tests; this gathers each one's data from the tables and views)."""

from __future__ import annotations

import numpy as np
import polars as pl

from hbc.analysis import claims, statistics
from hbc.model.profile import load_profile_file
from hbc.records import database, muscle_means
from hbc.records.muscle_means import muscle_groups
from hbc.records.tables import STOOD, file_metadata


def table(path, columns):
    """A figure's CSV; an empty one (no falls, no standing trial) as an empty table."""
    try:
        return pl.read_csv(path)
    except pl.exceptions.NoDataError:
        return pl.DataFrame(schema=columns)


def with_seed(df):
    """The seed a trial id ends with (model/condition/seed), as a column."""
    return df.with_columns(seed=pl.col("trial_id").str.split("/").list.last().cast(pl.Int64))


def by_seed(df, condition, value):
    return {int(r["seed"]): float(r[value]) for r in df.filter(pl.col("condition") == condition).iter_rows(named=True)}


def claims_table(i, p) -> pl.DataFrame:
    """i, p: the claims rule's input and params (attribute access: trials, frames, the SQL
    files, the figure tables; reference, injured, duration, settle, mass, bin, controllers,
    limit, exo, model)."""
    con = database.connect(i.trials, i.frames, i.muscles)
    events = con.sql("SELECT condition, seed, trial_id, outcome, standing_time FROM events").pl()
    profile = load_profile_file(p.model)
    forward = file_metadata(i.frames[0])["forward"]
    muscles = file_metadata(i.muscles[0])["muscles"]
    rows = []

    # 1. standing rate of the reference (healthy) condition
    ref = events.filter(pl.col("condition") == p.reference)
    rows.append(claims.standing_rate(ref["outcome"].to_list(), p.duration, p.reference))

    # 2. HBC against each baseline, paired by seed
    if getattr(i, "baselines", None):
        base = pl.concat([pl.read_parquet(f).select("condition", "seed", "standing_time") for f in i.baselines])
        hbc = by_seed(base, "hbc", "standing_time")
        for k, name in enumerate(c for c in p.controllers if c != "hbc"):
            rows.append(claims.longer_than_baseline(hbc, by_seed(base, name, "standing_time"), name, p.limit, 20 + k))

    # 3. EMG: soleus bound and shares, over the reference condition's standing trials
    groups = muscle_groups(muscles, profile["muscles"], {g: [(g, "left"), (g, "right")] for g in profile["emg_muscles"]})
    emg_rows = muscle_means.query(con, i.muscles_sql, groups, "standing", [p.reference], stood_only=True)
    per_trial = claims.per_trial_rms_pct(emg_rows, groups)
    reference = pl.read_csv(i.emg_reference)
    bound = reference.filter((pl.col("muscle") == "soleus") & (pl.col("quantity") == "activation_upper_bound"))["value"][0]
    shares_ref = {r["muscle"]: r["value"] for r in reference.filter(pl.col("quantity") == "share_of_summed_emg").iter_rows(named=True)}
    mean_rms = {m: float(np.mean([t[m] for t in per_trial.values()])) for m in groups} if per_trial else {}
    sim_shares = statistics.share_of_sum(mean_rms) if mean_rms else {}
    rows += claims.emg_consistency([t["soleus"] for t in per_trial.values() if "soleus" in t], sim_shares, shares_ref, bound)

    # 4-6. CoM of the standing trials: sway convergence, balance region, forward lean
    quiet = [p.reference, *p.injured]
    trials = claims.per_trial_com(*statistics.standing_com(con, i.com_sql, i.start_sql, p.settle, quiet, forward))
    ref_com = [c for cond, _, c in trials.values() if cond == p.reference and len(c) >= 4]
    halves = [claims.sway_halves(c) for c in ref_com]
    rows.append(claims.sway_convergence(np.array([h[0] for h in halves]), np.array([h[1] for h in halves])))
    # 7. right RF force, from the rectus femoris figure's per-trial table
    rf = with_seed(table(i.rectus_femoris, {"trial_id": pl.String, "condition": pl.String, "side": pl.String,
                                            "mean_force": pl.Float64}).filter(pl.col("side") == "right"))
    healthy_by = {seed: c for cond, seed, c in trials.values() if cond == p.reference}
    for injured in p.injured:
        names = (injured, p.reference)
        injured_by = {seed: c for cond, seed, c in trials.values() if cond == injured}
        # pairs: the same seed in both conditions; two groups when they share none
        seeds = sorted(set(healthy_by) & set(injured_by))
        h, j = ([healthy_by[s] for s in seeds], [injured_by[s] for s in seeds]) if seeds else \
            (list(healthy_by.values()), list(injured_by.values()))
        rows.append(claims.balance_region_ratio(h, j, p.mass, p.bin * 1e3, paired=bool(seeds), names=names))
        rows.append(claims.forward_lean({s: float(c[:, 0].mean()) for s, c in healthy_by.items()},
                                        {s: float(c[:, 0].mean()) for s, c in injured_by.items()}, names))
        rows.append(claims.right_rf_force(by_seed(rf, p.reference, "mean_force"), by_seed(rf, injured, "mean_force"),
                                          names))

    # 8. contact sites, unperturbed and pushed falls apart, against the clinical reference
    sites = table(i.contact_sites, {"perturbation": pl.String, "clinical_region": pl.String})
    clinical = {r["body_region"]: r["value"] for r in pl.read_csv(i.clinical)
                .filter(pl.col("quantity") == "probability_of_impact").iter_rows(named=True)}
    for cause in ("quiet", "pushed"):
        these = sites.filter(pl.col("perturbation") == cause)
        counts = dict(these.group_by("clinical_region").len().iter_rows())
        rows.append(claims.contact_sites(counts, clinical, cause))

    # 9-10. the exoskeleton's push test, paired by seed
    if p.exo:
        pairs = database.run_sql_file(con, i.pairs_sql, {"without": p.exo[0], "with_exo": p.exo[1]}).to_dicts()
        rows.append(claims.push_success([(r["outcome_without"] in STOOD, r["outcome_with"] in STOOD) for r in pairs]))
        glutei = with_seed(table(i.glutei, {"trial_id": pl.String, "condition": pl.String, "mean": pl.Float64}))
        glutei = glutei.group_by("condition", "seed").agg(pl.col("mean").mean())
        rows.append(claims.gluteal_activation(by_seed(glutei, p.exo[0], "mean"), by_seed(glutei, p.exo[1], "mean")))

    claims_table = pl.DataFrame(rows, schema={c: (pl.Int64 if c in ("claim_id", "n", "n_for_80_power") else pl.Boolean if c == "paired"
                                           else pl.String if c in ("claim", "metric", "compared", "effect_kind", "test",
                                                                   "verdict", "note") else pl.Float64)
                                       for c in claims.COLUMNS}, strict=False)
    return claims_table
