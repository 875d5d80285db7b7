import json

import numpy as np
import polars as pl
import pyarrow as pa
import pytest

from hbc.analysis import claims, statistics
from hbc.records import database
from hbc.records.muscle_means import group_means, muscle_groups, shard_means
from hbc.records.tables import trial_table, with_metadata, write_parquet

MUSCLES = ["ta_l", "sol_l", "sol_r"]


def _shard(tmp_path, onset=0.3, push=None):
    """Two trials of 10 frames at 0.1 s: t1 falls at `onset`, t2 stands throughout; both
    pushed at the times `push` where given."""
    time = np.round(np.arange(10) * 0.1, 6)
    rows = {"trial_id": [], "time": [], "muscle_force": [], "activation": []}
    for tid, scale in (("m/h/1", 1.0), ("m/h/2", 2.0)):
        for k, t in enumerate(time):
            rows["trial_id"].append(tid)
            rows["time"].append(float(t))
            rows["muscle_force"].append([-scale * k, scale * 10.0, 0.0])
            rows["activation"].append([scale * 0.01 * k, 0.2 if k % 2 else 0.0, 0.0])
    frames = pa.table({"trial_id": rows["trial_id"], "time": rows["time"],
                       "muscle_force": pa.array(rows["muscle_force"], pa.list_(pa.float32())),
                       "activation": pa.array(rows["activation"], pa.list_(pa.float32()))})
    changes = json.dumps({"push": {"times": push, "force": 90.0}} if push else {})
    trials = trial_table([{"trial_id": "m/h/1", "condition": "h", "fall_onset_time": onset, "outcome": "fell",
                           "condition_changes": changes},
                          {"trial_id": "m/h/2", "condition": "h", "outcome": "stood", "condition_changes": changes}])
    write_parquet(tmp_path / "frames.parquet", with_metadata(frames, {"muscles": MUSCLES}))
    write_parquet(tmp_path / "trials.parquet", trials)
    return tmp_path / "trials.parquet", tmp_path / "frames.parquet", time


def test_shard_means_windows_and_values(tmp_path):
    trials, frames, time = _shard(tmp_path)
    m = pl.from_arrow(shard_means(trials, frames, settle=0.15))
    assert m.height == 2 * 2 * len(MUSCLES)
    ta = {(r["trial_id"], r["period"]): r for r in m.filter(pl.col("muscle") == "ta_l").iter_rows(named=True)}
    k = np.arange(10)
    standing, before = k[time >= 0.15], k[(time >= 0.15) & (time < 0.3)]  # frames 2..9, and 2
    assert ta["m/h/1", "standing"]["frames"] == 8 and ta["m/h/1", "before_fall"]["frames"] == len(before) == 1
    assert ta["m/h/1", "standing"]["mean_force"] == pytest.approx(standing.mean())  # |force|
    assert ta["m/h/1", "before_fall"]["mean_force"] == pytest.approx(before.mean())
    assert ta["m/h/2", "standing"]["mean_activation"] == pytest.approx(0.02 * standing.mean(), rel=1e-3)
    assert ta["m/h/2", "standing"]["rms_activation"] == pytest.approx(0.02 * np.sqrt((standing ** 2).mean()), rel=1e-3)
    # a trial that stands has the same before_fall window as standing
    assert ta["m/h/2", "before_fall"]["frames"] == ta["m/h/2", "standing"]["frames"]
    sol = m.filter((pl.col("muscle") == "sol_l") & (pl.col("period") == "standing") & (pl.col("trial_id") == "m/h/1"))
    assert sol["rms_activation"][0] == pytest.approx(np.sqrt(0.5) * 0.2, rel=1e-3)  # every other frame at 0.2


def test_a_pushed_trial_gets_the_windows_before_and_after_its_first_push(tmp_path):
    trials, frames, time = _shard(tmp_path, onset=0.75, push=[0.45, 0.65])
    m = pl.from_arrow(shard_means(trials, frames, settle=0.15))
    assert set(m["period"]) == {"standing", "before_fall", "before_push", "after_push"}
    ta = {(r["trial_id"], r["period"]): r for r in m.filter(pl.col("muscle") == "ta_l").iter_rows(named=True)}
    k = np.arange(10)
    assert ta["m/h/1", "before_push"]["frames"] == 3  # 0.2, 0.3, 0.4: from the settle time to the first push
    assert ta["m/h/1", "after_push"]["frames"] == 3  # 0.5, 0.6, 0.7: to the fall onset
    assert ta["m/h/1", "after_push"]["mean_force"] == pytest.approx(k[(time >= 0.45) & (time < 0.75)].mean())
    assert ta["m/h/2", "after_push"]["frames"] == 5  # it stood: to the end
    assert ta["m/h/2", "before_push"]["mean_activation"] == pytest.approx(0.02 * 3, rel=1e-3)
    # a quiet trial has no push windows at all
    quiet = pl.from_arrow(shard_means(*_shard(tmp_path / "q", push=None)[:2], settle=0.15))
    assert set(quiet["period"]) == {"standing", "before_fall"}


def test_a_fall_before_the_settle_time_leaves_an_empty_window(tmp_path):
    trials, frames, _ = _shard(tmp_path, onset=0.1)
    m = pl.from_arrow(shard_means(trials, frames, settle=0.15))
    empty = m.filter((pl.col("trial_id") == "m/h/1") & (pl.col("period") == "before_fall"))
    assert (empty["frames"] == 0).all() and empty["mean_force"].is_nan().all()


def test_the_view_and_its_query_leave_empty_windows_and_other_outcomes_out(tmp_path):
    trials, frames, _ = _shard(tmp_path, onset=0.1)
    write_parquet(tmp_path / "muscles.parquet", shard_means(trials, frames, settle=0.15))
    con = database.connect([trials], [frames], [tmp_path / "muscles.parquet"])
    sql = "workflow/sql/muscle_means.sql"
    params = {"muscles": ["ta_l"], "conditions": ["h"]}
    stood = database.run_sql_file(con, sql, {**params, "period": "standing", "stood_only": True})
    assert stood["trial_id"].to_list() == ["m/h/2"]
    before = database.run_sql_file(con, sql, {**params, "period": "before_fall", "stood_only": False})
    assert before["trial_id"].to_list() == ["m/h/2"]  # t1 fell before the settle time: no frames


def test_muscle_groups_and_group_means():
    groups = {"rf": {"left": ["a_l"], "right": ["a_r"]}, "sol": {"left": ["s_l"], "right": ["s_r"]}}
    named = muscle_groups(["x", "a_r", "s_l", "a_l", "s_r"], groups,
                          {"left": [("rf", "left")], "both": [("sol", "left"), ("sol", "right")]})
    assert named == {"left": ["a_l"], "both": ["s_l", "s_r"]}
    with pytest.raises(KeyError, match="a_l"):
        muscle_groups(["a_r"], groups, {"left": [("rf", "left")]})
    rows = pl.DataFrame({"condition": ["h"] * 3, "trial_id": ["t"] * 3, "muscle": ["a_l", "s_l", "s_r"],
                         "mean_force": [5.0, 2.0, 4.0]})
    out = {r["name"]: r["mean"] for r in group_means(rows, named, "mean_force")}
    assert out == {"left": 5.0, "both": 3.0}


def test_emg_summary_and_claims_rms_over_sides_and_trials():
    # per trial: ta rms 0.1; soleus rms 0.3 (left) and 0 (right), then 0.1 and 0.1
    rows = pl.DataFrame({"condition": ["h"] * 6, "trial_id": ["t1"] * 3 + ["t2"] * 3,
                         "muscle": ["ta", "sol_l", "sol_r"] * 2,
                         "rms_activation": [0.1, 0.3, 0.0, 0.1, 0.1, 0.1]})
    groups = {"ta": ["ta"], "sol": ["sol_l", "sol_r"]}
    out = {r["muscle"]: r for r in statistics.emg_summary(rows, groups)}
    assert out["ta"]["rms_activation_pct"] == pytest.approx(10.0)
    assert out["sol"]["rms_activation_pct"] == pytest.approx(12.5)  # mean of 15 and 10
    assert out["ta"]["share_pct"] == pytest.approx(100 * 10 / 22.5)
    assert out["ta"]["trials"] == 2
    per_trial = claims.per_trial_rms_pct(rows, groups)
    assert per_trial["t1"]["sol"] == pytest.approx(15.0) and per_trial["t2"]["sol"] == pytest.approx(10.0)
