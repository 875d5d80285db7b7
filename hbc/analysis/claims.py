"""The paper's findings as tested claims: each an effect with its 95 % interval, a test, its n,
the n that would give 80 % power at the measured effect, and a verdict.

Intervals are percentile bootstraps over trials (over pairs where the design pairs trials by
seed), with a fixed seed so that the same records give the same table. A verdict is
`supported` when the interval lies on the side the paper claims, `contradicted` when it lies
on the other side, and `inconclusive at this n` otherwise.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from hbc.analysis import statistics
from hbc.analysis.statistics import wilson
from hbc.records.muscle_means import group_means
from hbc.records.tables import STOOD

B = 2000  # bootstrap resamples
Z_ALPHA, Z_POWER = stats.norm.ppf(0.975), stats.norm.ppf(0.80)
SUPPORTED, CONTRADICTED, INCONCLUSIVE = "supported", "contradicted", "inconclusive at this n"
COLUMNS = ("claim_id", "claim", "metric", "compared", "value_a", "value_b", "effect", "effect_kind", "ci_low",
           "ci_high", "test", "p_value", "n", "paired", "n_for_80_power", "verdict", "note")


def verdict(low: float, high: float, null: float, direction: int, p: float, alpha: float = 0.05) -> str:
    """direction +1: the paper claims effect > null; −1: effect < null. A side is taken only
    when the interval excludes the null and the test agrees (p < alpha): at small n a
    percentile bootstrap alone is too narrow."""
    if not (np.isfinite(low) and np.isfinite(high) and np.isfinite(p)) or p >= alpha:
        return INCONCLUSIVE
    if direction * (low - null) > 0 and direction * (high - null) > 0:
        return SUPPORTED
    if direction * (low - null) < 0 and direction * (high - null) < 0:
        return CONTRADICTED
    return INCONCLUSIVE


def _rng(salt: int) -> np.random.Generator:
    return np.random.default_rng([2026, salt])


# the fewest pairs for which Wilcoxon's exact two-sided signed-rank p can fall below 0.05,
# and the fewest trials per group for Mann-Whitney's
LEAST = {1: 6, 2: 4}


def _n_for_power(effect: float, sd: float, groups: int = 1) -> int | None:
    """Pairs (groups=1) or trials per group (groups=2) for 80 % power of a two-sided 5 % test
    of a mean effect of this size with this spread (normal approximation, and never fewer
    than the rank test needs to reach p < 0.05 at all)."""
    if not (np.isfinite(effect) and np.isfinite(sd)) or effect == 0:
        return None
    return max(LEAST[groups], int(math.ceil(groups * ((Z_ALPHA + Z_POWER) * sd / abs(effect)) ** 2)))


def _row(claim_id, claim, metric, compared, **values) -> dict:
    row = dict.fromkeys(COLUMNS)
    row.update(claim_id=claim_id, claim=claim, metric=metric, compared=compared, **values)
    return row


def paired_difference(a: np.ndarray, b: np.ndarray, salt: int = 0) -> dict:
    """Mean of a − b over pairs, its bootstrap interval, Wilcoxon's signed-rank p."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = a - b
    n = len(d)
    out = {"value_a": float(a.mean()) if n else None, "value_b": float(b.mean()) if n else None,
           "effect": float(d.mean()) if n else float("nan"), "ci_low": float("nan"), "ci_high": float("nan"),
           "p_value": float("nan"), "n": n, "n_for_80_power": None}
    if n < 2:  # no interval from one pair
        return out
    boot = d[_rng(salt).integers(0, n, (B, n))].mean(axis=1)
    out.update(ci_low=float(np.quantile(boot, 0.025)), ci_high=float(np.quantile(boot, 0.975)),
               p_value=float(stats.wilcoxon(d).pvalue) if np.any(d != 0) else 1.0,
               n_for_80_power=_n_for_power(d.mean(), d.std(ddof=1)))
    return out


def group_difference(a: np.ndarray, b: np.ndarray, salt: int = 0) -> dict:
    """Mean of a − mean of b for two independent groups, bootstrap interval, Mann-Whitney p."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    both = len(a) and len(b)
    out = {"value_a": float(a.mean()) if len(a) else None, "value_b": float(b.mean()) if len(b) else None,
           "effect": float(a.mean() - b.mean()) if both else float("nan"), "ci_low": float("nan"),
           "ci_high": float("nan"), "p_value": float("nan"), "n": len(a) + len(b), "n_for_80_power": None}
    if len(a) < 2 or len(b) < 2:
        return out
    rng = _rng(salt)
    boot = a[rng.integers(0, len(a), (B, len(a)))].mean(axis=1) - b[rng.integers(0, len(b), (B, len(b)))].mean(axis=1)
    out.update(ci_low=float(np.quantile(boot, 0.025)), ci_high=float(np.quantile(boot, 0.975)),
               p_value=float(stats.mannwhitneyu(a, b).pvalue) if np.ptp(np.r_[a, b]) > 0 else 1.0,
               n_for_80_power=_n_for_power(a.mean() - b.mean(), np.sqrt((a.var(ddof=1) + b.var(ddof=1)) / 2),
                                           groups=2))
    return out


def compare(a: dict, b: dict, salt: int = 0) -> tuple[dict, bool]:
    """a, b: seed -> value. Paired over the seeds both have, when they share any (the design
    pairs them); two independent groups otherwise."""
    common = sorted(set(a) & set(b))
    if common:
        return paired_difference([a[s] for s in common], [b[s] for s in common], salt), True
    return group_difference(list(a.values()), list(b.values()), salt), False


def standing_rate(outcomes: list[str], duration: float, condition: str) -> dict:
    """Claim 1: most healthy trials stand for the study's duration (quiet or not; the note
    says how many stood quietly, docs/data.md)."""
    n, stood = len(outcomes), sum(o in STOOD for o in outcomes)
    quiet = sum(o == "quiet" for o in outcomes)
    w = wilson(stood, n)
    p = stats.binomtest(stood, n, 0.5).pvalue if n else float("nan")
    rate = w["rate"]
    need = None
    if n and rate != 0.5 and 0 < rate < 1:
        need = int(math.ceil(((Z_ALPHA * 0.5 + Z_POWER * math.sqrt(rate * (1 - rate))) / (rate - 0.5)) ** 2))
    return _row(1, f"HBC keeps healthy standing for {duration:g} s in most trials", "standing rate", condition,
                value_a=rate, effect=rate, effect_kind="rate", ci_low=w["ci_low"], ci_high=w["ci_high"],
                test="exact binomial vs 0.5", p_value=p, n=n, paired=False, n_for_80_power=need,
                verdict=verdict(w["ci_low"], w["ci_high"], 0.5, +1, p),
                note=f"95 % Wilson interval; {quiet} of {n} stood quietly")


def longer_than_baseline(hbc: dict, baseline: dict, name: str, limit: float, salt: int) -> dict:
    """Claim 2: HBC stands longer than a baseline (standing time, s, paired by seed)."""
    r, paired = compare(hbc, baseline, salt)
    return _row(2, f"HBC stands longer than {name}", f"standing time (s, limit {limit:g} s)", f"hbc − {name}",
                effect_kind="difference", test="Wilcoxon signed-rank" if paired else "Mann-Whitney U",
                paired=paired, verdict=verdict(r["ci_low"], r["ci_high"], 0.0, +1, r["p_value"]), **r)


def emg_consistency(soleus_rms_pct: np.ndarray, shares: dict[str, float], reference_shares: dict[str, float],
                    bound: float) -> list[dict]:
    """Claim 3: simulated quiet-standing activation is consistent with human EMG: the soleus
    below its published quiet-standing bound, and the muscles' shares ranked as in EMG."""
    x = np.asarray(soleus_rms_pct, float)
    rows = []
    if len(x):
        boot = x[_rng(3).integers(0, len(x), (B, len(x)))].mean(axis=1)
        low, high = float(np.quantile(boot, 0.025)), float(np.quantile(boot, 0.975))
        p = stats.wilcoxon(x - bound).pvalue if len(x) > 1 and np.any(x != bound) else float("nan")
        need = _n_for_power(x.mean() - bound, x.std(ddof=1)) if len(x) > 1 else None
    else:
        low = high = p = float("nan")
        need = None
    rows.append(_row(3, f"Quiet-standing soleus activation is below {bound:g} %MVC, as in human EMG",
                     "soleus RMS activation (%)", "simulated vs published bound",
                     value_a=float(x.mean()) if len(x) else None, value_b=bound,
                     effect=float(x.mean() - bound) if len(x) else None, effect_kind="difference",
                     ci_low=low - bound, ci_high=high - bound, test="Wilcoxon signed-rank vs the bound",
                     p_value=p, n=len(x), paired=False, n_for_80_power=need,
                     verdict=verdict(low, high, bound, -1, p), note="Okada & Fujiwara 1984"))
    common = sorted(set(shares) & set(reference_shares))
    if len(common) >= 3:
        rho, p = rank_correlation([shares[m] for m in common], [reference_shares[m] for m in common])
    else:
        rho = p = float("nan")
    rows.append(_row(3, "Simulated activation shares rank like human EMG shares", "Spearman rank correlation",
                     ", ".join(common), effect=float(rho), effect_kind="rank correlation", test="Spearman",
                     p_value=float(p), n=len(common), paired=False,
                     verdict=SUPPORTED if rho > 0 and p < 0.05 else (CONTRADICTED if rho < 0 and p < 0.05
                                                                     else INCONCLUSIVE),
                     note="Donath et al. 2015, single-leg stance; n is the number of muscles"))
    return rows


EXACT_RANK_TEST_MAX_N = 8  # 8! = 40,320 orderings


def rank_correlation(x, y) -> tuple[float, float]:
    """Spearman's ρ and its two-sided p. For a few items (n <= 8: muscles, body regions) the p
    is exact, over every ordering of x against y; scipy's t approximation gives p = 0 for
    ρ = 1 at n = 3, where 2 of the 6 orderings reach |ρ| = 1 (p = 1/3)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    spearman = stats.spearmanr(x, y)
    rho = float(spearman.statistic)
    if len(x) > EXACT_RANK_TEST_MAX_N:
        return rho, float(spearman.pvalue)
    ry = stats.rankdata(y)
    ry = ry - ry.mean()

    def rho_of(xs, axis=-1):  # ρ (Pearson's r of the ranks) of each ordering of x against the fixed y
        rx = stats.rankdata(xs, axis=axis)
        rx = rx - rx.mean(axis=axis, keepdims=True)
        return (rx @ ry) / (np.linalg.norm(rx, axis=axis) * np.linalg.norm(ry))

    exact = stats.permutation_test((x,), rho_of, permutation_type="pairings", n_resamples=np.inf,
                                   alternative="two-sided", vectorized=True)
    return rho, float(exact.pvalue)


def sway_convergence(early: np.ndarray, late: np.ndarray) -> dict:
    """Claim 4: CoM trajectories converge: sway late in a trial is smaller than early
    (per standing trial: SD of the CoM's distance from its mean, late half over early half)."""
    ratio = np.asarray(late, float) / np.asarray(early, float)
    logr = np.log(ratio[np.isfinite(ratio) & (ratio > 0)])
    r = paired_difference(logr, np.zeros_like(logr), salt=4)
    return _row(4, "CoM trajectories converge: sway late in a trial is smaller than early",
                "sway dispersion ratio late/early (geometric mean)", "late vs early half, per trial",
                value_a=float(np.mean(late)) if len(late) else None, value_b=float(np.mean(early)) if len(early) else None,
                effect=float(np.exp(r["effect"])), effect_kind="ratio", ci_low=float(np.exp(r["ci_low"])),
                ci_high=float(np.exp(r["ci_high"])), test="Wilcoxon signed-rank on log ratio", p_value=r["p_value"],
                n=r["n"], paired=True, n_for_80_power=r["n_for_80_power"],
                verdict=verdict(np.exp(r["ci_low"]), np.exp(r["ci_high"]), 1.0, -1, r["p_value"]))


def sway_halves(com_mm: np.ndarray) -> tuple[float, float]:
    """SD of the CoM's distance from its own mean, early half and late half of a trial."""
    halves = np.array_split(np.asarray(com_mm, float), 2)
    return tuple(float(np.linalg.norm(h - h.mean(axis=0), axis=1).std()) for h in halves)


def _trial_histograms(trials: list[np.ndarray], edges):
    """(trials, cells): each trial's CoM histogram on one grid (np.histogram2d's bins)."""
    from scipy import sparse

    pts = np.concatenate(trials)
    trial = np.repeat(np.arange(len(trials)), [len(t) for t in trials])
    shape = (len(edges[0]) - 1, len(edges[1]) - 1)
    ix, iy = (np.clip(np.searchsorted(e, pts[:, k], side="right") - 1, 0, n - 1)
              for k, (e, n) in enumerate(zip(edges, shape)))
    return sparse.csr_matrix((np.ones(len(pts)), (trial, ix * shape[1] + iy)), shape=(len(trials), shape[0] * shape[1]))


def balance_region_ratio(healthy: list[np.ndarray], injured: list[np.ndarray], mass: float, bin_mm: float,
                         paired: bool, names: tuple[str, str] = ("injured", "healthy")) -> dict:
    """Claim 5: the balance region shrinks with the injury: area ratio injured/healthy, with a
    bootstrap over trials (pairs when the two conditions share seeds). Every trial is binned
    once on one grid; a resample's histogram is its trials' histograms summed (a product with
    the resample's multiplicities), so the bootstrap costs no more at 4,000 trials than at 40."""
    resamples = min(B, 400)
    if not healthy or not injured:
        area_h = area_i = ratio = float("nan")
        logb = np.array([])
    else:
        edges = statistics.grid_edges(np.concatenate(healthy + injured), bin_mm)
        shape = (len(edges[0]) - 1, len(edges[1]) - 1)
        hist = {"h": _trial_histograms(healthy, edges), "i": _trial_histograms(injured, edges)}
        rng = _rng(5)
        picks = {"h": [], "i": []}
        for _ in range(resamples):  # drawn in this order so that a seed gives the same resamples
            if paired:
                k = rng.integers(0, len(healthy), len(healthy))
                picks["h"].append(k), picks["i"].append(k)
            else:
                picks["h"].append(rng.integers(0, len(healthy), len(healthy)))
                picks["i"].append(rng.integers(0, len(injured), len(injured)))

        def areas(group, weights):  # weights (b, trials) -> region area of each weighted sum
            counts = (hist[group].T @ weights.T).T.reshape(len(weights), *shape)
            return statistics.region_areas(counts, mass, bin_mm)

        area_h, area_i = (float(areas(g, np.ones((1, hist[g].shape[0])))[0]) for g in ("h", "i"))
        ratio = area_i / area_h
        boots = []
        for start in range(0, resamples, 50):  # 50 resampled histograms at a time
            w = {g: np.stack([np.bincount(k, minlength=hist[g].shape[0]) for k in picks[g][start:start + 50]])
                 .astype(float) for g in hist}
            boots.append(areas("i", w["i"]) / areas("h", w["h"]))
        logb = np.log(np.concatenate(boots))
    low, high = (float(np.exp(np.quantile(logb, q))) for q in (0.025, 0.975)) if len(healthy) > 1 and len(injured) > 1 \
        else (float("nan"), float("nan"))
    p = float(min(1.0, 2 * min((logb >= 0).mean(), (logb <= 0).mean()))) if len(logb) else float("nan")
    n = len(healthy) if paired else len(healthy) + len(injured)
    se = logb.std() if len(logb) else float("nan")
    need = None
    if np.isfinite(se) and ratio > 0 and ratio != 1 and se > 0:
        need = int(math.ceil(n * ((Z_ALPHA + Z_POWER) * se / abs(math.log(ratio))) ** 2))
    return _row(5, "The balance region shrinks with left RF injury", f"area of the {mass:.0%} CoM density region",
                f"{names[0]} / {names[1]}", value_a=area_i, value_b=area_h, effect=ratio,
                effect_kind="ratio",
                ci_low=low, ci_high=high, test="bootstrap (two-sided)", p_value=p, n=n, paired=paired,
                n_for_80_power=need, verdict=verdict(low, high, 1.0, -1, p), note="mm²; standing trials only")


def forward_lean(healthy: dict, injured: dict, names: tuple[str, str] = ("injured", "healthy")) -> dict:
    """Claim 6: under the injury the CoM leans forward: AP centroid of each standing trial's CoM
    (mm anterior of the initial support centroid), injured − healthy."""
    r, paired = compare(injured, healthy, salt=6)
    return _row(6, "Under injury the CoM leans forward (the low-density region expands)",
                "AP centroid of the CoM (mm, anterior +)", f"{names[0]} − {names[1]}",
                effect_kind="difference", test="Wilcoxon signed-rank" if paired else "Mann-Whitney U",
                paired=paired, verdict=verdict(r["ci_low"], r["ci_high"], 0.0, +1, r["p_value"]), **r)


def right_rf_force(healthy: dict, injured: dict, names: tuple[str, str] = ("injured", "healthy")) -> dict:
    """Claim 7: right rectus femoris force rises with left RF injury (mean |force| of standing trials)."""
    r, paired = compare(injured, healthy, salt=7)
    return _row(7, "Right rectus femoris force rises with left RF injury", "mean right RF force (N)",
                f"{names[0]} − {names[1]}", effect_kind="difference",
                test="Wilcoxon signed-rank" if paired else "Mann-Whitney U", paired=paired,
                verdict=verdict(r["ci_low"], r["ci_high"], 0.0, +1, r["p_value"]), **r)


def contact_sites(counts: dict[str, int], clinical: dict[str, float], cause: str) -> dict:
    """Claim 8: the falls' contact sites rank like the clinical impact sites (Spearman over the
    clinical regions: share of simulated falls against the probability of impact)."""
    regions = sorted(clinical)
    total = sum(counts.values())
    shares = [counts.get(r, 0) / total if total else float("nan") for r in regions]
    if total and len(regions) >= 3 and np.ptp(shares) > 0:
        rho, p = rank_correlation(shares, [clinical[r] for r in regions])
    else:
        rho = p = float("nan")
    top = ", ".join(sorted(counts, key=counts.get, reverse=True)[:3]) if counts else "no falls"
    return _row(8, f"Fall contact sites follow the clinical reference ({cause} falls)",
                "Spearman rank correlation of contact-site shares", f"{cause} falls vs Komisar 2022",
                effect=float(rho), effect_kind="rank correlation", test="Spearman", p_value=float(p), n=total,
                paired=False,
                verdict=SUPPORTED if rho > 0 and p < 0.05 else (CONTRADICTED if rho < 0 and p < 0.05 else INCONCLUSIVE),
                note=f"most frequent: {top}; {len(regions)} regions")


def push_success(pairs: list[tuple[bool, bool]]) -> dict:
    """Claim 9: the exoskeleton raises the push-test success rate (paired by seed, McNemar)."""
    x = np.array(pairs, bool).reshape(-1, 2)  # (stood without, stood with)
    n = len(x)
    only_with, only_without = int((~x[:, 0] & x[:, 1]).sum()), int((x[:, 0] & ~x[:, 1]).sum())
    discordant = only_with + only_without
    p = statistics.exact_mcnemar(only_with, only_without)
    r = paired_difference(x[:, 1].astype(float), x[:, 0].astype(float), salt=9) if n else {}
    need = None
    if n and discordant and only_with != only_without:
        pd, diff = discordant / n, (only_with - only_without) / n  # Connor's approximation for McNemar
        need = int(math.ceil((Z_ALPHA * math.sqrt(pd) + Z_POWER * math.sqrt(pd - diff ** 2)) ** 2 / diff ** 2))
    return _row(9, "The exoskeleton raises the push-test success rate", "success rate", "with − without",
                value_a=float(x[:, 1].mean()) if n else None, value_b=float(x[:, 0].mean()) if n else None,
                effect=r.get("effect"), effect_kind="difference", ci_low=r.get("ci_low"), ci_high=r.get("ci_high"),
                test="exact McNemar", p_value=float(p), n=n, paired=True, n_for_80_power=need,
                verdict=verdict(r.get("ci_low", np.nan), r.get("ci_high", np.nan), 0.0, +1, p),
                note=f"discordant pairs: {only_with} stood only with, {only_without} only without")


def gluteal_activation(without: dict, with_exo: dict) -> dict:
    """Claim 10: the exoskeleton lowers gluteal activation (maximus, medius, minimus; mean per
    trial before any fall, paired by seed)."""
    r, paired = compare(with_exo, without, salt=10)
    return _row(10, "The exoskeleton lowers gluteal activation", "mean gluteal activation before any fall",
                "with − without", effect_kind="difference",
                test="Wilcoxon signed-rank" if paired else "Mann-Whitney U", paired=paired,
                verdict=verdict(r["ci_low"], r["ci_high"], 0.0, -1, r["p_value"]), **r)


def per_trial_com(trials, k, body) -> dict[str, tuple[str, int, np.ndarray]]:
    """trial_id -> (condition, seed, CoM positions in mm, body frame) from statistics.standing_com."""
    ids, conditions = trials["trial_id"].to_list(), trials["condition"].to_list()
    out = {}
    for r in statistics.trial_runs(k):
        j = int(k[r.start])
        out[ids[j]] = (conditions[j], int(ids[j].rsplit("/", 1)[1]), body[r])
    return out


def per_trial_rms_pct(rows, groups: dict[str, list[str]]) -> dict[str, dict[str, float]]:
    """trial_id -> muscle group -> RMS activation (%) over frames, averaged over the group's
    muscles (rows: the muscle_means view's, period standing)."""
    out: dict[str, dict[str, float]] = {}
    for r in group_means(rows, groups, "rms_activation"):
        out.setdefault(r["trial_id"], {})[r["name"]] = 100 * r["mean"]
    return out
