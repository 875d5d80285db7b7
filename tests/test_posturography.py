"""Posturography's sway measures on constructed signals with known answers, the body axes,
the per-trial rows, the summaries and the paired comparisons."""

import math

import numpy as np
import polars as pl
import pytest

from hbc.analysis import posturography as post


def test_a_sinusoid_gives_its_rms_range_velocity_and_frequency():
    t = np.arange(0, 20, 0.002)
    xy = np.column_stack([10 * np.sin(2 * np.pi * 0.5 * t), np.zeros_like(t)])
    m = post.sway_measures(t, xy)
    assert m["rms_ap"] == pytest.approx(10 / math.sqrt(2), rel=1e-3) and m["rms_ml"] == 0
    assert m["range_ap"] == pytest.approx(20, rel=1e-3)
    assert m["mean_velocity"] == pytest.approx(4 * 10 * 0.5, rel=1e-3)  # 4 amplitudes a period
    assert m["mean_frequency"] == pytest.approx(0.5, rel=1e-3)
    assert m["ellipse_area"] == pytest.approx(0, abs=1e-6)  # all sway on one axis


def test_a_circle_gives_its_frequency_and_a_gaussian_its_95_percent_ellipse():
    t = np.arange(0, 40, 0.002)
    circle = 5 * np.column_stack([np.cos(2 * np.pi * 0.25 * t), np.sin(2 * np.pi * 0.25 * t)])
    m = post.sway_measures(t, circle)
    assert m["mean_velocity"] == pytest.approx(2 * np.pi * 5 * 0.25, rel=1e-3)
    assert m["mean_frequency"] == pytest.approx(0.25, rel=1e-3)
    rng = np.random.default_rng(0)
    sway = rng.normal(0, [4.0, 2.0], (40_000, 2))
    area = post.sway_measures(np.arange(len(sway)) * 0.002, sway)["ellipse_area"]
    assert area == pytest.approx(math.pi * 5.991 * 4 * 2, rel=0.03)
    inside = ((sway / [4.0, 2.0]) ** 2).sum(axis=1) <= post.ELLIPSE_CHI2
    assert inside.mean() == pytest.approx(0.95, abs=0.005)


def test_frames_without_a_centre_of_pressure_are_left_out_and_a_short_stretch_gives_none():
    t = np.arange(0, 2, 0.002)
    xy = np.column_stack([np.sin(2 * np.pi * t), np.zeros_like(t)])
    gappy = xy.copy()
    gappy[100:200] = np.nan  # both feet off the ground
    m = post.sway_measures(t, gappy)
    assert np.isfinite(list(m.values())).all() and m["range_ap"] == pytest.approx(2, rel=1e-3)
    assert all(math.isnan(v) for v in post.sway_measures(t[:5], xy[:5]).values())


def test_world_positions_become_anterior_and_left_in_the_bodys_axes():
    # a body facing +y: +y is anterior, −x is its left
    ap_ml = post.in_body_axes(np.array([-0.01, 0.0]), np.array([0.0, 0.02]), forward=[0, 1, 0])
    assert ap_ml == pytest.approx(np.array([[0, 10], [20, 0]]))


def test_one_row_a_trial_from_its_standing_frames_and_paired_by_seed():
    t = np.arange(0, 3, 0.002)
    rows, trials = [], {}
    for k, (condition, seed, amp) in enumerate([("healthy", 1, 0.002), ("healthy", 2, 0.003),
                                                ("injured", 1, 0.004), ("injured", 2, 0.005), ("injured", 3, 0.001)]):
        trials[f"t{k}"] = {"condition": condition, "seed": seed, "outcome": "stood"}
        wave = amp * np.sin(2 * np.pi * t)
        rows.append(pl.DataFrame({"k": np.full(len(t), k), "time": t, "cop_x": wave, "cop_y": 0.5 * wave,
                                  "com_x": wave / 2, "com_y": 0 * wave}))
    trials["t5"] = {"condition": "injured", "seed": 4, "outcome": "fell"}  # no frame after the settle time
    table = post.trial_posturography(pl.concat(rows), list(trials.items()), forward=[1, 0, 0])
    assert [r["trial_id"] for r in table] == [f"t{k}" for k in range(6)]
    assert table[0]["cop_range_ap"] == pytest.approx(4.0, rel=1e-3) and table[0]["cop_range_ml"] == pytest.approx(2.0, rel=1e-3)
    assert table[0]["com_rms_ap"] == pytest.approx(1000 * 0.001 / math.sqrt(2), rel=1e-3)
    assert table[5]["frames"] == 0 and math.isnan(table[5]["cop_rms_ap"])
    summary = {(r["condition"], r["measure"]): r for r in post.condition_summaries(table)}
    assert summary[("injured", "cop_range_ap")]["n"] == 3 and summary[("healthy", "cop_range_ap")]["mean"] == pytest.approx(5.0, rel=1e-3)
    paired = {r["measure"]: r for r in post.paired_comparisons(table, [("injured", "healthy")])}
    assert paired["cop_range_ap"]["pairs"] == 2  # seeds 1 and 2; seed 3 has no healthy partner, seed 4 no stretch
    assert paired["cop_range_ap"]["difference"] == pytest.approx(4.0, rel=1e-3)
    assert post.representative(table, "healthy")["trial_id"] in ("t0", "t1")
