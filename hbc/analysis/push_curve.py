"""Push-recovery curves: the probability of standing against the push's impulse, with and
without the exoskeleton, and its 50 % threshold.

A study's `push_curve:` section becomes one condition per level, direction and device, all
with the seed key `push_curve`, so every level and both devices see the same seeds (start
states and planner streams). Each trial gets one push at `time`; the impulse is force ×
duration (N·s). Per direction the trials are fitted by a logistic regression (statsmodels)
of standing on impulse with the device as a factor and its interaction with impulse:

    logit P(stand) = b0 + b1·impulse + b2·exo + b3·impulse·exo

The threshold of a device is the impulse at P = 0.5, −(b0 + b2·e)/(b1 + b3·e); its interval and
that of the shift (with − without) come from the delta method on the fit's covariance. Where
one device's trials all stand below one level and all fall above it, its own slope has no
finite estimate; then both devices share one slope (b3 = 0) and the table says so.
"""

from __future__ import annotations

import math

import numpy as np

from hbc.analysis.claims import Z_ALPHA as Z95
from hbc.analysis.claims import paired_difference
from hbc.analysis.statistics import wilson
from hbc.core.errors import ConfigError

SHIFT_TEST = "Wald (delta method)"
# no device; the tuned gains (results/exo/best_gains.json); the gains of the section's `exo:`
DEVICES = {"none": "off", "optimised": "exo", "fixed": "fixed"}


def condition_name(device: str, direction: str, level: int) -> str:
    return f"curve_{DEVICES[device]}_{direction}_{level}"


def curve_conditions(spec: dict) -> dict[str, dict]:
    """The conditions of a push_curve section: name -> condition spec."""
    out = {}
    for r in curve_levels(spec):
        push = {"times": [float(spec.get("time", 1.0))], "force": r["force"], "duration": r["duration"],
                "body": spec.get("body", "pelvis"), "direction": r["direction"]}
        c = {"trials": int(spec["trials"]), "seed_key": "push_curve", "push": push}
        if spec.get("duration") is not None:
            c["duration"] = float(spec["duration"])
        if r["device"] == "optimised":
            c["exo"] = "optimised"
        elif r["device"] == "fixed":
            c["exo"] = dict(spec["exo"])
        out[r["condition"]] = c
    return out


def with_push_curve(study: dict) -> dict:
    """The study with its push_curve section's conditions added (a copy; the same study
    without the section)."""
    spec = study.get("push_curve")
    if not spec:
        return study
    devices = spec.get("devices", ["none"])
    if "optimised" in devices and not study.get("exoskeleton"):
        raise ConfigError("push_curve.devices has 'optimised' but the config has no exoskeleton section")
    if "fixed" in devices and not isinstance(spec.get("exo"), dict):
        raise ConfigError("push_curve.devices has 'fixed' but push_curve.exo (the device's gains) is missing")
    if len(set(devices) - {"none"}) > 1:
        raise ConfigError(f"push_curve.devices: at most one device beside none, got {devices}")
    added = curve_conditions(spec)
    taken = sorted(set(added) & set(study["conditions"]))
    if taken:
        raise ConfigError(f"push_curve: condition {taken[0]!r} is also in conditions (rename it)")
    return {**study, "conditions": {**study["conditions"], **added}}


def curve_levels(spec: dict) -> list[dict]:
    """One row per curve condition: condition, device, direction, level, force, duration, impulse."""
    rows = []
    for device in spec.get("devices", ["none"]):
        for direction in spec.get("directions", ["random"]):
            for k, level in enumerate(spec["levels"]):
                f, d = float(level["force"]), float(level["duration"])
                rows.append({"condition": condition_name(device, direction, k), "device": device,
                             "direction": direction, "level": k, "force": f, "duration": d, "impulse": f * d})
    return rows


def level_rates(trials: list[dict]) -> list[dict]:
    """Per device, direction and level: trials, stood and the Wilson interval of the rate.
    trials: rows with device, direction, level, impulse, stood."""
    groups: dict[tuple, list[bool]] = {}
    for t in trials:
        groups.setdefault((t["device"], t["direction"], t["level"], t["impulse"]), []).append(bool(t["stood"]))
    return [{"device": dev, "direction": d, "level": k, "impulse": imp, "trials": len(s), "stood": sum(s),
             **wilson(sum(s), len(s))} for (dev, d, k, imp), s in sorted(groups.items())]


def _threshold(params: np.ndarray, e: float) -> tuple[float, np.ndarray]:
    """Impulse at P = 0.5 for the device indicator e, and its gradient in the parameters."""
    b0, b1, b2, b3 = params
    num, den = b0 + b2 * e, b1 + b3 * e
    x = -num / den
    grad = np.array([-1 / den, num / den ** 2, -e / den, e * num / den ** 2])
    return x, grad


def fit_curves(trials: list[dict]) -> list[dict]:
    """Per direction (and over all directions pooled, "all"): the threshold impulse of each
    device with its 95 % interval, and the shift with − without with its interval and the
    shift's own Wald p-value (`p_value`, the test its interval describes) beside the
    likelihood-ratio p-value of the device terms (b2 = b3 = 0, `device_terms_p_value`: whether
    the device changes the curve at all, its slope included). Rows: direction, device ('none',
    the device, or 'shift'), threshold, ci_low, ci_high, p_value, test, device_terms_p_value,
    slope, trials, fit
    (the model behind the row: "separate slopes"; "common slope", where one device's own slope
    has no finite fit; "one device"; "none", no finite fit), note."""
    import statsmodels.api as sm
    from scipy import stats

    out = []
    directions = sorted({t["direction"] for t in trials})
    for direction in directions + (["all"] if len(directions) > 1 else []):
        rows = [t for t in trials if direction in ("all", t["direction"])]
        devices = sorted({t["device"] for t in rows})
        y = np.array([bool(t["stood"]) for t in rows], float)
        imp = np.array([t["impulse"] for t in rows], float)
        exo = np.array([t["device"] != "none" for t in rows], float)
        both = len(devices) == 2
        X = np.column_stack([np.ones_like(imp), imp, exo, imp * exo]) if both else np.column_stack([np.ones_like(imp), imp])
        base = {"direction": direction, "trials": len(rows)}
        note, fit = "", "separate slopes" if both else "one device"
        try:
            res, params, cov = _logit(y, X)
        except Exception as e:  # separation, or all stood / all fell
            fit_error = e
            res = None
        if res is None and both:
            # One device's trials all stand below one level and all fall above it (quasi-
            # separation), so its own slope has no finite estimate. The parallel-curves model (a
            # common slope, the device shifts the curve: relative potency in bioassay) still has one
            # where the other device's curve is measured.
            try:
                res, params, cov = _logit(y, X[:, :3])
                params, cov = np.r_[params, 0.0], np.pad(cov, (0, 1))
                fit = "common slope"
                note = ("common slope: one device's own slope has no finite fit (its trials all stand below "
                        "one level and all fall above it), so both curves share one")
            except Exception as e:
                fit_error = e
        if res is None:
            note = f"no logistic fit ({type(fit_error).__name__}): the levels do not span the threshold"
            for device in devices:
                out.append({**base, "device": device, "threshold": math.nan, "ci_low": math.nan, "ci_high": math.nan,
                            "p_value": math.nan, "test": "", "device_terms_p_value": math.nan, "slope": math.nan,
                            "fit": "none", "note": note})
            continue
        if not both:
            params, cov = np.r_[params, 0.0, 0.0], np.pad(cov, (0, 2))
        thresholds = {}
        for device in devices:
            e = 0.0 if device == "none" else 1.0
            x, g = _threshold(params, e)
            se = float(np.sqrt(g @ cov @ g))
            thresholds[device] = (x, g)
            out.append({**base, "device": device, "threshold": float(x), "ci_low": float(x - Z95 * se),
                        "ci_high": float(x + Z95 * se), "p_value": math.nan, "test": "",
                        "device_terms_p_value": math.nan, "slope": float(params[1] + params[3] * e), "fit": fit, "note": note})
        if both:
            (x0, g0), (x1, g1) = thresholds["none"], next(v for d, v in thresholds.items() if d != "none")
            g = g1 - g0
            se = float(np.sqrt(g @ cov @ g))
            reduced = sm.Logit(y, X[:, :2]).fit(disp=0, maxiter=200)
            device_terms = int(res.df_model) - 1
            # two tests, two questions: the shift's own (Wald, on the delta-method se its interval
            # uses) and whether the device changes the curve at all (its terms, mostly the slope)
            shift_p = float(2 * stats.norm.sf(abs(x1 - x0) / se)) if se > 0 else math.nan
            terms_p = float(stats.chi2.sf(2 * (res.llf - reduced.llf), device_terms))
            out.append({**base, "device": "shift", "threshold": float(x1 - x0), "ci_low": float(x1 - x0 - Z95 * se),
                        "ci_high": float(x1 - x0 + Z95 * se), "p_value": shift_p, "test": SHIFT_TEST,
                        "device_terms_p_value": terms_p, "slope": math.nan, "fit": fit,
                        "note": "with − without" + ("; " + note if note else "")})
    return out


def _logit(y: np.ndarray, X: np.ndarray):
    """statsmodels' logistic fit, its parameters and covariance; LinAlgError where it has no
    finite, converged estimate."""
    import warnings

    import statsmodels.api as sm

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # separation shows as no finite fit, said in the note
        res = sm.Logit(y, X).fit(disp=0, maxiter=200)
    params, cov = np.asarray(res.params), np.asarray(res.cov_params())
    if not (np.all(np.isfinite(params)) and np.all(np.isfinite(cov))) or not res.mle_retvals.get("converged", True):
        raise np.linalg.LinAlgError("no finite fit")
    return res, params, cov


def curve(params_row: dict, impulse: np.ndarray) -> np.ndarray:
    """P(stand) of a fitted device at these impulses, from its threshold and slope."""
    return 1 / (1 + np.exp(-params_row["slope"] * (np.asarray(impulse, float) - params_row["threshold"])))


GLUTEI_COLUMNS = {"direction": "str", "period": "str", "level": "str", "impulse": "float", "device": "str",
                  "pairs": "int", "with": "float", "without": "float", "difference": "float", "ci_low": "float",
                  "ci_high": "float", "p_value": "float", "test": "str", "n_for_80_power": "int"}


def glutei_pairs(trials: list[dict]) -> list[dict]:
    """Mean gluteal activation with − without the device, paired by seed, per direction and
    period (hbc/records/muscle_means.py): before_push (quiet standing under each device; a seed's
    trials at all levels are one trial until the push, so one pair per seed) and after_push
    (the response until any fall: per seed over its levels, level 'all', and at each level).
    trials: rows with device, direction, level, impulse, seed, period, glutei. Rows as
    GLUTEI_COLUMNS; none without a device."""
    by: dict[tuple, float] = {(t["device"], t["direction"], t["period"], t["level"], t["seed"]): t["glutei"]
                              for t in trials if t["glutei"] is not None and np.isfinite(t["glutei"])}
    impulse = {(t["direction"], t["level"]): t["impulse"] for t in trials}
    device = next((t["device"] for t in trials if t["device"] != "none"), None)
    out = []
    if device is None:
        return out
    for direction in sorted({t["direction"] for t in trials}):
        levels = sorted({lv for d, lv in impulse if d == direction})
        for period in ("before_push", "after_push"):
            groups = [("all", levels)] + ([(lv, [lv]) for lv in levels] if period == "after_push" else [])
            for label, lvs in groups:
                seeds = sorted({k[4] for k in by if k[1] == direction and k[2] == period and k[3] in lvs})
                a, b = [], []
                for s in seeds:
                    both = [(by[device, direction, period, lv, s], by["none", direction, period, lv, s]) for lv in lvs
                            if (device, direction, period, lv, s) in by and ("none", direction, period, lv, s) in by]
                    if both:
                        w, o = np.mean(both, axis=0)
                        a.append(w), b.append(o)
                r = paired_difference(np.array(a), np.array(b), salt=10)
                out.append({"direction": direction, "period": period, "level": str(label),
                            "impulse": impulse[direction, label] if label != "all" else math.nan,
                            "device": device, "pairs": r["n"], "with": r["value_a"], "without": r["value_b"],
                            "difference": r["effect"], "ci_low": r["ci_low"], "ci_high": r["ci_high"],
                            "p_value": r["p_value"], "test": "Wilcoxon signed-rank", "n_for_80_power": r["n_for_80_power"]})
    return out
