import numpy as np
import pytest
from scipy import stats

from hbc.analysis import claims
from hbc.analysis.claims import CONTRADICTED, INCONCLUSIVE, SUPPORTED


def test_verdict_needs_the_interval_and_the_test_to_agree():
    assert claims.verdict(0.1, 0.3, 0.0, +1, p=0.01) == SUPPORTED
    assert claims.verdict(0.1, 0.3, 0.0, -1, p=0.01) == CONTRADICTED
    assert claims.verdict(-0.1, 0.3, 0.0, +1, p=0.01) == INCONCLUSIVE
    assert claims.verdict(0.1, 0.3, 0.0, +1, p=0.2) == INCONCLUSIVE  # a narrow bootstrap at small n
    assert claims.verdict(float("nan"), 0.3, 0.0, +1, p=0.01) == INCONCLUSIVE


def test_paired_difference_finds_a_real_effect_and_sizes_the_study():
    rng = np.random.default_rng(1)
    b = rng.normal(10, 2, 40)
    a = b + rng.normal(1.0, 1.0, 40)  # +1 ± 1 within pairs
    r = claims.paired_difference(a, b)
    assert r["ci_low"] < r["effect"] < r["ci_high"] and r["ci_low"] > 0
    assert r["p_value"] < 0.001 and r["n"] == 40
    d = a - b
    assert r["n_for_80_power"] == int(np.ceil(((1.959964 + 0.841621) * d.std(ddof=1) / d.mean()) ** 2))
    assert 6 <= r["n_for_80_power"] <= 15  # about 8 pairs for an effect of one SD
    huge = claims.paired_difference([10.0, 10.1, 9.9], [0.0, 0.1, 0.0])
    assert huge["n_for_80_power"] == 6  # Wilcoxon cannot reach p < 0.05 with fewer pairs
    one = claims.paired_difference([1.0], [0.0])
    assert np.isnan(one["ci_low"]) and one["n_for_80_power"] is None  # no interval from one pair


def test_compare_pairs_by_shared_seeds_only():
    r, paired = claims.compare({1: 2.0, 2: 3.0, 3: 5.0}, {1: 1.0, 2: 1.0, 4: 9.0})
    assert paired and r["n"] == 2 and r["effect"] == pytest.approx(1.5)
    r, paired = claims.compare({1: 2.0, 2: 3.0}, {5: 1.0, 6: 1.5})
    assert not paired and r["effect"] == pytest.approx(1.25)


def test_standing_rate_row():
    row = claims.standing_rate(["stood"] * 18 + ["fell"] * 2, 5.0, "healthy")
    assert row["effect"] == pytest.approx(0.9) and row["verdict"] == SUPPORTED
    assert row["p_value"] == pytest.approx(stats.binomtest(18, 20, 0.5).pvalue)
    assert claims.standing_rate(["stood", "fell", "stood"], 5.0, "healthy")["verdict"] == INCONCLUSIVE
    assert claims.standing_rate(["fell"] * 20, 5.0, "healthy")["verdict"] == CONTRADICTED


def test_push_success_mcnemar():
    pairs = [(False, True)] * 8 + [(True, True)] * 4 + [(False, False)] * 8
    row = claims.push_success(pairs)
    assert row["p_value"] == pytest.approx(2 * 0.5 ** 8)
    assert row["effect"] == pytest.approx(0.4) and row["verdict"] == SUPPORTED
    assert claims.push_success([(True, True), (False, False)])["verdict"] == INCONCLUSIVE


def test_a_narrower_injured_region_is_a_supported_shrinkage():
    rng = np.random.default_rng(2)
    healthy = [rng.normal(0, 6.0, (400, 2)) for _ in range(20)]
    injured = [rng.normal(0, 3.0, (400, 2)) for _ in range(20)]
    row = claims.balance_region_ratio(healthy, injured, 0.5, 1.0, paired=True)
    assert row["effect"] == pytest.approx(0.25, rel=0.25)  # area scales with the variance
    assert row["ci_high"] < 1 and row["verdict"] == SUPPORTED
    same = claims.balance_region_ratio(healthy[:10], healthy[10:], 0.5, 1.0, paired=True)
    assert same["verdict"] == INCONCLUSIVE


def test_the_batched_region_areas_are_those_of_each_resample_binned_alone():
    from hbc.analysis import statistics

    rng = np.random.default_rng(4)
    trials = [rng.normal(rng.normal(0, 3, 2), rng.uniform(2, 6), (300, 2)) for _ in range(12)]
    row = claims.balance_region_ratio(trials[:6], trials[6:], 0.5, 1.0, paired=True)
    assert row["value_b"] == statistics.highest_density_region(np.concatenate(trials[:6]), 0.5, 1.0)["area"]
    assert row["value_a"] == statistics.highest_density_region(np.concatenate(trials[6:]), 0.5, 1.0)["area"]
    # the bootstrap's resamples, binned one by one as the figure bins a condition
    pick = np.random.default_rng([2026, 5])  # claims._rng(5)
    areas = []
    for _ in range(400):
        k = pick.integers(0, 6, 6)
        h = statistics.highest_density_region(np.concatenate([trials[j] for j in k]), 0.5, 1.0)["area"]
        i = statistics.highest_density_region(np.concatenate([trials[6 + j] for j in k]), 0.5, 1.0)["area"]
        areas.append(i / h)
    assert row["ci_low"] == pytest.approx(float(np.exp(np.quantile(np.log(areas), 0.025))), rel=1e-12)
    assert row["ci_high"] == pytest.approx(float(np.exp(np.quantile(np.log(areas), 0.975))), rel=1e-12)


def test_sway_that_shrinks_is_convergence():
    rng = np.random.default_rng(3)
    trials = [np.r_[rng.normal(0, 4.0, (250, 2)), rng.normal(0, 1.0, (250, 2))] for _ in range(12)]
    halves = [claims.sway_halves(t) for t in trials]
    row = claims.sway_convergence(np.array([h[0] for h in halves]), np.array([h[1] for h in halves]))
    assert row["effect"] == pytest.approx(0.25, rel=0.3) and row["verdict"] == SUPPORTED


def test_a_rank_correlation_over_a_few_items_has_its_exact_p():
    rho, p = claims.rank_correlation([0.1, 0.2, 0.7], [1.0, 2.0, 3.0])  # 3 muscles in the same order
    assert rho == 1.0 and p == pytest.approx(1 / 3)  # 2 of the 3! orderings reach |ρ| = 1
    rho, p = claims.rank_correlation([1, 2, 3, 4, 5, 6], [6, 5, 4, 3, 2, 1])
    assert rho == -1.0 and p == pytest.approx(2 / 720)
    x = np.arange(20.0)
    assert claims.rank_correlation(x, x)[1] < 1e-6  # many items: scipy's own p


def test_contact_sites_rank_correlation():
    clinical = {"hip_pelvis": 0.95, "torso_shoulder": 0.79, "elbow_forearm": 0.78, "hand_wrist": 0.71,
                "knee_shin": 0.44, "head": 0.35}
    like = {"hip_pelvis": 30, "torso_shoulder": 20, "elbow_forearm": 15, "hand_wrist": 10, "knee_shin": 5, "head": 1}
    row = claims.contact_sites(like, clinical, "quiet")
    assert row["effect"] == pytest.approx(1.0) and row["verdict"] == SUPPORTED and row["n"] == 81
    reverse = {k: 31 - v for k, v in like.items()}
    assert claims.contact_sites(reverse, clinical, "pushed")["verdict"] == CONTRADICTED
    assert claims.contact_sites({}, clinical, "quiet")["verdict"] == INCONCLUSIVE
