"""Per-trial means of every muscle's force and activation over the analysis periods.

A frame stores every muscle (416 on MyoFullBody, 700 on MS-Human-700) as one list, and
Parquet decodes a list whole: a figure of two muscles over the paper's 11 million frames
decoded 4.6 billion values (47 s). So each shard gets, once, a small table (rule
muscle_means) with one row per trial, period and muscle, and the muscle figures, the claims
and `hbc query` (view `muscle_means`) read that: about 1,700 rows a shard of two trials.

Periods (column `period`), all from `settle` seconds on:
- standing: to the trial's end (the quiet-standing statistics take the trials that stood);
- before_fall: to the fall onset if the trial has one (the push test's activation);
and, for a trial with a push only (its `condition_changes` name the push times):
- before_push: to its first push (or the fall onset, if sooner): quiet standing under the
  trial's own device and condition;
- after_push: from its first push to the fall onset, or to the end if it stood: the response.
"""

from __future__ import annotations

import json

import numpy as np
import pyarrow as pa

from hbc.records.database import run_sql_file
from hbc.records.tables import file_metadata, list_matrix, read_table, with_metadata

PERIODS = ("standing", "before_fall")
PUSH_PERIODS = ("before_push", "after_push")  # trials with a push only
GLUTEI = ("gluteus_maximus", "gluteus_medius", "gluteus_minimus")  # the profile groups of the exo findings

SCHEMA = pa.schema([
    ("trial_id", pa.string()), ("condition", pa.string()), ("period", pa.string()),
    ("muscle", pa.string()), ("muscle_index", pa.int32()), ("frames", pa.int64()),
    ("mean_force", pa.float64()),  # mean |force| (N); MuJoCo's muscle forces are negative
    ("mean_activation", pa.float64()),
    ("rms_activation", pa.float64()),  # sqrt(mean activation²), the EMG-like measure
])


def first_push(condition_changes: str | None) -> float | None:
    """The time of a trial's first push, from its condition_changes JSON (None without one)."""
    push = json.loads(condition_changes or "{}").get("push") or {}
    return min(push["times"]) if push.get("times") else None


def shard_means(trials_path, frames_path, settle: float) -> pa.Table:
    """The muscle_means rows of one shard (trials and frames written by the same job)."""
    frames_meta = file_metadata(frames_path)
    muscles = list(frames_meta["muscles"])
    trials = read_table(trials_path).select(["trial_id", "condition", "fall_onset_time",
                                             "condition_changes"]).to_pylist()
    frames = read_table(frames_path).select(["trial_id", "time", "muscle_force", "activation"])
    ids = frames["trial_id"].to_numpy(zero_copy_only=False)
    time = frames["time"].to_numpy()
    force = np.abs(list_matrix(frames["muscle_force"], len(muscles), f"{frames_path}: muscle lists"))
    activation = np.abs(list_matrix(frames["activation"], len(muscles), f"{frames_path}: muscle lists"))
    columns = {name: [] for name in SCHEMA.names}
    for trial in trials:
        onset = trial["fall_onset_time"]
        standing = (ids == trial["trial_id"]) & (time >= settle)
        before_fall = standing & (time < onset) if onset is not None else standing
        periods = list(zip(PERIODS, (standing, before_fall)))
        push = first_push(trial["condition_changes"])
        if push is not None:
            periods += zip(PUSH_PERIODS, (before_fall & (time < push), before_fall & (time >= push)))
        for period, mask in periods:
            n = int(mask.sum())
            if n:
                f, a = force[mask].mean(axis=0), activation[mask].mean(axis=0)
                rms = np.sqrt((activation[mask] ** 2).mean(axis=0))
            else:  # an empty period (a fall before the settle time)
                f = a = rms = np.full(len(muscles), np.nan)
            columns["trial_id"] += [trial["trial_id"]] * len(muscles)
            columns["condition"] += [trial["condition"]] * len(muscles)
            columns["period"] += [period] * len(muscles)
            columns["muscle"] += muscles
            columns["muscle_index"].append(np.arange(len(muscles), dtype=np.int32))
            columns["frames"] += [n] * len(muscles)
            columns["mean_force"].append(f)
            columns["mean_activation"].append(a)
            columns["rms_activation"].append(rms)
    for name in ("muscle_index", "mean_force", "mean_activation", "rms_activation"):
        columns[name] = np.concatenate(columns[name]) if columns[name] else np.array([], SCHEMA.field(name).type.to_pandas_dtype())
    table = pa.Table.from_pydict(columns, schema=SCHEMA)
    # the shard's key (hbc/records/manifest.py): the study plan tells a stale muscle table by it
    key = {"shard_key": frames_meta["shard_key"]} if "shard_key" in frames_meta else {}
    return with_metadata(table, {"settle_time": settle, "muscles": muscles, **key})


def query(con, sql, groups: dict[str, list[str]], period: str, conditions, stood_only: bool):
    """The muscle_means rows of the groups' muscles in one period (workflow/sql/muscle_means.sql)
    for the trials of `conditions`, those that stood only where stood_only."""
    return run_sql_file(con, sql, {"period": period, "muscles": sum(groups.values(), []),
                                   "conditions": list(conditions), "stood_only": stood_only})


def group_means(rows, groups: dict[str, list[str]], value: str) -> list[dict]:
    """Per trial and label: the mean of `value` over the label's muscles (rows: the
    muscle_means view's, one period). groups: label -> muscle names."""
    out = []
    for (cond, tid), g in rows.group_by("condition", "trial_id", maintain_order=True):
        by_muscle = dict(zip(g["muscle"].to_list(), g[value].to_list()))
        for label, names in groups.items():
            out.append({"condition": cond, "trial_id": tid, "name": label,
                        "mean": float(np.mean([by_muscle[m] for m in names]))})
    return out


def muscle_groups(muscles: list[str], groups: dict, wanted: dict[str, list[tuple[str, str]]]) -> dict[str, list[str]]:
    """label -> the muscle names of its (group, side) pairs (groups: the profile's `muscles`);
    a KeyError naming the muscles the records lack."""
    names = {label: [m for g, side in pairs for m in groups[g][side]] for label, pairs in wanted.items()}
    recorded = set(muscles)
    missing = list(dict.fromkeys(m for ms in names.values() for m in ms if m not in recorded))
    if missing:
        raise KeyError(f"muscles not in the recorded frames: {', '.join(missing)}")
    return names
