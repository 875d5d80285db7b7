import numpy as np
import pytest
import scipy.stats

from hbc.analysis import push_curve
from hbc.core.errors import ConfigError

SPEC = {"levels": [{"force": 40, "duration": 0.2}, {"force": 80, "duration": 0.2}], "trials": 3,
        "time": 1.0, "directions": ["forward", "left"], "devices": ["none", "optimised"]}


def test_a_section_becomes_conditions_with_one_seed_key():
    conditions = push_curve.curve_conditions(SPEC)
    assert len(conditions) == 2 * 2 * 2
    c = conditions["curve_exo_left_1"]
    assert c == {"trials": 3, "seed_key": "push_curve", "exo": "optimised",
                 "push": {"times": [1.0], "force": 80.0, "duration": 0.2, "body": "pelvis", "direction": "left"}}
    assert {c["seed_key"] for c in conditions.values()} == {"push_curve"}  # the same seeds everywhere
    levels = {r["condition"]: r for r in push_curve.curve_levels(SPEC)}
    assert levels["curve_off_forward_0"]["impulse"] == pytest.approx(8.0)
    study = {"conditions": {"healthy": {"trials": 1}}, "exoskeleton": {"device": {}}, "push_curve": SPEC}
    assert len(push_curve.with_push_curve(study)["conditions"]) == 9
    with pytest.raises(ConfigError, match="no exoskeleton section"):
        push_curve.with_push_curve({"conditions": {}, "push_curve": SPEC})
    with pytest.raises(ConfigError, match="'curve_off_forward_0' is also in conditions"):
        push_curve.with_push_curve({"conditions": {"curve_off_forward_0": {"trials": 1}}, "exoskeleton": {"device": {}},
                                    "push_curve": SPEC})


def test_a_device_of_given_gains_goes_into_its_conditions():
    gains = {"kp_e": 118.5, "kd_e": 9.5, "kp_t": 197.8, "w": 0.31, "torque_limit": 60.0}
    spec = {**SPEC, "devices": ["none", "fixed"], "exo": gains}
    conditions = push_curve.with_push_curve({"conditions": {}, "push_curve": spec})["conditions"]
    assert conditions["curve_fixed_left_1"]["exo"] == gains and "exo" not in conditions["curve_off_left_1"]
    with pytest.raises(ConfigError, match="push_curve.exo"):
        push_curve.with_push_curve({"conditions": {}, "push_curve": {**SPEC, "devices": ["none", "fixed"]}})
    with pytest.raises(ConfigError, match="at most one device"):
        push_curve.with_push_curve({"conditions": {}, "exoskeleton": {"device": {}},
                                    "push_curve": {**spec, "devices": ["none", "fixed", "optimised"]}})
    # the fit treats it as the device against none
    rows = {r["device"]: r for r in push_curve.fit_curves(_trials({"none": 18.0, "fixed": 22.0}))}
    assert rows["fixed"]["ci_low"] < 22.0 < rows["fixed"]["ci_high"] and rows["shift"]["ci_low"] > 0


def _trials(thresholds, slope=0.6, per_level=150, levels=(10, 14, 18, 22, 26, 30), seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for device, x50 in thresholds.items():
        for k, imp in enumerate(levels):
            p = 1 / (1 + np.exp(slope * (imp - x50)))  # more impulse, fewer stand
            rows += [{"device": device, "direction": "forward", "level": k, "impulse": imp,
                      "stood": bool(s)} for s in rng.random(per_level) < p]
    return rows


def test_the_fit_finds_each_threshold_and_the_shift():
    rows = {r["device"]: r for r in push_curve.fit_curves(_trials({"none": 18.0, "optimised": 22.0}))}
    for device, x50 in (("none", 18.0), ("optimised", 22.0)):
        assert rows[device]["ci_low"] < x50 < rows[device]["ci_high"]
        assert rows[device]["ci_high"] - rows[device]["ci_low"] < 2.0
        assert rows[device]["slope"] < 0 and rows[device]["fit"] == "separate slopes"
    shift = rows["shift"]
    assert shift["ci_low"] < 4.0 < shift["ci_high"] and shift["ci_low"] > 0 and shift["p_value"] < 1e-6
    # a device that changes nothing: the shift's interval holds 0
    same = {r["device"]: r for r in push_curve.fit_curves(_trials({"none": 18.0, "optimised": 18.0}, seed=1))}
    assert same["shift"]["ci_low"] < 0 < same["shift"]["ci_high"]
    # a device that changes the slope, not the threshold: the terms' test finds it, the shift's own does not
    steeper = _trials({"none": 18.0}, slope=0.3, seed=2) + _trials({"optimised": 18.0}, slope=1.2, seed=3)
    tilted = {r["device"]: r for r in push_curve.fit_curves(steeper)}["shift"]
    assert tilted["device_terms_p_value"] < 1e-4 and tilted["p_value"] > 0.01 and tilted["test"] == "Wald (delta method)"
    z = tilted["threshold"] / ((tilted["ci_high"] - tilted["ci_low"]) / (2 * 1.959964))
    assert tilted["p_value"] == pytest.approx(2 * scipy.stats.norm.sf(abs(z)), rel=1e-3)
    # the fitted curve is a half at the threshold
    assert push_curve.curve(rows["none"], [rows["none"]["threshold"]])[0] == pytest.approx(0.5)


def test_a_device_whose_levels_jump_from_all_to_none_shares_the_other_slope():
    # the forward curve at MyoFullBody's defaults, 10 seeds: the device stood 10, 10, 2, 0 and 0
    # of 10 (quasi-separated at 23 N·s), no device 9, 7, 2, 0, 0
    stood = {"none": (9, 7, 2, 0, 0), "fixed": (10, 10, 2, 0, 0)}
    rows = [{"device": dev, "direction": "forward", "level": k, "impulse": imp, "stood": i < n}
            for dev, counts in stood.items() for k, (imp, n) in enumerate(zip((13, 18, 23, 28, 33), counts))
            for i in range(10)]
    out = {r["device"]: r for r in push_curve.fit_curves(rows)}
    assert out["none"]["slope"] == out["fixed"]["slope"] < 0 and out["fixed"]["fit"] == "common slope"
    assert 18 < out["none"]["threshold"] < out["fixed"]["threshold"] < 23
    assert out["shift"]["ci_low"] < 0 < out["shift"]["ci_high"] and 0 < out["shift"]["p_value"] < 1
    # with the device's own slope it has no finite fit
    with pytest.raises(np.linalg.LinAlgError):
        push_curve._logit(*_design([r for r in rows if r["device"] == "fixed"]))


def _design(rows):
    y = np.array([r["stood"] for r in rows], float)
    imp = np.array([r["impulse"] for r in rows], float)
    return y, np.column_stack([np.ones_like(imp), imp])


def test_levels_that_do_not_span_the_threshold_give_no_fit_and_say_so():
    rows = [{"device": "none", "direction": "forward", "level": k, "impulse": imp, "stood": True}
            for k, imp in enumerate((5, 10)) for _ in range(4)]
    out = push_curve.fit_curves(rows)
    assert len(out) == 1 and np.isnan(out[0]["threshold"]) and "do not span" in out[0]["note"]
    assert out[0]["fit"] == "none"
    rates = push_curve.level_rates(rows)
    assert [(r["level"], r["trials"], r["stood"]) for r in rates] == [(0, 4, 4), (1, 4, 4)]
    assert rates[0]["ci_low"] < 0.6 and rates[0]["ci_high"] == pytest.approx(1.0)


def test_the_workflow_runs_the_curve_on_the_same_seeds_at_every_level(tmp_path):
    import json
    import subprocess

    import polars as pl

    from workflow_util import SNAKEMAKE, copy_workflow

    wd = copy_workflow(tmp_path / "wf")
    r = subprocess.run([*SNAKEMAKE, "--cores", "2", "results/tables/push_curve.csv", "results/figures/push_curve.png",
                        "--config", "study=config/tiny_curve.yaml"], cwd=wd, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    trials = pl.read_parquet(wd / "results/trials/**/*.parquet", hive_partitioning=False)
    curve = trials.filter(pl.col("condition").str.starts_with("curve_"))
    assert curve.height == 2 * 2 * 2  # 2 levels × 2 directions × 2 trials, no device
    assert set(curve["duration"]) == {0.25}  # push_curve.duration, not the study's 0.3 s
    assert curve.group_by("condition").agg(pl.col("seed").sort()).get_column("seed").to_list().count(
        sorted(curve["seed"].unique().to_list())) == 4  # every condition has the same two seeds
    pushes = {r["condition"]: json.loads(r["condition_changes"])["push"] for r in curve.iter_rows(named=True)}
    assert pushes["curve_off_left_1"]["direction"] == "left" and pushes["curve_off_left_1"]["force"] == 3000.0
    rates = pl.read_csv(wd / "results/figures/push_curve_levels.csv")
    assert rates.height == 4 and set(rates["trials"]) == {2}
    # 3000 N for 50 ms fells everyone, 50 N for 20 ms no one: no curve between, and the table says so
    assert rates.filter(pl.col("level") == 1)["stood"].sum() == 0
    assert rates.filter(pl.col("level") == 0)["stood"].sum() == 4
    fits = pl.read_csv(wd / "results/tables/push_curve.csv")
    assert set(fits["direction"]) == {"forward", "left", "all"}
    assert (wd / "results/figures/push_curve.png").stat().st_size > 5000
    assert fits["threshold"].is_nan().all() and fits["note"].str.contains("do not span").all()
    assert (fits["fit"] == "none").all()
    # no device: the glutei table has its columns and no pair
    glutei = pl.read_csv(wd / "results/tables/push_curve_glutei.csv")
    assert glutei.height == 0 and glutei.columns == list(push_curve.GLUTEI_COLUMNS)
    muscles = pl.read_parquet(wd / "results/muscles/**/*.parquet", hive_partitioning=False)
    assert {"before_push", "after_push"} <= set(muscles.filter(pl.col("condition").str.starts_with("curve_"))["period"])


def test_the_figure_draws_a_level_where_every_trial_stood():
    # the Wilson bound of 10 of 10 is 0.9999999999999999, below the rate itself
    from hbc.analysis import figures
    rows = [{"device": dev, "direction": "forward", "level": k, "impulse": imp, "stood": s}
            for dev in ("none", "fixed") for k, (imp, s) in enumerate([(8.0, True), (23.0, False)]) for _ in range(10)]
    rates = push_curve.level_rates(rows)
    assert rates[0]["ci_high"] < rates[0]["rate"] == 1.0
    fig = figures.push_curves(rates, push_curve.fit_curves(rows))
    assert len(fig.axes) == 1


def test_the_figure_names_the_test_of_each_p():
    from hbc.analysis import figures
    rows = _trials({"none": 18.0, "optimised": 22.0})
    title = figures.push_curves(push_curve.level_rates(rows), push_curve.fit_curves(rows)).axes[0].get_title()
    assert "threshold shift" in title and "Wald p = " in title and "likelihood-ratio p = " in title


def test_glutei_pairs_by_seed_with_one_quiet_pair_per_seed():
    rng = np.random.default_rng(3)
    rows = []
    for seed in range(12):
        quiet = rng.normal(0.07, 0.01)
        for k, imp in enumerate((8.0, 18.0)):
            response = rng.normal(0.10, 0.01)
            for device, lower in (("none", 0.0), ("fixed", 0.02)):
                rows.append({"device": device, "direction": "forward", "level": k, "impulse": imp, "seed": seed,
                             "period": "before_push", "glutei": quiet})  # the same trial until the push
                rows.append({"device": device, "direction": "forward", "level": k, "impulse": imp, "seed": seed,
                             "period": "after_push", "glutei": response - lower})
    rows.append({**rows[-1], "seed": 99, "glutei": float("nan")})  # a fall before the push: no pair
    out = {(r["period"], r["level"]): r for r in push_curve.glutei_pairs(rows)}
    assert set(out) == {("before_push", "all"), ("after_push", "all"), ("after_push", "0"), ("after_push", "1")}
    assert all(set(r) == set(push_curve.GLUTEI_COLUMNS) for r in out.values())
    quiet = out["before_push", "all"]
    assert quiet["pairs"] == 12 and quiet["difference"] == 0.0 and quiet["p_value"] == 1.0
    assert out["after_push", "1"]["impulse"] == 18.0 and out["after_push", "1"]["pairs"] == 12
    resp = out["after_push", "all"]
    assert resp["pairs"] == 12 and resp["difference"] == pytest.approx(-0.02)
    assert resp["ci_high"] < 0 and resp["p_value"] < 0.01
    assert push_curve.glutei_pairs([{**r, "device": "none"} for r in rows]) == []  # no device, no pairs
