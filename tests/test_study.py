import numpy as np
import pytest

from hbc.analysis import statistics
from hbc.core.errors import ConfigError
from hbc.model.condition import Condition
from hbc.study.design import shard_count, shard_indices, shard_plan, trial_seed


def test_seed_depends_on_condition_and_index_not_on_shards():
    study = {"base_seed": 5, "trials_per_shard": 3, "conditions": {"healthy": {"trials": 7}, "injured": {"trials": 2}}}
    by_layout = {}
    for per in (1, 3, 4):
        plan = shard_plan({**study, "trials_per_shard": per})
        by_layout[per] = {(s["condition"], i): seed for s in plan for i, seed in zip(s["indices"], s["seeds"])}
    assert by_layout[1] == by_layout[3] == by_layout[4]
    assert len(by_layout[1]) == 9
    assert trial_seed(5, "healthy", 0) != trial_seed(5, "injured", 0) != trial_seed(6, "injured", 0)
    assert len(set(by_layout[1].values())) == 9


def test_shared_seed_key_pairs_conditions():
    plan = shard_plan({"base_seed": 1, "trials_per_shard": 2, "conditions": {
        "exo_off": {"trials": 2, "seed_key": "push"}, "exo_on": {"trials": 2, "seed_key": "push"}}})
    assert plan[0]["seeds"] == plan[1]["seeds"]


def test_adding_trials_keeps_full_shards():
    assert shard_count(8, 4) == 2 and shard_count(9, 4) == 3
    assert shard_indices(9, 4, 2) == [8]
    assert shard_indices(12, 4, 1) == shard_indices(8, 4, 1) == [4, 5, 6, 7]


def test_condition_spec():
    c = Condition.from_spec("injured", {"muscle_force_scale": {"rectus_femoris.left": 0.3}})
    assert c.name == "injured" and c.muscle_force_scale == {"rectus_femoris.left": 0.3}
    with pytest.raises(ConfigError, match="muscle_force_scale"):
        Condition.from_spec("x", {"muscle_force_scale": [1]})


def test_body_frame_of_a_model_facing_minus_y():
    # MyoFullBody faces -y: a point 1 m further along -y is 1 m anterior; +x is its left
    out = statistics.to_body_frame(np.array([[0.2, -1.0], [1.2, 0.0]]), np.array([0.2, 0.0]), [0, -1, 0])
    np.testing.assert_allclose(out, [[1.0, 0.0], [0.0, 1.0]], atol=1e-12)


def test_highest_density_region_of_a_gaussian():
    # the 50 % region of an isotropic 2-D Gaussian is a disc of area 2π ln2 σ²
    rng = np.random.default_rng(0)
    sigma = 10.0
    pts = rng.normal([3.0, -2.0], sigma, (400_000, 2))
    r = statistics.highest_density_region(pts, mass=0.5, bin_size=0.5)
    assert r["area"] == pytest.approx(2 * np.pi * np.log(2) * sigma**2, rel=0.05)
    np.testing.assert_allclose(r["centroid"], [3.0, -2.0], atol=0.3)
    assert r["share"] == pytest.approx(0.5, abs=0.01)
    radius = sigma * np.sqrt(2 * np.log(2))
    np.testing.assert_allclose(r["extent"], 2 * radius, rtol=0.05)


def test_highest_density_region_of_two_clusters_leaves_the_gap_out():
    rng = np.random.default_rng(1)
    pts = np.concatenate([rng.normal([0, 0], 1, (5000, 2)), rng.normal([50, 0], 1, (5000, 2))])
    r = statistics.highest_density_region(pts, mass=0.5, bin_size=0.5)
    assert r["area"] < 30  # two small discs, not the 50 mm between them
    assert r["extent"][0] > 45


def _pair(off, t_off, on, t_on):
    return {"outcome_without": off, "standing_without": t_off, "outcome_with": on, "standing_with": t_on}


def test_paired_push_test_counts_mcnemar_and_standing_gain():
    pairs = ([_pair("fell", 2.0, "stood", 5.0)] * 6 + [_pair("stood", 5.0, "stood", 5.0)] * 2
             + [_pair("fell", 2.0, "fell", 3.0), _pair("fell", 3.0, "fell", 3.0)])
    s = statistics.paired_outcomes(pairs)
    assert (s["pairs"], s["both_stood"], s["only_with"], s["only_without"], s["neither"]) == (10, 2, 6, 0, 2)
    assert s["mcnemar_p"] == pytest.approx(2 * 0.5 ** 6)  # exact two-sided: 6 of 6 discordant one way
    diff = np.array([3.0] * 6 + [0, 0, 1, 0])
    assert s["standing_gain_mean"] == pytest.approx(diff.mean())
    half = 2.262157 * diff.std(ddof=1) / np.sqrt(10)  # t(0.975, 9)
    assert (s["standing_gain_low"], s["standing_gain_high"]) == pytest.approx((diff.mean() - half, diff.mean() + half))


def test_paired_push_test_without_discordant_pairs_or_with_one_pair():
    s = statistics.paired_outcomes([_pair("stood", 5.0, "stood", 5.0)])
    assert s["mcnemar_p"] == 1.0 and s["standing_gain_mean"] == 0.0 and np.isnan(s["standing_gain_low"])
    s = statistics.paired_outcomes([_pair("diverged", 1.0, "fell", 2.0), _pair("fell", 1.0, "fell", 1.5)])
    assert (s["neither"], s["only_with"], s["only_without"]) == (2, 0, 0)


def test_standing_com_is_each_trials_com_in_its_own_body_frame():
    from pathlib import Path

    import duckdb
    import polars as pl

    sql = Path(__file__).resolve().parents[1] / "workflow/sql"
    con = duckdb.connect()
    square = [0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.1, 0.0, 0.2, 0.1, 0.0]  # heel/toe points, centroid (0.1, 0.05)
    con.register("trials", pl.DataFrame({"trial_id": ["m/a/1", "m/b/1", "m/a/2"], "condition": ["a", "b", "a"],
                                         "outcome": ["stood", "stood", "fell"]}).to_arrow())
    frames = pl.DataFrame({"trial_id": ["m/b/1"] * 3 + ["m/a/1"] * 3 + ["m/a/2"] * 2, "frame": [0, 1, 2, 0, 1, 2, 0, 1],
                           "time": [0.0, 0.5, 1.0] * 2 + [0.0, 0.5],
                           "com_x": [0.1, 0.11, 0.12, 1.1, 1.1, 1.13, 0.0, 0.0],
                           "com_y": [0.05, 0.05, 0.04, 0.05, 0.07, 0.05, 0.0, 0.0],
                           "support_points": [[x + (1.0 if k in (3, 4, 5) else 0.0) * (i % 3 == 0) for i, x in
                                               enumerate(square)] for k in range(8)]})
    con.register("frames", frames.to_arrow())
    trials, k, body = statistics.standing_com(con, sql / "standing_com.sql", sql / "start_points.sql", 0.5, ["a", "b"],
                                            [0, -1, 0])
    # one row per standing trial, by condition; the fallen trial is left out
    assert trials.rows() == [(0, "m/a/1", "a"), (1, "m/b/1", "b")]
    assert k.tolist() == [0, 0, 1, 1]
    # facing -y: anterior is -y, left is +x; trial a/1 stands 1 m further along x
    centroid = {0: (1.1, 0.05), 1: (0.1, 0.05)}
    xy = frames.filter(pl.col("time") >= 0.5, pl.col("trial_id") != "m/a/2").sort("trial_id", "frame")
    want = [statistics.to_body_frame(np.array([x, y]), centroid[j], [0, -1, 0]) * 1e3
            for j, x, y in zip(k, xy["com_x"], xy["com_y"])]
    np.testing.assert_allclose(body, np.array(want), atol=1e-9)
    regions, rows = statistics.balance_regions(trials, k, body, 0.5, 0.002)
    assert [(r["condition"], r["trials"], r["frames"]) for r in rows] == [("a", 1, 2), ("b", 1, 2)]
