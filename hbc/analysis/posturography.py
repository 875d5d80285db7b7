"""Posturography of each trial's standing stretch: the sway measures of static posturography
(Prieto et al. 1996, IEEE Trans Biomed Eng 43:956; the prediction ellipse of Schubert and
Kirchner 2014, Gait Posture 40:1) for the centre of pressure under both feet and for the CoM.

A trial's standing stretch runs from the study's settle time until its fall onset (to its end
where it stood). Both signals are taken in the body's axes: anterior-posterior (AP) along the
profile's forward direction, medio-lateral (ML) to the body's left, from their mean over the
stretch, in mm. Frames without a centre of pressure (both feet off the ground) are left out.
Per signal and trial:
- rms_ap, rms_ml: root mean square of the distance from the mean (mm);
- range_ap, range_ml: largest minus smallest (mm);
- mean_velocity: the path length over the stretch's duration (mm/s);
- ellipse_area: the 95 % prediction ellipse, π·χ²₂(0.95)·√det Σ (mm²), which holds 95 % of
  the samples of a bivariate normal sway;
- mean_frequency: the frequency of a circle of the mean distance from the centre travelled at
  the mean velocity, mean_velocity / (2π·mean distance) (Hz).
"""

from __future__ import annotations

import math

import numpy as np
import polars as pl
from scipy import stats

from hbc.analysis.claims import paired_difference
from hbc.analysis.statistics import to_body_frame
from hbc.records import database

SIGNALS = ("cop", "com")
MEASURES = ("rms_ap", "rms_ml", "range_ap", "range_ml", "mean_velocity", "ellipse_area", "mean_frequency")
UNITS = {"rms_ap": "mm", "rms_ml": "mm", "range_ap": "mm", "range_ml": "mm", "mean_velocity": "mm/s",
         "ellipse_area": "mm²", "mean_frequency": "Hz"}
COLUMNS = tuple(f"{s}_{m}" for s in SIGNALS for m in MEASURES)
MIN_FRAMES = 10  # fewer frames than this give no measure (NaN)
ELLIPSE_CHI2 = float(stats.chi2.ppf(0.95, 2))


def sway_measures(time: np.ndarray, xy_mm: np.ndarray) -> dict[str, float]:
    """The measures of one signal, (n, 2) in mm in AP, ML order, at times `time` (s)."""
    ok = np.isfinite(xy_mm).all(axis=1)
    time, xy = np.asarray(time, float)[ok], np.asarray(xy_mm, float)[ok]
    if len(xy) < MIN_FRAMES or time[-1] <= time[0]:
        return dict.fromkeys(MEASURES, math.nan)
    d = xy - xy.mean(axis=0)
    seconds = time[-1] - time[0]
    path = float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())
    velocity = path / seconds
    distance = float(np.linalg.norm(d, axis=1).mean())
    cov = np.cov(d, rowvar=False)
    return {"rms_ap": float(np.sqrt((d[:, 0] ** 2).mean())), "rms_ml": float(np.sqrt((d[:, 1] ** 2).mean())),
            "range_ap": float(np.ptp(xy[:, 0])), "range_ml": float(np.ptp(xy[:, 1])),
            "mean_velocity": velocity,
            "ellipse_area": float(math.pi * ELLIPSE_CHI2 * math.sqrt(max(np.linalg.det(cov), 0.0))),
            "mean_frequency": velocity / (2 * math.pi * distance) if distance > 0 else math.nan}


def in_body_axes(x: np.ndarray, y: np.ndarray, forward) -> np.ndarray:
    """World x, y (m) as AP, ML (mm) for a body facing `forward`."""
    return 1000.0 * to_body_frame(np.column_stack([x, y]), np.zeros(2), forward)


def trial_posturography(frames, trials: list[tuple[str, dict]], forward) -> list[dict]:
    """One row per trial of `trials` ((trial_id, its trials row), in order), from the standing
    stretches' frames: a polars DataFrame of k (the trial's index in `trials`), time, cop_x,
    cop_y, com_x, com_y, ordered by k and time (workflow/sql/posturography.sql)."""
    k = frames["k"].to_numpy()
    columns = {c: frames[c].to_numpy().astype(float) for c in ("time", "cop_x", "cop_y", "com_x", "com_y")}
    edges = np.searchsorted(k, np.arange(len(trials) + 1))
    out = []
    for i, (trial_id, row) in enumerate(trials):
        a, b = edges[i], edges[i + 1]
        t = columns["time"][a:b]
        record = {"trial_id": trial_id, "condition": row["condition"], "seed": row["seed"], "outcome": row["outcome"],
                  "frames": int(b - a), "seconds": float(t[-1] - t[0]) if b > a else 0.0}
        for signal in SIGNALS:
            xy = in_body_axes(columns[f"{signal}_x"][a:b], columns[f"{signal}_y"][a:b], forward)
            record.update({f"{signal}_{name}": value for name, value in sway_measures(t, xy).items()})
        out.append(record)
    return out


def _mean_interval(values: np.ndarray, salt: int) -> tuple[float, float]:
    if len(values) < 2:
        return math.nan, math.nan
    rng = np.random.default_rng(20_000 + salt)
    boot = values[rng.integers(0, len(values), (2000, len(values)))].mean(axis=1)
    return float(np.quantile(boot, 0.025)), float(np.quantile(boot, 0.975))


def condition_summaries(rows: list[dict]) -> list[dict]:
    """Per condition and measure: the trials with a value (n), their mean with its 95 %
    bootstrap interval, median and range."""
    out = []
    for condition in dict.fromkeys(r["condition"] for r in rows):
        here = [r for r in rows if r["condition"] == condition]
        for i, column in enumerate(COLUMNS):
            v = np.array([r[column] for r in here], float)
            v = v[np.isfinite(v)]
            lo, hi = _mean_interval(v, i)
            out.append({"condition": condition, "measure": column, "unit": UNITS[column.split("_", 1)[1]],
                        "n": len(v), "mean": float(v.mean()) if len(v) else math.nan, "ci_low": lo, "ci_high": hi,
                        "median": float(np.median(v)) if len(v) else math.nan,
                        "min": float(v.min()) if len(v) else math.nan, "max": float(v.max()) if len(v) else math.nan})
    return out


def paired_comparisons(rows: list[dict], pairs: list[tuple[str, str]]) -> list[dict]:
    """Per (a, b) pair of conditions that share seeds (injured, healthy; with, without the
    device) and measure: a − b over the seeds both measured, its bootstrap interval and
    Wilcoxon's signed-rank p (claims.paired_difference)."""
    out = []
    for a, b in pairs:
        by = {c: {r["seed"]: r for r in rows if r["condition"] == c} for c in (a, b)}
        seeds = sorted(set(by[a]) & set(by[b]))
        for i, column in enumerate(COLUMNS):
            x = np.array([by[a][s][column] for s in seeds], float)
            y = np.array([by[b][s][column] for s in seeds], float)
            ok = np.isfinite(x) & np.isfinite(y)
            d = paired_difference(x[ok], y[ok], salt=i)
            out.append({"a": a, "b": b, "measure": column, "unit": UNITS[column.split("_", 1)[1]],
                        "pairs": int(ok.sum()),
                        "mean_a": d["value_a"], "mean_b": d["value_b"], "difference": d["effect"],
                        "ci_low": d["ci_low"], "ci_high": d["ci_high"], "p_value": d["p_value"],
                        "test": "Wilcoxon signed-rank", "n_for_80_power": d["n_for_80_power"]})
    return out


def representative(rows: list[dict], condition: str) -> dict | None:
    """The condition's trial whose CoP mean velocity is nearest the condition's median, among
    those with a measure (the longest stretch on a tie)."""
    here = [r for r in rows if r["condition"] == condition and math.isfinite(r["cop_mean_velocity"])]
    if not here:
        return None
    median = float(np.median([r["cop_mean_velocity"] for r in here]))
    return min(here, key=lambda r: (abs(r["cop_mean_velocity"] - median), -r["seconds"], r["trial_id"]))


TABLE_SCHEMA = {"trial_id": pl.String, "condition": pl.String, "seed": pl.Int64, "outcome": pl.String,
                "frames": pl.Int64, "seconds": pl.Float64, **dict.fromkeys(COLUMNS, pl.Float64)}
# the columns of the paired table that may be empty (no pairs) and must keep their type
PAIRED_TYPES = {"mean_a": pl.Float64, "mean_b": pl.Float64, "difference": pl.Float64, "ci_low": pl.Float64,
                "ci_high": pl.Float64, "p_value": pl.Float64, "n_for_80_power": pl.Int64}


def _stretch_frames(con, sql_path, settle: float, trials: list[dict]):
    """The standing stretches' frames of `trials` (trial_id, fall_onset_time), k their index."""
    keys = pl.DataFrame({"k": list(range(len(trials))), "trial_id": [t["trial_id"] for t in trials],
                         "fall_onset_time": [t["fall_onset_time"] for t in trials]},
                        schema={"k": pl.Int64, "trial_id": pl.String, "fall_onset_time": pl.Float64})
    con.register("posturography_trials", keys.to_arrow())
    try:
        return database.run_sql_file(con, sql_path, {"settle": float(settle)})
    finally:
        con.unregister("posturography_trials")


def study_posturography(con, sql_path, settle: float, forward):
    """The `posturography` table: one row per trial of the study (`trials` view)."""
    trials = con.sql("SELECT trial_id, condition, seed, outcome, fall_onset_time FROM trials "
                     "ORDER BY condition, trial_id").pl().to_dicts()
    frames = _stretch_frames(con, sql_path, settle, trials)
    rows = trial_posturography(frames, [(t["trial_id"], t) for t in trials], forward)
    return pl.DataFrame(rows, schema=TABLE_SCHEMA)


def examples(con, sql_path, settle: float, forward, rows: list[dict]) -> list[dict]:
    """For the stabilogram figure: each condition's representative trial, its CoP and CoM in
    mm from their means (AP, ML) against time, and its measures. The frames of all of them
    come in one query (one pass over the frames files)."""
    picked = {condition: representative(rows, condition) for condition in dict.fromkeys(r["condition"] for r in rows)}
    chosen = [row for row in picked.values() if row is not None]
    onsets = dict(con.sql("SELECT trial_id, fall_onset_time FROM trials WHERE list_contains($ids, trial_id)",
                          params={"ids": [r["trial_id"] for r in chosen]}).fetchall()) if chosen else {}
    keys = [{"trial_id": r["trial_id"], "fall_onset_time": onsets[r["trial_id"]]} for r in chosen]
    frames = _stretch_frames(con, sql_path, settle, keys) if chosen else None
    out = []
    for condition, row in picked.items():
        if row is None:
            out.append({"condition": condition, "trial_id": "", "time": np.zeros(0), "cop": np.zeros((0, 2)),
                        "com": np.zeros((0, 2)), "measures": {}})
            continue
        f = frames.filter(pl.col("k") == chosen.index(row))
        ok = np.isfinite(f["cop_x"].to_numpy().astype(float))
        t = f["time"].to_numpy().astype(float)[ok]
        series = {s: in_body_axes(f[f"{s}_x"].to_numpy()[ok], f[f"{s}_y"].to_numpy()[ok], forward) for s in SIGNALS}
        out.append({"condition": condition, "trial_id": row["trial_id"], "time": t,
                    **{s: xy - xy.mean(axis=0) for s, xy in series.items()}, "measures": row})
    return out
