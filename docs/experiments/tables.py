"""Write the result tables of docs/experiments/*.md from the committed rows of
docs/measurements/. A generated table sits between two markers, the first naming its spec:

    <!-- table: feet_myofullbody_5s (python docs/experiments/tables.py) -->
    | ... |
    <!-- end table -->

python docs/experiments/tables.py          rewrite every generated table
python docs/experiments/tables.py --check  exit 1 if a table is not what its rows give
"""

import csv
import math
import re
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROWS = HERE.parent / "measurements"
sys.path.insert(0, str(HERE.parents[1] / "benchmarks"))  # the benchmarks' own functions make some tables
MARKER = re.compile(r"^<!-- table: (?P<name>[\w-]+) \(python docs/experiments/tables\.py\) -->\n"
                    r"(?P<body>.*?)^<!-- end table -->\n", re.M | re.S)
SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def read(name: str) -> list[dict]:
    with (ROWS / name).open(newline="") as f:
        return list(csv.DictReader(f))


def num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def value(x: float, scale: float = 1.0) -> str:
    """One decimal below 100, none from 100 on; a dash for a missing value."""
    x *= scale
    if not math.isfinite(x):
        return "–"
    text = f"{x:.0f}" if abs(x) >= 100 else f"{x:.1f}"
    return text.replace("-", "−")


def g3(x: float) -> str:
    """Three significant digits, a true minus sign."""
    return "–" if not math.isfinite(x) else f"{x:.3g}".replace("-", "−")


def share(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.2f}"


def p_value(p: float) -> str:
    if not math.isfinite(p):
        return "–"
    if p >= 1e-3:
        return f"{p:.2g}"
    mantissa, exponent = f"{p:.0e}".split("e")
    return f"{mantissa}·10{str(int(exponent)).translate(SUPERSCRIPT)}"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows]) + "\n"


def median_range(summary: dict, measure: str, fmt) -> str:
    row = summary[measure]
    return f"{fmt(num(row['median']))} ({fmt(num(row['min']))}–{fmt(num(row['max']))})"


def paired(summary: dict, measure: str, fmt) -> str:
    row = summary[measure]
    if not row["paired_pairs"]:
        return ""
    return (f"{fmt(num(row['paired_median_diff']))} [{fmt(num(row['paired_ci_low']))}, "
            f"{fmt(num(row['paired_ci_high']))}], p = {p_value(num(row['paired_p']))}")


def arm_summaries(name: str) -> dict[str, dict[str, dict]]:
    """quiet_standing.py's summary: arm -> measure -> row."""
    out: dict[str, dict[str, dict]] = {}
    for r in read(name):
        out.setdefault(r["arm"], {})[r["measure"]] = r
    return out


def cpu_seconds(names: str | tuple[str, ...], arm: str) -> str:
    from quiet_standing import arm_of
    rows = [r for name in ((names,) if isinstance(names, str) else names) for r in read(name) if arm_of(r) == arm]
    cpu = [num(r["cpu_s"]) for r in rows]
    return f"{statistics.median(cpu):.0f} ({min(cpu):.0f}–{max(cpu):.0f})" if cpu else "–"


def contact_arms(summary_file: str, rows_file: str | None, arms: dict[str, str]) -> str:
    """The foot-contact arms of feet.md: per arm its standing and quiet-standing measures,
    the settled slip paired against arm A."""
    summaries = arm_summaries(summary_file)
    mm = lambda x: value(x, 1000.0)  # noqa: E731
    header = ["arm", "stood", "quiet", "settled slip, mm", "paired vs A", "heel distance change, mm",
              "heels down, share", "pelvis tilt, ° (median)", "hip flexion, ° (median)", "pelvis yaw, ° (largest)"]
    header += (["CPU s a trial"] if rows_file else []) + ["speed vs A"]
    rows = []
    for label, arm in arms.items():
        s = summaries[arm]
        first = next(iter(s.values()))
        row = [label, f"{first['stood']}/{first['trials']}", first["quiet"], median_range(s, "settled_foot_slip", mm),
               paired(s, "settled_foot_slip", mm), median_range(s, "heel_distance_change", mm),
               median_range(s, "heels_down_share", share), median_range(s, "pelvis_tilt_median_deg", value),
               median_range(s, "hip_flexion_median_deg", value), median_range(s, "pelvis_yaw_max_deg", value)]
        row += ([cpu_seconds(rows_file, arm)] if rows_file else []) + [f"{num(first['speed_ratio']):.2f}"]
        rows.append(row)
    return table(header, rows)


def posture_arms(summary_file: str, rows_file: str | tuple[str, ...], arms: dict[str, str],
                 slip_paired: bool = False, more: bool = False) -> str:
    """Posture arms on one contact: per arm its standing, the pelvis tilt paired against the
    first arm, the joints' medians, the slip (paired too, with slip_paired), with `more` the
    hip rotation and the heel distance, and the speed."""
    summaries = arm_summaries(summary_file)
    mm = lambda x: value(x, 1000.0)  # noqa: E731
    reference = next(iter(arms))
    extra = [("hip rotation, ° (median)", "hip_rotation_median_deg", value),
             ("heel distance off its start, mm", "heel_distance_change", mm)] if more else []
    header = ["arm", "stood", "quiet", "pelvis tilt, ° (median)", f"paired vs {reference}",
              "hip flexion, ° (median)", f"paired vs {reference}", "knee, ° (median)", "lumbar, ° (median)",
              "settled slip, mm"] + ([f"paired vs {reference}"] if slip_paired else []) + [
              label for label, _, _ in extra] + ["heels down, share", "CPU s a trial", f"speed vs {reference}"]
    rows = []
    for label, arm in arms.items():
        s = summaries[arm]
        first = next(iter(s.values()))
        rows.append([label, f"{first['stood']}/{first['trials']}", first["quiet"],
                     median_range(s, "pelvis_tilt_median_deg", value), paired(s, "pelvis_tilt_median_deg", value),
                     median_range(s, "hip_flexion_median_deg", value), paired(s, "hip_flexion_median_deg", value),
                     median_range(s, "knee_median_deg", value), median_range(s, "lumbar_median_deg", value),
                     median_range(s, "settled_foot_slip", mm)]
                    + ([paired(s, "settled_foot_slip", mm)] if slip_paired else [])
                    + [median_range(s, column, fmt) for _, column, fmt in extra]
                    + [median_range(s, "heels_down_share", share), cpu_seconds(rows_file, arm),
                       f"{num(first['speed_ratio']):.2f}"])
    return table(header, rows)


def claims(name: str, keep=lambda r: True) -> str:
    """A claims table (hbc/analysis/claims.py's columns) as the experiment entries show it."""
    header = ["#", "claim", "compared", "value a / b", "effect [95 % CI]", "test, p", "n (paired)",
              "n for 80 % power", "verdict"]
    rows = []
    for r in read(name):
        if not keep(r):
            continue
        a, b = num(r["value_a"]), num(r["value_b"])
        ab = f"{g3(a)} / {g3(b)}" if math.isfinite(b) else g3(a)
        lo, hi = num(r["ci_low"]), num(r["ci_high"])
        effect = g3(num(r["effect"])) + (f" [{g3(lo)}, {g3(hi)}]" if math.isfinite(lo) else "")
        n = r["n"] + (" (paired)" if r["paired"] in ("True", "true") else "")
        rows.append([r["claim_id"], r["claim"], r["compared"], ab, effect,
                     f"{r['test']}, {p_value(num(r['p_value']))}", n, r["n_for_80_power"] or "–", r["verdict"]])
    return table(header, rows)


def push_curves(pattern: str, directions: list[str], impulses: dict[str, tuple[float, float]]) -> str:
    """Push-recovery curves with and without the device, fitted again from their trial rows
    (hbc.analysis.push_curve.fit_curves): per direction and pooled, each threshold and the
    shift with their 95 % intervals, the shift's own Wald p and the likelihood-ratio p of the
    device terms, and the trials paired by seed and level (exact McNemar). impulses: each
    direction's range of levels in the curve."""
    from hbc.analysis.push_curve import fit_curves
    from hbc.analysis.statistics import exact_mcnemar

    trials = []
    for direction in directions:
        low, high = impulses[direction]
        for r in read(pattern.format(direction=direction)):
            if not low <= num(r["impulse"]) <= high:
                continue
            trials.append({"direction": direction, "device": r["device"], "level": int(r["level"]),
                           "impulse": num(r["impulse"]), "seed": r["seed"], "stood": r["stood"] == "true"})
    fits = {(f["direction"], f["device"]): f for f in fit_curves(trials)}

    def threshold(f):
        return f"{f['threshold']:.1f} [{f['ci_low']:.1f}, {f['ci_high']:.1f}]".replace("-", "−")

    def signed(x):
        return f"{x:+.1f}".replace("-", "−")

    rows = []
    for direction in directions + ["all"]:
        chosen = [t for t in trials if direction in ("all", t["direction"])]
        outcome = {(t["direction"], t["seed"], t["level"], t["device"] != "none"): t["stood"] for t in chosen}
        pairs = [(outcome[k], outcome[k[:3] + (False,)]) for k in outcome if k[3] and k[:3] + (False,) in outcome]
        saved = sum(w and not wo for w, wo in pairs)
        lost = sum(wo and not w for w, wo in pairs)
        mcnemar = exact_mcnemar(saved, lost) if saved + lost else math.nan
        device = next(d for (dd, d) in fits if dd == direction and d not in ("none", "shift"))
        shift = fits[(direction, "shift")]
        rows.append(["the trials pooled" if direction == "all" else direction, threshold(fits[(direction, "none")]),
                     threshold(fits[(direction, device)]),
                     f"{signed(shift['threshold'])} [{signed(shift['ci_low'])}, {signed(shift['ci_high'])}]",
                     p_value(shift["p_value"]), p_value(shift["device_terms_p_value"]), f"{saved} / {lost}",
                     p_value(mcnemar), str(shift["trials"])])
    return table(["direction", "threshold without, N·s", "with", "shift", "shift's p (Wald)",
                  "device terms' p (likelihood ratio)", "saved / lost", "McNemar", "trials"], rows)


def push_trials(trials_file: str, levels_file: str) -> list[dict]:
    """A push curve's trial rows as (device, impulse, seed, stood): the rows' own columns, or
    for older files and a study's trials the condition's name (curve_<device>_<direction>_<level>,
    "off" for none; other conditions left out) and the impulse of its level from the levels file."""
    out = []
    levels = {(r["direction"], r["level"], r["device"] == "none"): num(r["impulse"]) for r in read(levels_file)}
    for r in read(trials_file):
        if "impulse" in r:
            out.append({"device": r["device"], "impulse": num(r["impulse"]), "seed": r["seed"],
                        "stood": r["stood"] == "true"})
            continue
        if not r["condition"].startswith("curve_"):
            continue
        _, device, direction, level = r["condition"].split("_")
        device = "none" if device == "off" else device
        out.append({"device": device, "impulse": levels[(direction, level, device == "none")], "seed": r["seed"],
                    "stood": r["outcome"] in ("stood", "quiet")})
    return out


def push_levels(name: str, impulses: tuple[float, float] = (-math.inf, math.inf),
                levels_file: str | None = None) -> str:
    """Per push level of a curve (docs/measurements/<name>_trials.csv, and <name>_levels.csv
    or the levels file named): how many stood without and with the device, each with its Wilson 95 % interval, and the trials paired by seed
    (saved / lost by the device, exact McNemar); the levels pooled last."""
    from hbc.analysis.statistics import exact_mcnemar, wilson

    trials = [t for t in push_trials(f"{name}_trials.csv", levels_file or f"{name}_levels.csv")
              if impulses[0] <= t["impulse"] <= impulses[1]]

    def rate(chosen):
        w = wilson(sum(t["stood"] for t in chosen), len(chosen))
        return f"{sum(t['stood'] for t in chosen)} of {len(chosen)}", f"{w['ci_low']:.2f}-{w['ci_high']:.2f}"

    rows = []
    for impulse in sorted({t["impulse"] for t in trials}) + [None]:
        chosen = [t for t in trials if impulse is None or t["impulse"] == impulse]
        without = {(t["impulse"], t["seed"]): t["stood"] for t in chosen if t["device"] == "none"}
        with_device = {(t["impulse"], t["seed"]): t["stood"] for t in chosen if t["device"] != "none"}
        pairs = [(with_device[k], without[k]) for k in with_device if k in without]
        saved = sum(w and not wo for w, wo in pairs)
        lost = sum(wo and not w for w, wo in pairs)
        mcnemar = exact_mcnemar(saved, lost)
        rows.append(["all" if impulse is None else f"{impulse:g} N·s",
                     *rate([t for t in chosen if t["device"] == "none"]),
                     *rate([t for t in chosen if t["device"] != "none"]), f"{saved} / {lost}", p_value(mcnemar)])
    return table(["impulse", "no device stood", "Wilson 95 %", "exoskeleton stood", "Wilson 95 %",
                  "saved / lost (paired)", "McNemar"], rows)


def standing_arms(arms: dict[str, str]) -> str:
    """Standing-rate arms of benchmarks/standing_rate.py (label -> rows file), paired by seed
    against the first: how many stood with the Wilson 95 % interval, the seeds that fell, the
    discordant seeds and exact McNemar p, the CPU seconds of a trial that stood (range) and the
    mean simulated seconds per CPU second of those trials, as a ratio to the first arm's."""
    from hbc.analysis.statistics import exact_mcnemar, wilson

    def stood(r):
        return r["outcome"] in ("stood", "quiet")

    arm_rows = {label: read(name) for label, name in arms.items()}
    reference = next(iter(arm_rows))
    ref = {r["seed"]: stood(r) for r in arm_rows[reference]}
    ref_speed = statistics.mean(num(r["sim_s_per_cpu_s"]) for r in arm_rows[reference] if stood(r))
    rows = []
    for label, trials in arm_rows.items():
        up = [r for r in trials if stood(r)]
        w = wilson(len(up), len(trials))
        fell = ", ".join(r["seed"] for r in sorted(trials, key=lambda r: int(r["seed"])) if not stood(r))
        pairs = [(stood(r), ref[r["seed"]]) for r in trials if r["seed"] in ref]
        only_arm = sum(a and not b for a, b in pairs)
        only_ref = sum(b and not a for a, b in pairs)
        mcnemar = p_value(exact_mcnemar(only_arm, only_ref))
        cpu = [num(r["cpu_s"]) for r in up]
        speed = statistics.mean(num(r["sim_s_per_cpu_s"]) for r in up) if up else math.nan
        rows.append([label, f"{len(up)} of {len(trials)} ({w['ci_low']:.2f}-{w['ci_high']:.2f})", fell or "–",
                     "" if label == reference else f"{only_arm} / {only_ref}, p = {mcnemar}",
                     f"{min(cpu):.0f}-{max(cpu):.0f}" if cpu else "–", f"{speed:.3f}" if up else "–",
                     f"{speed / ref_speed:.2f}×" if up else "–"])
    return table(["arm", "stood (Wilson 95 %)", "fell (seeds)", "stood only here / only in the first arm, McNemar",
                  "CPU s a trial that stood", "sim s per CPU s (mean)", "speed vs the first arm"], rows)


def pilot_trials(arms: dict[str, tuple[str, str]], seeds: set[str] | None = None) -> str:
    """A few trials per arm side by side, a row per measure and a column per arm, each cell
    the arm's trials in seed order (those of `seeds` only, if given). arms: label -> (rows file
    of benchmarks/standing_rate.py, the arm's name as benchmarks/quiet_standing.py gives it)."""
    from quiet_standing import arm_of

    def outcome(r):
        if r["outcome"] != "fell":
            return r["outcome"]
        part = r["contact_body_part"]
        how = f"{part} first" if part else "the CoM left the polygon, no touch"
        return f"fell at {num(r['fall_onset_time']):.1f} s ({how})"

    measures = [("outcome", outcome),
                ("pelvis tilt, median (largest)", lambda r: f"{value(num(r['pelvis_tilt_median_deg']))}° "
                                                            f"({value(num(r['pelvis_tilt_max_deg']))})"),
                ("hip flexion, median", lambda r: f"{value(num(r['hip_flexion_median_deg']))}°"),
                ("knee, median", lambda r: f"{value(num(r['knee_median_deg']))}°"),
                ("lumbar, median", lambda r: f"{value(num(r['lumbar_median_deg']))}°"),
                ("both heels down, share of frames", lambda r: share(num(r["heels_down_share"]))),
                ("settled slip, mm", lambda r: value(num(r["settled_foot_slip"]), 1000)),
                ("heel distance off its start, mm", lambda r: value(num(r["heel_distance_change"]), 1000)),
                ("pelvis yaw, largest", lambda r: f"{value(num(r['pelvis_yaw_max_deg']))}°"),
                ("CPU s", lambda r: f"{num(r['cpu_s']):.0f}")]
    trials = {label: sorted((r for r in read(name) if arm_of(r) == arm and (seeds is None or r["seed"] in seeds)),
                            key=lambda r: int(r["seed"])) for label, (name, arm) in arms.items()}
    seeds = {", ".join(r["seed"] for r in rows) for rows in trials.values()}
    header = ["seeds " + " / ".join(sorted(seeds))] + list(arms)
    return table(header, [[what] + [", ".join(fmt(r) for r in trials[label]) for label in arms]
                          for what, fmt in measures])


def long_standing(name: str, arms: dict[str, str]) -> str:
    """60 s standing per arm of benchmarks/standing_drift.py's rows: how many stood, the fall
    onsets, and how far the pelvis turned, the hips rotated and the stance spread. arms: each
    label and a part of its rows' `settings` that no other arm's has."""
    rows = []
    for label, settings in arms.items():
        trials = [r for r in read(name) if settings in r["settings"]]
        onsets = [num(r["onset"]) for r in trials if r["outcome"] == "fell"]
        yaw = [num(r["yaw_max_deg"]) for r in trials]
        past = [num(r["yaw_past_bound_s"]) for r in trials if math.isfinite(num(r["yaw_past_bound_s"]))]

        def med(values, digits=0):
            return f"{statistics.median(values):.{digits}f}" if values else "–"

        rows.append([label, f"**{sum(r['outcome'] != 'fell' for r in trials)} of {len(trials)}**",
                     f"{med(onsets, 1)} s ({min(onsets):.1f}-{max(onsets):.1f})" if onsets else "–",
                     f"{med(yaw)}° ({min(yaw):.0f}-{max(yaw):.0f})", f"{med(past, 1)} s",
                     f"{med([num(r['hip_rotation_max_deg']) for r in trials])}°",
                     f"{med([num(r['stance_1s_mm']) for r in trials])} → {med([num(r['stance_max_mm']) for r in trials])} mm "
                     f"(largest {max(num(r['stance_max_mm']) for r in trials):.0f})",
                     f"{med([num(r['heels_off_pct']) for r in trials])} %"])
    return table(["settings", "stood 60 s", "fall onset, median (range)", "pelvis yaw, largest (median; range)",
                  "yaw past 20° at (median)", "hip rotation off q_ref, largest (median)",
                  "stance at 1 s → largest (median)", "heels off the ground (median)"], rows)


def training_seeds(arm: str, against: dict[str, str], reference: str = "baselines_dynsyn_sac_20seeds.csv") -> str:
    """A learned baseline's policies over training seeds (benchmarks/training_seed_stats.py): per
    agent, each policy's median standing time over its evaluation seeds, the arm against each
    other arm paired by training seed, and against passive on the same evaluation seeds; mean
    difference, 95 % t-interval, policies longer, exact sign-flip p. against: label -> rows."""
    from training_seed_stats import paired_over_seeds, policy_medians, reference_differences

    def diff(r):
        return (f"{r['effect']:+.3f} [{r['ci_low']:+.3f}, {r['ci_high']:+.3f}], {r['longer']} of {r['n']}, "
                f"p = {p_value(r['p_value'])}").replace("-", "−")

    rows = read(arm)
    passive = {int(r["seed"]): float(r["standing_time"]) for r in read(reference) if r["agent"] == "passive"}
    out = []
    for agent, name in (("sac", "SAC"), ("dynsyn", "DynSyn")):
        medians = policy_medians(rows, agent)
        cells = [name, ", ".join(f"{m:.3f}" for m in medians.values()), f"{statistics.median(medians.values()):.3f}"]
        cells += [diff(paired_over_seeds(medians, policy_medians(read(other), agent))) for other in against.values()]
        d = reference_differences(rows, agent, passive)
        out.append(cells + [diff(paired_over_seeds(d, dict.fromkeys(d, 0.0)))])
    seeds = sorted({int(r["train_seed"]) for r in rows})
    header = ["agent", f"per-policy median (s), training seeds {seeds[0]}-{seeds[-1]}", "median of the policies"]
    header += [f"{label}, paired by training seed (s)" for label in against]
    return table(header + ["against passive, paired (s)"], out)


def baseline_controllers(name: str, labels: dict[str, str]) -> str:
    """Standing time per controller of benchmarks/learned_baselines.py's rows (with the
    controllers that need no training), one row per agent, action map and budget: median
    [IQR] and range over the evaluation seeds; for a controller some of whose trials stood,
    how many reached the limit instead of the IQR."""
    groups: dict[tuple, list[dict]] = {}
    for r in read(name):
        groups.setdefault((r["agent"], r["action_map"], int(r["timesteps"])), []).append(r)
    out = []
    order = list(labels)
    for (agent, action_map, budget), rows in sorted(groups.items(), key=lambda g: (order.index(g[0][0]), g[0][2])):
        times = sorted(num(r["standing_time"]) for r in rows)
        stood = sum(r["outcome"] == "stood" for r in rows)
        q1, _, q3 = statistics.quantiles(times, n=4, method="inclusive")
        spread = f"({stood} of {len(rows)} to the limit)" if stood else f"[{q1:.3f}, {q3:.3f}]"
        centre = statistics.median(times)
        out.append([labels[agent], f"{budget:,}" if budget else "—", action_map or "—",
                    f"{centre:.1f} {spread}" if stood else f"{centre:.3f} {spread}",
                    f"{times[0]:.3f}-{times[-1]:.3f}" if not stood else f"{times[0]:.2f}-{times[-1]:.1f}"])
    return table(["controller", "budget", "action map", "standing time, median [IQR] (s)", "range (s)"], out)


def drift_trials(name: str, trials: list[tuple[str, str, str]]) -> str:
    """60 s trials of benchmarks/standing_drift.py's rows, one table row each: how far the
    feet stepped and slipped, the stance widened, the pelvis turned and the hips rotated.
    trials: (label, seed, the rows' settings) in the table's order."""
    rows = read(name)
    out = []
    for label, seed, settings in trials:
        r, = (r for r in rows if r["seed"] == seed and r["settings"] == settings)
        past = num(r["stance_past_bound_s"])
        out.append([label, "yes" if r["outcome"] == "stood" else f"fell at {num(r['onset']):.1f} s", r["foot_steps"],
                    f"{num(r['stance_1s_mm']):.0f} → {num(r['stance_max_mm']):.0f} mm",
                    f"{past:.1f} s" if math.isfinite(past) else "never",
                    f"{num(r['yaw_max_deg']):.0f}°", f"{num(r['hip_rotation_max_deg']):.0f}°",
                    f"{num(r['heels_off_pct']):.1f} %", f"{num(r['foot_slip_mm']):.0f} mm"])
    return table(["trial", "stood", "foot steps", "stance at 1 s → largest", "stance past 22.5 cm at",
                  "pelvis yaw, largest", "hip rotation off q_ref, largest", "heels off", "foot slip"], out)


def paired_by_seed(old: dict[str, dict], new: dict[str, dict]) -> tuple[dict, str]:
    """Trials of two settings paired by seed (seed -> row, as benchmarks/paired_rates.py pairs
    them): hbc.analysis.statistics.paired_outcomes' counts and McNemar p, and the standing time's
    mean difference (new − old) with its t interval and the Wilcoxon p, as a table cell."""
    from scipy import stats

    from hbc.analysis.statistics import paired_outcomes
    pairs = [{"outcome_without": old[s]["outcome"], "outcome_with": new[s]["outcome"],
              "standing_without": num(old[s]["standing_time"]), "standing_with": num(new[s]["standing_time"])}
             for s in sorted(new.keys() & old.keys(), key=int)]
    r = paired_outcomes(pairs)
    diff = [q["standing_with"] - q["standing_without"] for q in pairs]
    wp = stats.wilcoxon(diff).pvalue if any(diff) else 1.0
    return r, (f"{r['standing_gain_mean']:+.2f} s [{r['standing_gain_low']:+.2f}, "
               f"{r['standing_gain_high']:+.2f}], p = {p_value(wp)}").replace("-", "−")


def exo_variants(name: str, variants: dict[str, str]) -> str:
    """Device variants of benchmarks/exo_mechanisms.py's rows: how many of their seeds stood
    with the 95 % Wilson interval, the mean standing time, and the device's torque after the
    push. variants: label -> the rows' `variant`."""
    from hbc.analysis.statistics import wilson
    out = []
    for label, variant in variants.items():
        rows = [r for r in read(name) if r["variant"] == variant]
        stood = sum(r["outcome"] in ("stood", "quiet") for r in rows)
        w = wilson(stood, len(rows))
        torque = [num(r["torque_mean"]) for r in rows if math.isfinite(num(r["torque_mean"]))]
        peak = [num(r["torque_max"]) for r in rows if math.isfinite(num(r["torque_max"]))]
        at_limit = [num(r["at_limit_share"]) for r in rows if math.isfinite(num(r["at_limit_share"]))]
        device = [f"{statistics.median(torque):.1f} N·m ({min(torque):.1f}-{max(torque):.1f})",
                  f"{statistics.median(peak):.1f} ({max(peak):.1f}) N·m", f"{sum(x > 0 for x in at_limit)}"] \
            if torque else ["", "", ""]
        out.append([label, str(stood), f"{w['ci_low']:.2f}-{w['ci_high']:.2f}",
                    f"{statistics.mean(num(r['standing_time']) for r in rows):.2f} s"] + device)
    return table(["variant", f"stood of {len(rows)}", "Wilson 95 %", "mean standing time",
                  "device's mean \\|τ\\| after the push, median (range)", "its peak \\|τ\\|, median (largest)",
                  "trials reaching the torque limit"], out)


def exo_pairs(name: str, comparisons: dict[str, tuple[str, str]]) -> str:
    """Device variants paired by seed (benchmarks/paired_rates.py --variants): the seeds the
    first variant saved and lost against the second, the exact McNemar p, and the standing
    time's mean difference with its t interval and the Wilcoxon p. comparisons: label ->
    (variant, against)."""
    rows = read(name)
    out = []
    for label, (new, old) in comparisons.items():
        by_seed = {v: {r["seed"]: r for r in rows if r["variant"] == v} for v in (new, old)}
        r, gain = paired_by_seed(by_seed[old], by_seed[new])
        out.append([label, f"{r['only_with']} / {r['only_without']}", p_value(r["mcnemar_p"]), gain])
    return table(["comparison, paired by seed", "saved / lost", "McNemar p", "standing time"], out)


def paired_settings(arms: dict[str, str], seeds: range, cpu_seeds: range | None = None) -> str:
    """Settings run on the same seeds (benchmarks/standing_rate.py rows, one file an arm),
    each paired by seed against the first arm as benchmarks/paired_rates.py does: how many
    stood (95 % Wilson interval, the seeds), the seeds lost and saved, the exact McNemar p,
    the standing time's mean difference (t interval, Wilcoxon p) and the CPU seconds a trial
    (mean and range, over cpu_seeds if given). An arm that ran fewer seeds is counted
    over its own and not paired. arms: label -> rows file, or (rows file, the arm's name as
    benchmarks/quiet_standing.py gives it) for a file that holds several arms."""
    from quiet_standing import arm_of

    from hbc.analysis.statistics import wilson
    wanted = {str(s) for s in seeds}
    trials = {label: {r["seed"]: r for r in read(name if isinstance(name, str) else name[0])
                      if r["seed"] in wanted and (isinstance(name, str) or arm_of(r) == name[1])}
              for label, name in arms.items()}
    reference = next(iter(arms))
    out = []
    for label, rows in trials.items():
        stood = sorted((int(s) for s, r in rows.items() if r["outcome"] in ("stood", "quiet")))
        w = wilson(len(stood), len(rows))
        cells = [label, f"{len(stood)} of {len(rows)} [{w['ci_low']:.2f}, {w['ci_high']:.2f}] "
                        f"({', '.join(map(str, stood)) or 'none'})"]
        if label == reference or len(rows) < len(wanted):
            cells += ["", "", ""]
        else:
            r, gain = paired_by_seed(trials[reference], rows)
            cells += [f"{r['only_without']} / {r['only_with']}", p_value(r["mcnemar_p"]), gain]
        cpu = [num(r["cpu_s"]) for s, r in rows.items() if cpu_seeds is None or int(s) in cpu_seeds]
        cells.append(f"{statistics.mean(cpu):.0f} ({min(cpu):.0f}-{max(cpu):.0f})")
        out.append(cells)
    cpu_label = "CPU s a trial, mean (range)" + (f", seeds {cpu_seeds[0]}-{cpu_seeds[-1]}" if cpu_seeds else "")
    return table(["settings", f"stood of {len(wanted)} [95 % Wilson] (seeds)", f"against {reference}: lost / saved",
                  "McNemar p", f"standing time − {reference}", cpu_label], out)


def study_trials(name: str, labels: dict[str, str], compare: tuple[str, str] | None = None) -> str:
    """A study's trials per condition (the workflow's trials table as committed): how many,
    how many stood and fell, the mean fall duration where the rows have it (over the falls
    that have one), the median foot
    slip over the condition's trials; with compare (label, another run's trials file) that
    run's stood count and slip beside. labels: condition -> its label, in the table's order."""
    def per_condition(rows):
        out = {}
        for r in rows:
            out.setdefault(r["condition"], []).append(r)
        return out

    def stood(trials):
        return sum(r["outcome"] in ("stood", "quiet") for r in trials)

    def slip(trials):
        values = [num(r["foot_slip"]) for r in trials if math.isfinite(num(r.get("foot_slip")))]
        return f"{statistics.median(values) * 1000:.0f} mm" if values else "–"

    rows = read(name)
    durations = "fall_duration" in rows[0]
    conditions, other = per_condition(rows), per_condition(read(compare[1])) if compare else {}
    out = []
    for condition, label in labels.items():
        trials = conditions[condition]
        fell = [r for r in trials if r["outcome"] == "fell"]
        cells = [label, str(len(trials)), str(stood(trials)), str(len(fell))]
        if durations:
            spans = [num(r["fall_duration"]) for r in fell if math.isfinite(num(r["fall_duration"]))]
            cells.append(f"{statistics.mean(spans):.2f} s" if spans else "")
        cells.append(slip(trials))
        if compare:
            them = other.get(condition, [])
            cells.append(f"{stood(them)} of {len(them)}, {slip(them)}" if them else "–")
        out.append(cells)
    header = ["condition", "trials", "stood", "fell"] + (["mean fall duration"] if durations else [])
    return table(header + ["foot slip, median"] + ([f"{compare[0]}: stood, foot slip"] if compare else []), out)


def fall_summary(name: str, labels: dict[str, str]) -> str:
    """The workflow's fall summary (results/tables/fall_summary.csv as committed), a row per
    condition. labels: condition -> its label, in the table's order."""
    rows = {r["condition"]: r for r in read(name)}
    return table(["condition", "trials", "stood", "fell", "mean fall duration"],
                 [[label, rows[c]["trials"], rows[c]["stood"], rows[c]["fell"],
                   f"{num(rows[c]['mean_fall_duration']):.2f} s"] for c, label in labels.items()])


def learning_curve(stats_file: str, snapshots: dict[str, tuple[str, str]], against: str = "passive",
                   interval: bool = True) -> str:
    """A learning curve's snapshots against a controller that needs no training, from
    benchmarks/learning_curve_stats.py's rows: per agent the snapshot's median standing time
    and its paired difference (mean, bootstrap interval, seeds longer, Wilcoxon p).
    snapshots: label -> (SAC's decisions, DynSyn's decisions) as the rows name them."""
    rows = {(r["agent"], r["decisions"], r["compared"]): r for r in read(stats_file)}

    def versus(r):
        ci = f" [{num(r['ci_low']):+.3f}, {num(r['ci_high']):+.3f}]" if interval else ""
        return (f"{num(r['effect']):+.3f}{ci}, {r['longer']} of {r['n']}, p = {p_value(num(r['p_value']))}"
                ).replace("-", "−")

    out = []
    for label, decisions in snapshots.items():
        cells = [label]
        for agent, at in zip(("sac", "dynsyn"), decisions):
            r = rows[(agent, at, against)]
            cells += [f"{num(r['median']):.3f}", versus(r)]
        out.append(cells)
    return table(["decisions", "SAC median (s)", f"vs {against}", "DynSyn median (s)", f"vs {against}"], out)


def snapshot_medians(columns: dict[str, tuple[str, str]], snapshots: dict[str, int], within: int = 1000) -> str:
    """Policy snapshots' standing times (benchmarks/learning_curve.py's rows), median (range)
    over the evaluation seeds, a row per snapshot and a column per training. A snapshot is the
    one whose decisions lie within `within` of the row's; a training without one leaves the
    cell empty. columns: label -> (rows file, agent); snapshots: label -> decisions."""
    times: dict[str, dict[int, list[float]]] = {}
    for label, (name, agent) in columns.items():
        for r in read(name):
            if r["agent"] == agent:
                times.setdefault(label, {}).setdefault(int(r["decisions"]), []).append(num(r["standing_time"]))

    def cell(label, decisions):
        near = [d for d in times.get(label, {}) if abs(d - decisions) <= within]
        if not near:
            return ""
        v = times[label][near[0]]
        return f"{statistics.median(v):.3f} ({min(v):.3f}-{max(v):.3f})"

    return table(["decisions"] + list(columns),
                 [[label] + [cell(c, decisions) for c in columns] for label, decisions in snapshots.items()])


def snapshot_pairs(name: str, snapshots: dict[str, str], other: tuple[str, str, dict[str, str]],
                   reference: str = "baselines_dynsyn_sac_20seeds.csv") -> str:
    """One snapshot per agent (benchmarks/learning_curve.py's rows) against passive and against
    another training's snapshot, paired by evaluation seed: the mean difference with its 95 %
    t interval, seeds longer, Wilcoxon p. snapshots: agent -> decisions; other: (its label, its
    rows file, agent -> decisions)."""
    from scipy import stats

    def times(rows_file, agent, decisions):
        return {r["seed"]: num(r["standing_time"]) for r in read(rows_file)
                if r["agent"] == agent and r["decisions"] == decisions}

    def versus(a, b):
        d = [a[s] - b[s] for s in a if s in b]
        low, high = stats.t.interval(0.95, len(d) - 1, statistics.mean(d), stats.sem(d))
        return (f"{statistics.mean(d):+.3f} [{low:+.3f}, {high:+.3f}], {sum(x > 0 for x in d)} of {len(d)}, "
                f"p = {p_value(stats.wilcoxon(d).pvalue)}").replace("-", "−")

    passive = {r["seed"]: num(r["standing_time"]) for r in read(reference) if r["agent"] == "passive"}
    label, other_file, other_snapshots = other
    out = []
    for agent, decisions in snapshots.items():
        mine, theirs = times(name, agent, decisions), times(other_file, agent, other_snapshots[agent])
        v = list(mine.values())
        out.append([{"sac": "SAC", "dynsyn": "DynSyn"}[agent],
                    f"{statistics.median(v):.3f} ({min(v):.3f}-{max(v):.3f})", versus(mine, passive),
                    f"{versus(mine, theirs)} ({statistics.median(theirs.values()):.3f} s)"])
    return table(["agent", "median (range) (s)", f"against passive ({statistics.median(passive.values()):.3f} s)",
                  f"against {label}"], out)


def glutei(name: str) -> str:
    """The push curve's gluteal activation with − without the device (the rule push_curve's
    push_curve_glutei.csv as committed): quiet standing before the push, the response after it
    over all levels and at each level, paired by seed."""
    rows = []
    for r in read(name):
        if r["period"] == "before_push":
            label = "quiet standing (before the push)"
        else:
            label = "after the push, until any fall, all levels" if r["level"] == "all" else \
                f"after the push, {num(r['impulse']):.0f} N·s"
        pp = [100 * num(r[k]) for k in ("without", "with", "difference", "ci_low", "ci_high")]
        rows.append([label, r["pairs"], f"{pp[0]:.2f} %", f"{pp[1]:.2f} %", f"{pp[2]:+.2f} pp".replace("-", "−"),
                     f"{pp[3]:+.2f}, {pp[4]:+.2f}".replace("-", "−"), p_value(num(r["p_value"])),
                     f"{int(num(r['n_for_80_power'])):,}" if math.isfinite(num(r["n_for_80_power"])) else "–"])
    return table(["period", "pairs", "without", "with", "with − without", "95 % (bootstrap)", "Wilcoxon p",
                  "n for 80 % power"], rows)


def curve_levels_side_by_side(name: str, columns: dict[str, tuple[str, str]]) -> str:
    """A push curve's levels (the rule push_curve's <name>_levels.csv as committed), a row per
    impulse and a column per direction and device: how many of the level's trials stood; and,
    from <name>_trials.csv, per direction the (seed, level) pairs that only the device or only
    its absence stood, with the exact McNemar p. columns: label -> (direction, device)."""
    from hbc.analysis.statistics import exact_mcnemar
    rows = read(f"{name}_levels.csv")
    impulses = sorted({num(r["impulse"]) for r in rows})
    cell = {(r["direction"], r["device"], num(r["impulse"])): f"{r['stood']} of {r['trials']}" for r in rows}
    out = [[f"{x:g} N·s"] + [cell.get((d, dev, x), "") for d, dev in columns.values()] for x in impulses]
    stood = {(r["condition"], r["seed"]): r["outcome"] in ("stood", "quiet") for r in read(f"{name}_trials.csv")}
    pairs = []
    for direction, device in columns.values():
        if device == "none":
            pairs.append("")
            continue
        keys = [(c, s) for c, s in stood if c.startswith(f"curve_{device}_{direction}_")]
        both = [(stood[k], stood.get((k[0].replace(f"curve_{device}_", "curve_off_"), k[1]))) for k in keys]
        only_device = sum(a and b is False for a, b in both)
        only_none = sum(b and not a for a, b in both)
        pairs.append(f"{only_device} / {only_none} (McNemar p = {p_value(exact_mcnemar(only_device, only_none))})")
    return table(["impulse"] + list(columns), out + [["pairs device-only / none-only"] + pairs])


def foot_roll(files: dict[str, str]) -> str:
    """benchmarks/foot_roll.py's rows, a row per trial and foot: how far its support points moved
    after the settle time, and how much of that is the sole sliding on the floor, the foot
    tilting and turning, and the subtalar angle changing. files: the rows' label -> rows file."""
    out = []
    for label, name in files.items():
        for r in read(name):
            if r["label"] != label:
                continue
            seed = re.search(r"seed(\d+)", r["frames"])
            out.append([label, seed[1] if seed else r["frames"], r["foot"], value(num(r["point_move_max_mm"])),
                        value(num(r["sole_slide_max_mm"])), f"{value(num(r['foot_tilt_max_deg']))}°",
                        f"{value(num(r['foot_turn_max_deg']))}°", f"{value(num(r['subtalar_change_max_deg']))}°"])
    return table(["arm", "seed", "foot", "points moved, mm", "sole slid, mm", "tilted, largest", "turned, largest",
                  "subtalar change, largest"], out)


def sideways_arms(rows_file: str, sideways_file: str, roll_file: str, arms: dict[str, str]) -> str:
    """Arms run with frames: per arm (label -> quiet_standing.arm_of name; the frames' readings
    carry the label) its standing, the CoM's largest sideways offset over the feet
    (benchmarks/sideways_balance.py) paired by seed against the first arm (median difference,
    bootstrap interval, Wilcoxon p, as benchmarks/quiet_standing.py pairs), the load share of
    the more loaded foot, the settled slip paired the same way, and the feet's largest tilt
    (benchmarks/foot_roll.py, the more tilted foot)."""
    import numpy as np
    from quiet_standing import arm_of
    from quiet_standing import paired as paired_seeds

    def seed_of(reading):
        return int(re.search(r"seed(\d+)", reading["frames"])[1])

    trials = {label: {int(r["seed"]): r for r in read(rows_file) if arm_of(r) == arm} for label, arm in arms.items()}
    side = {label: {seed_of(r): r for r in read(sideways_file) if r["label"] == label} for label in arms}
    tilt = {}
    for r in read(roll_file):
        key = (r["label"], seed_of(r))
        tilt[key] = max(tilt.get(key, -math.inf), num(r["foot_tilt_max_deg"]))
    reference = next(iter(arms))
    mm = lambda x: value(x, 1000.0)  # noqa: E731

    def med(rows, column, fmt=value):
        x = [num(r[column]) for r in rows.values()]
        return f"{fmt(statistics.median(x))} ({fmt(min(x))}–{fmt(max(x))})"

    def versus(label, rows, column, fmt=value):
        if label == reference:
            return ""
        d = paired_seeds(rows[reference], rows[label], column, np.random.default_rng(0))
        return f"{fmt(d['median_diff'])} [{fmt(d['ci_low'])}, {fmt(d['ci_high'])}], p = {p_value(d['p'])}"

    out = []
    for label in arms:
        rows = trials[label]
        stood = sum(r["outcome"] in ("stood", "quiet") for r in rows.values())
        quiet = sum(r["outcome"] == "quiet" for r in rows.values())
        tilts = [tilt[(label, s)] for s in rows if (label, s) in tilt]
        out.append([label, f"{stood}/{len(rows)}", str(quiet), med(side[label], "lateral_offset_max_mm"),
                    versus(label, side, "lateral_offset_max_mm"), med(side[label], "lateral_offset_median_mm"),
                    med(side[label], "load_share_median", share), med(rows, "settled_foot_slip", mm),
                    versus(label, trials, "settled_foot_slip", mm),
                    f"{value(statistics.median(tilts))} ({value(min(tilts))}–{value(max(tilts))})" if tilts else "–"])
    return table(["arm", "stood", "quiet", "CoM sideways, largest, mm", f"paired vs {reference}",
                  "CoM sideways, median, mm", "load on the more loaded foot, share", "settled slip, mm",
                  f"paired vs {reference}", "foot tilt, largest, °"], out)


LEARNING_CURVE_STATS = "learning_curve_myofullbody_1M_ratio_80_4_stats.csv"
EXO_MECHANISMS = "exo_mechanisms_myofullbody_forward_20.5Ns_20seeds.csv"
MS_DEFAULTS_60S = "ms-human-700 defaults (0.6 s + 0.2 s terminal, 0.12 s execution, λ 3, 24 particles), 60 s"
MS_BEFORE_60S = "ms-human-700 defaults (24 particles, λ 0.1), 60 s"
MS_TERMS_60S = "ms-human-700, heading 30, stance 100 (MyoFullBody's terms), otherwise the defaults then"


# the arms of the feet and posture entries (docs/experiments/feet.md), as quiet_standing.arm_of names them
HELD = "hold subtalar_angle_r subtalar_angle_l"
ARM_C = "cone=elliptic impratio=100 feet_condim=4"
ARM_I = f"{ARM_C} cost.pelvis_tilt=1000 cost.imitation=100"
ARM_M = f"cost.pelvis_tilt=1000 cost.imitation=100 {HELD}"
ARM_N = f"cost.pelvis_tilt=1000 cost.imitation=100 cost.heading=100 {HELD}"
ARM_P = f"noslip_iterations=10 {ARM_M}"
ARM_Q = f"noslip_iterations=10 cost.pelvis_tilt=1000 cost.imitation=100 planner.rollout_noslip=false {HELD}"
ARM_R = f"{ARM_Q.removesuffix(HELD)}cost.foot_tilt=10000 {HELD}"
ARM_QP = ARM_Q.removesuffix(f" {HELD}")
ARM_QS = f"{ARM_QP} spread subtalar_angle_r=0.01 subtalar_angle_l=0.01"
ARM_QT = ARM_Q.replace("cost.pelvis_tilt=1000", "cost.pelvis_tilt=3000")

TABLES = {
    "feet_myofullbody_5s": lambda: contact_arms("contact_quiet_standing_myofullbody_5s_summary.csv", None, {
        "A": "defaults", "B": "cone=elliptic impratio=100", "C": "cone=elliptic impratio=100 feet_condim=4",
        "D": "cone=elliptic impratio=100 cost.imitation=30"}),
    "feet_ms-human-700_5s": lambda: contact_arms(
        "contact_quiet_standing_ms-human-700_5s_summary.csv", "contact_quiet_standing_ms-human-700_5s.csv",
        {"A": "defaults", "C": "cone=elliptic impratio=100 feet_condim=4"}),
    "posture_pelvis_tilt_myofullbody_5s": lambda: posture_arms(
        "posture_pelvis_tilt_myofullbody_5s_summary.csv", "posture_pelvis_tilt_myofullbody_5s.csv",
        {"C": "cone=elliptic impratio=100 feet_condim=4",
         "E": "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=300",
         "F": "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=3000"}),
    "posture_screen2_myofullbody_5s": lambda: posture_arms(
        "posture_screen2_myofullbody_5s_summary.csv",
        ("posture_pelvis_tilt_myofullbody_5s.csv", "posture_screen2_myofullbody_5s.csv"),
        {"C": "cone=elliptic impratio=100 feet_condim=4",
         "G": "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=1000",
         "H": "cone=elliptic impratio=100 feet_condim=4 controller.kp=6000"}),
    "posture_screen3_myofullbody_5s": lambda: posture_arms(
        "posture_screen3_myofullbody_5s_summary.csv", "posture_screen3_myofullbody_5s.csv",
        {"C": "cone=elliptic impratio=100 feet_condim=4",
         "I": "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=1000 cost.imitation=100",
         "J": "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=1000 cost.imitation=300"}),
    "claims_myofullbody_40pairs": lambda: claims("claims_myofullbody_40pairs.csv"),
    "claims_ms-human-700_20pairs": lambda: claims("claims_ms-human-700_20pairs.csv"),
    "claims_default_study_2026-12-14": lambda: claims("default_study_2026-12-14_claims.csv"),
    "long_standing_myofullbody_60s_horizons": lambda: long_standing("long_standing_myofullbody_60s.csv", {
        "the defaults then (0.6 s + terminal 0.2 s)": "the defaults then (0.6 s + terminal 0.2 s)",
        "0.8 s horizon, no terminal term": "planner.horizon=0.8 planner.terminal_time=0"}),
    "push_levels_forward_20seeds": lambda: push_levels("push_curve_myofullbody_forward_20seeds"),
    "push_levels_backward_high_10seeds": lambda: push_levels("push_curve_myofullbody_backward_high_10seeds"),
    "push_levels_defaults_forward_20seeds": lambda: push_levels("push_curve_myofullbody_defaults_forward_20seeds",
                                                                (13, 28)),
    "push_levels_ms-human-700_5seeds": lambda: push_levels("push_curve_ms-human-700_5seeds"),
    "perf_rollout_arms_and_particles": lambda: standing_arms({
        "moving arms (the model as it is), 12 particles": "perf_A_default.csv",
        "arms and hands welded, 12 particles": "perf_W1_welded_p12.csv",
        "arms welded, 10 particles": "perf_W3_welded_p10.csv",
        "arms welded, 8 particles": "perf_W2_welded_p8.csv",
        "arms welded, 5 ms rollout step (stopped after 5)": "perf_W4_welded_dt5_stopped.csv"}),
    "perf_shorter_horizons": lambda: standing_arms({
        "0.8 s (the default then)": "perf_W1_welded_p12.csv",
        "0.7 s (stopped after 13)": "perf_W6_welded_horizon07_stopped.csv",
        "0.6 s": "perf_W5_welded_horizon06.csv"}),
    "push_levels_default_study_2026-12-18": lambda: push_levels(
        "default_study_2026-12-18", levels_file="default_study_2026-12-18_curve_levels.csv"),
    "push_levels_defaults_left_20seeds": lambda: push_levels("push_curve_myofullbody_defaults_left_20seeds"),
    "push_levels_defaults_backward_20seeds": lambda: push_levels("push_curve_myofullbody_defaults_backward_20seeds"),
    "posture_imitation_myofullbody_60s_pilot": lambda: pilot_trials({
        "C": ("posture_imitation_myofullbody_60s_pilot.csv", "cone=elliptic impratio=100 feet_condim=4"),
        "I (`cost.pelvis_tilt=1000 cost.imitation=100`)": (
            "posture_imitation_myofullbody_60s_pilot.csv",
            "cone=elliptic impratio=100 feet_condim=4 cost.pelvis_tilt=1000 cost.imitation=100")}),
    "push_curves_defaults_three_directions": lambda: push_curves(
        "push_curve_myofullbody_defaults_{direction}_20seeds_trials.csv", ["forward", "left", "backward"],
        {"forward": (13, 28), "left": (15, 25), "backward": (22, 34)}),
    "training_seeds_arm_a": lambda: training_seeds("learned_baselines_4000_8_training_seeds.csv", {}),
    "training_seeds_arm_b": lambda: training_seeds("learned_baselines_4000_8_training_seeds_unhealthy_bonus100.csv",
                                                   {"B − A": "learned_baselines_4000_8_training_seeds.csv"}),
    "training_seeds_arm_c": lambda: training_seeds("learned_baselines_4000_8_training_seeds_ratio_80_4.csv",
                                                   {"C − A": "learned_baselines_4000_8_training_seeds.csv"}),
    "training_seeds_arm_d": lambda: training_seeds(
        "learned_baselines_4000_8_training_seeds_dynsyn_configuration.csv",
        {"D − C": "learned_baselines_4000_8_training_seeds_ratio_80_4.csv",
         "D − A": "learned_baselines_4000_8_training_seeds.csv"}),
    "baselines_myofullbody_20seeds": lambda: baseline_controllers("baselines_dynsyn_sac_20seeds.csv", {
        "hbc": "HBC (the defaults then)", "passive": "passive", "posture": "posture hold", "sac": "SAC",
        "dynsyn": "DynSyn"}),
    "drift_ms-human-700_60s_defaults": lambda: drift_trials("long_standing_terms_screens.csv", [
        (f"{seed}{label}", seed, settings) for seed in ("101", "102", "103", "104", "105", "106")
        for label, settings in ((", the defaults then", MS_DEFAULTS_60S), (", 0.8 s horizon, λ 0.1", MS_BEFORE_60S))
        if seed in ("101", "102") or settings == MS_DEFAULTS_60S]),
    "drift_ms-human-700_60s_terms_screen": lambda: drift_trials("long_standing_terms_screens.csv", [
        (f"{seed}{label}", seed, settings) for seed in ("101", "105", "102", "103")
        for label, settings in ((", with the terms", MS_TERMS_60S), (", defaults", MS_DEFAULTS_60S))]),
    "drift_ms-human-700_60s_terms_rest": lambda: drift_trials("long_standing_terms_screens.csv", [
        (f"{seed}{label}", seed, settings) for seed in ("104", "106")
        for label, settings in ((", with the terms", MS_TERMS_60S), (", defaults", MS_DEFAULTS_60S))]),
    "exo_mechanisms_variants": lambda: exo_variants(EXO_MECHANISMS, {
        "none": "none", "zero (q*_t planned, no torque)": "zero", "tuned (kd_t 20)": "tuned", "kd_t 5": "kd_t5",
        "kd_t 60": "kd_t60", "strong (every gain × 3)": "strong"}),
    "exo_mechanisms_pairs": lambda: exo_pairs(EXO_MECHANISMS, {
        "tuned − none": ("tuned", "none"), "zero − none (what planning q*_t costs)": ("zero", "none"),
        "zero − tuned (what the torque gives)": ("zero", "tuned"), "kd_t 5 − tuned": ("kd_t5", "tuned"),
        "kd_t 60 − tuned": ("kd_t60", "tuned"), "strong − tuned": ("strong", "tuned"),
        "kd_t 5 − none": ("kd_t5", "none")}),
    "exo_terms_variants": lambda: exo_variants(EXO_MECHANISMS, {
        "none": "none", "tuned (w 0.31)": "tuned", "tilt only (w 1)": "tilt_only", "joint only (w 0)": "joint_only"}),
    "exo_terms_pairs": lambda: exo_pairs(EXO_MECHANISMS, {
        "tilt only − tuned": ("tilt_only", "tuned"), "joint only − tuned": ("joint_only", "tuned"),
        "tilt only − none": ("tilt_only", "none"), "joint only − none": ("joint_only", "none"),
        "tilt only − zero torque": ("tilt_only", "zero"), "joint only − zero torque": ("joint_only", "zero"),
        "joint only − tilt only": ("joint_only", "tilt_only")}),
    "ms-human-700_push_settings_11seeds": lambda: paired_settings({
        "the old defaults": "perf_ms-human-700_moving_0.8s_push.csv",
        "welded arms, 0.8 s, 0.1 s, λ = 0.1 (the profile's defaults then)": "perf_ms-human-700_default_0.8s_push.csv",
        "welded, 0.6 s + 0.2 s, 0.12 s, λ = 3 (the candidate)": "perf_ms-human-700_h06_t02_e012_lam3_push.csv",
        "welded, 0.8 s, 0.1 s, λ = 0.1, 3.2 ms rollout step": "perf_ms-human-700_rollout_dt32_push.csv",
        "welded, 0.6 s + 0.2 s, 0.1 s, λ = 3 (stopped after 4 seeds)":
            "perf_ms-human-700_h06_t02_e01_lam3_push_4seeds.csv",
    }, range(1, 12)),
    "ms-human-700_push_settings_20seeds": lambda: paired_settings({
        "the old defaults": "perf_ms-human-700_moving_0.8s_push.csv",
        "welded, 0.8 s, 0.1 s, λ = 0.1 (the profile then)": "perf_ms-human-700_default_0.8s_push.csv",
        "welded, 0.6 s + 0.2 s, 0.12 s, λ = 3 (the candidate)": "perf_ms-human-700_h06_t02_e012_lam3_push.csv",
    }, range(1, 21), range(15, 21)),
    "default_study_2026-12-12": lambda: fall_summary("default_study_fall_summary.csv", {
        "healthy": "healthy", "injured": "injured (left rectus femoris × 0.3)", "pushed": "pushed (3 × 120 N, 0.2 s)",
        "exo_off": "exo_off (3 × 90 N)", "exo_on": "exo_on (the same pushes, tuned exoskeleton)"}),
    "default_study_2026-12-14": lambda: study_trials("default_study_2026-12-14_trials.csv", {
        "healthy": "healthy", "injured": "injured (left rectus femoris × 0.1)", "pushed": "pushed (3 × 120 N, 0.2 s)",
        "exo_off": "exo_off (3 × 90 N)", "exo_on": "exo_on (the same pushes, tuned exoskeleton)"}),
    "default_study_2026-12-15": lambda: study_trials("default_study_2026-12-15_trials.csv", {
        "healthy": "healthy", "injured": "injured (left RF × 0.1)", "pushed": "pushed (3 × 120 N)",
        "exo_off": "exo_off (3 × 90 N, random directions)", "exo_on": "exo_on (the same pushes, tuned device)"},
        ("2026-12-14 run, older defaults", "default_study_2026-12-14_trials.csv")),
    "default_study_2026-12-18": lambda: study_trials("default_study_2026-12-18_trials.csv", {
        "healthy": "healthy", "injured": "injured (left RF × 0.1)", "pushed": "pushed (3 × 120 N)",
        "exo_off": "exo_off (3 × 90 N)", "exo_on": "exo_on (the same pushes, tuned device)"},
        ("2026-12-15 run", "default_study_2026-12-15_trials.csv")),
    "learning_curve_1M_ratio_snapshots": lambda: learning_curve(LEARNING_CURVE_STATS, {
        f"{k}00k": (sac, dynsyn) for k, sac, dynsyn in (
            (1, "100080", "100000"), (2, "200000", "200080"), (3, "300000", "300000"), (4, "400080", "400000"),
            (5, "500080", "500080"), (6, "600000", "600080"), (7, "700000", "700000"), (8, "800000", "800080"),
            (9, "900000", "900080"))}),
    "learning_curve_1M_ratio_final": lambda: learning_curve(LEARNING_CURVE_STATS, {
        "800k": ("800000", "800080"), "900k": ("900000", "900080"), "10⁶ (final)": ("1000000", "1000000"),
        "pooled 600k-10⁶": ("pooled 600000-1000000 (5 snapshots)", "pooled 600080-1000000 (5 snapshots)")}),
    "learning_curve_episode_ends": lambda: snapshot_medians({
        "SAC `body_touch`": ("learning_curve_myofullbody_1M.csv", "sac"),
        "SAC `unhealthy`": ("learning_curve_myofullbody_1M_unhealthy.csv", "sac"),
        "DynSyn `body_touch`": ("learning_curve_myofullbody_1M.csv", "dynsyn"),
        "DynSyn `unhealthy`": ("learning_curve_myofullbody_1M_unhealthy.csv", "dynsyn")},
        {"10,008 (8 gradient steps: learning starts at 10,000)": 10008, "20,000": 20000, "30,000": 30000,
         "40,000": 40000, "50,000": 50000, "60,000": 60000}, within=400),
    "learning_curve_ratio_at_100k": lambda: snapshot_pairs(
        "learning_curve_myofullbody_1M_ratio_80_4.csv", {"sac": "100080", "dynsyn": "100000"},
        ("1 a decision at 100,000", "learning_curve_myofullbody_1M.csv", {"sac": "100099", "dynsyn": "100045"})),
    "posture_held_feet_myofullbody_60s_pilot": lambda: pilot_trials({
        "I": ("posture_imitation_myofullbody_60s_pilot.csv", ARM_I),
        "M (I, subtalar held)": ("posture_held_feet_myofullbody_60s_pilot.csv", ARM_M),
        "N (M, `cost.heading=100`)": ("posture_held_feet_myofullbody_60s_pilot.csv", ARM_N)},
        seeds={"101"}),
    "push_curve_forward_glutei": lambda: glutei("push_curve_myofullbody_forward_20seeds_glutei.csv"),
    "push_curve_sides_levels": lambda: curve_levels_side_by_side("push_curve_myofullbody_sides_10seeds", {
        "backward, no device": ("backward", "none"), "backward, device": ("backward", "fixed"),
        "left, no device": ("left", "none"), "left, device": ("left", "fixed")}),
    "posture_held_feet_myofullbody_5s": lambda: posture_arms(
        "posture_held_feet_myofullbody_5s_summary.csv",
        ("posture_screen3_myofullbody_5s.csv", "posture_held_feet_myofullbody_5s.csv"),
        {"I": ARM_I, "C": ARM_C, "M (I, subtalar held)": ARM_M, "N (M, `cost.heading=100`)": ARM_N},
        slip_paired=True),
    "foot_roll_myofullbody_60s_pilots": lambda: foot_roll({
        "M": "foot_roll_held_feet_myofullbody_60s_pilot.csv", "N": "foot_roll_held_feet_myofullbody_60s_pilot.csv",
        "P": "foot_roll_noslip_myofullbody_60s_pilot.csv", "Q": "foot_roll_noslip_myofullbody_60s_pilot.csv"}),
    "posture_noslip_myofullbody_60s_pilot": lambda: pilot_trials({
        "M (seed 101)": ("posture_held_feet_myofullbody_60s_pilot.csv", ARM_M),
        "P (M, noslip 10)": ("posture_noslip_myofullbody_60s_pilot.csv", ARM_P),
        "Q (P, not in the rollouts)": ("posture_noslip_myofullbody_60s_pilot.csv", ARM_Q)}),
    "posture_foot_tilt_myofullbody_60s_pilot": lambda: pilot_trials({
        "P": ("posture_noslip_myofullbody_60s_pilot.csv", ARM_P),
        "Q": ("posture_noslip_myofullbody_60s_pilot.csv", ARM_Q),
        "R (Q, foot tilt 10000)": ("posture_foot_tilt_myofullbody_60s_pilot.csv", ARM_R)},
        seeds={"101", "102"}),
    "noslip_crouched_myofullbody_60s": lambda: pilot_trials({
        "C": ("posture_contact_c_myofullbody_60s.csv", ARM_C),
        "Cn (C, noslip 10 in the trial)": ("noslip_crouched_myofullbody_60s.csv",
                                           "noslip_iterations=10 planner.rollout_noslip=false"),
        "P (held feet, posture terms, noslip 10)": ("posture_noslip_myofullbody_60s_pilot.csv", ARM_P)},
        seeds={"101", "102", "103", "104"}),
    "foot_roll_noslip_crouched_myofullbody_60s": lambda: foot_roll({
        "Cn": "foot_roll_noslip_crouched_myofullbody_60s.csv", "P": "foot_roll_noslip_myofullbody_60s_pilot.csv"}),
    "posture_contact_c_myofullbody_60s": lambda: pilot_trials({
        "C": ("posture_contact_c_myofullbody_60s.csv", ARM_C)}),
    "posture_held_feet_myofullbody_60s": lambda: paired_settings(
        {"C": "posture_contact_c_myofullbody_60s.csv", "Q": ("posture_held_feet_myofullbody_60s.csv", ARM_Q),
         "Qt": ("posture_held_feet_myofullbody_60s.csv", ARM_QT)},
        range(101, 121)),
    "posture_held_feet_myofullbody_60s_trials": lambda: pilot_trials({
        "Q": ("posture_held_feet_myofullbody_60s.csv", ARM_Q)}),
    "posture_held_feet_qt_myofullbody_60s_trials": lambda: pilot_trials({
        "Qt": ("posture_held_feet_myofullbody_60s.csv", ARM_QT)}),
    "posture_pelvis_tilt_held_myofullbody_5s": lambda: posture_arms(
        "posture_pelvis_tilt_held_myofullbody_5s_summary.csv",
        ("posture_sideways_myofullbody_5s.csv", "posture_pelvis_tilt_held_myofullbody_5s.csv"),
        {"Q": ARM_Q, "Qt": ARM_QT}, slip_paired=True, more=True),
    "sideways_balance_myofullbody_5s": lambda: sideways_arms(
        "posture_sideways_myofullbody_5s.csv", "sideways_balance_myofullbody_5s.csv",
        "foot_roll_sideways_myofullbody_5s.csv",
        {"Q": ARM_Q, "Qp": ARM_QP, "Qs": ARM_QS}),
    "posture_ms-human-700_5s": lambda: posture_arms(
        "posture_ms-human-700_5s_summary.csv",
        ("contact_quiet_standing_ms-human-700_5s.csv", "posture_ms-human-700_5s.csv"),
        {"C": ARM_C, "Qm": ARM_Q},
        slip_paired=True, more=True),
    "posture_noslip_myofullbody_5s": lambda: posture_arms(
        "posture_noslip_myofullbody_5s_summary.csv",
        ("posture_held_feet_myofullbody_5s.csv", "posture_noslip_myofullbody_5s.csv"),
        {"M": ARM_M, "Q": ARM_Q},
        slip_paired=True),
}


def render(text: str, where: str) -> tuple[str, list[str]]:
    """The text with its generated tables rewritten, and the names of those that changed."""
    changed = []

    def one(match):
        name = match["name"]
        if name not in TABLES:
            raise SystemExit(f"{where}: no table spec {name!r} in docs/experiments/tables.py")
        body = TABLES[name]()
        if body != match["body"]:
            changed.append(name)
        return match.group(0).replace(match["body"], body, 1) if match["body"] else \
            match.group(0).replace("-->\n", "-->\n" + body, 1)

    return MARKER.sub(one, text), changed


def main(argv: list[str]) -> int:
    check = "--check" in argv
    stale, used = [], set()
    for path in sorted(HERE.glob("*.md")):
        text = path.read_text()
        used |= {m["name"] for m in MARKER.finditer(text)}
        new, changed = render(text, path.name)
        if changed:
            stale += [f"{path.name}: {name}" for name in changed]
            if not check:
                path.write_text(new)
    unused = sorted(set(TABLES) - used)
    if unused:
        print(f"table specs no entry shows: {', '.join(unused)}", file=sys.stderr)
        return 1
    if check and stale:
        print("stale tables (rewrite them: python docs/experiments/tables.py): " + "; ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
