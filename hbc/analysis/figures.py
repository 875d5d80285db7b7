"""The study's figures (matplotlib, no screen needed). Each is written as PNG and PDF."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from hbc.analysis.push_curve import curve
from hbc.records.tables import atomic_write  # noqa: E402

CONDITION_COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def save(fig, *paths: str | Path) -> None:
    for path in paths:
        fmt = Path(path).suffix.lstrip(".")
        atomic_write(path, lambda tmp, fmt=fmt: fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight"))
    plt.close(fig)


def _polygon(ax, hull_mm, **kw):
    if len(hull_mm) >= 2:
        closed = np.vstack([hull_mm, hull_mm[:1]])
        ax.plot(closed[:, 1], closed[:, 0], **kw)


def _body_axes(ax):
    ax.set_xlabel("mediolateral (mm, left +)")
    ax.set_ylabel("anteroposterior (mm, anterior +)")
    ax.set_aspect("equal", adjustable="datalim")


def com_trajectories(paths: list[dict]):
    """paths: dicts with label, time (n,), com (n, 2) in mm body frame, polygon (k, 2) mm."""
    if not paths:
        fig, ax = plt.subplots(figsize=(4, 3))
        ax.text(0.5, 0.5, "no trials", ha="center", va="center")
        ax.axis("off")
        return fig
    fig, axes = plt.subplots(1, len(paths), figsize=(4.2 * len(paths), 4.4), squeeze=False)
    for ax, p in zip(axes[0], paths):
        _polygon(ax, p["polygon"], color="k", lw=1, label="initial support polygon")
        sc = ax.scatter(p["com"][:, 1], p["com"][:, 0], c=p["time"], s=2, cmap="viridis")
        ax.set_title(p["label"], fontsize=8)
        _body_axes(ax)
    fig.colorbar(sc, ax=axes[0].tolist(), label="time (s)", shrink=0.8)
    axes[0][0].legend(loc="lower left", fontsize=7)
    return fig


def balance_regions(regions: dict[str, dict], reference: str, mass: float):
    """regions: condition -> highest_density_region() of CoM in mm (AP, ML)."""
    names = list(regions)
    fig, axes = plt.subplots(1, max(1, len(names)), figsize=(4.2 * max(1, len(names)), 4.2), squeeze=False)
    ref = regions.get(reference)
    for ax, name in zip(axes[0], names):
        r = regions[name]
        ap, ml = r["edges"]
        density = r["density"]
        # rasterized: as vector cells the density grid makes the PDF slow to write and to open
        ax.pcolormesh(ml, ap, np.where(density > 1e-6 * density.max(), density, np.nan), cmap="Blues",
                      shading="flat", rasterized=True)
        _contour(ax, r, color="k", ls="-", label=f"{name}: {mass:.0%} region")
        if ref is not None and name != reference:
            _contour(ax, ref, color="red", ls="--", label=f"{reference}: {mass:.0%} region")
        ax.set_title(f"{name}: area {r['area'] * 1e-2:.2f} cm²", fontsize=9)
        _body_axes(ax)
        ax.legend(loc="lower left", fontsize=7)
    return fig


def _contour(ax, region, **kw):
    ap, ml = region["edges"]
    cap, cml = 0.5 * (ap[:-1] + ap[1:]), 0.5 * (ml[:-1] + ml[1:])
    label = kw.pop("label")
    ax.contour(cml, cap, region["mask"].astype(float), levels=[0.5], colors=kw["color"], linestyles=kw["ls"])
    ax.plot([], [], color=kw["color"], ls=kw["ls"], label=label)


CAUSE_MARKERS = {"quiet": "o", "pushed": "^"}


def contact_sites(parts: dict[str, dict[str, int]], positions: list[dict], clinical: list[dict], regions: list[str]):
    """parts: cause of the fall (quiet, pushed) -> region -> count; positions: dicts with
    perturbation, part, ap, ml (mm)."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    x = np.arange(len(regions))
    width = 0.8 / max(1, len(parts))
    for i, (cause, counts) in enumerate(parts.items()):
        total = max(1, sum(counts.values()))
        bars = axes[0].bar(x + i * width, [counts.get(r, 0) / total for r in regions], width,
                           color=CONDITION_COLOURS[i % 6], label=f"{cause} falls (n={sum(counts.values())})")
        axes[0].bar_label(bars, labels=[str(counts.get(r, 0)) if counts.get(r, 0) else "" for r in regions],
                          fontsize=6)
    axes[0].set_xticks(x + width * (len(parts) - 1) / 2, regions, rotation=45, ha="right")
    axes[0].set_ylabel("share of simulated falls (count on bars)")
    axes[0].set_title("simulated: body part at the contact event, by cause", fontsize=9)
    if parts:
        axes[0].legend(fontsize=7)
    else:
        axes[0].text(0.5, 0.5, "no falls", ha="center", va="center", transform=axes[0].transAxes)
    for i, part in enumerate(regions):
        pts = [p for p in positions if p["part"] == part]
        for cause, marker in CAUSE_MARKERS.items():
            these = [p for p in pts if p["perturbation"] == cause]
            if these:
                axes[1].scatter([p["ml"] for p in these], [p["ap"] for p in these], s=14, marker=marker,
                                label=f"{part} ({cause})", color=plt.cm.tab10(i % 10))
    axes[1].axhline(0, color="0.8", lw=0.5)
    axes[1].axvline(0, color="0.8", lw=0.5)
    axes[1].set_title("contact positions from the initial support centroid", fontsize=9)
    _body_axes(axes[1])
    if positions:
        axes[1].legend(fontsize=7)
    else:
        axes[1].text(0.5, 0.5, "no falls", ha="center", va="center", transform=axes[1].transAxes)
    labels = [f"{c['body_region']}\n({c['source'].split(',')[0]})" for c in clinical]
    axes[2].barh(np.arange(len(clinical)), [c["value"] for c in clinical], color="0.5")
    axes[2].set_yticks(np.arange(len(clinical)), labels, fontsize=7)
    axes[2].invert_yaxis()
    axes[2].set_xlabel("probability of impact")
    axes[2].set_title("clinical: impact sites in real falls (Komisar 2022)", fontsize=9)
    fig.tight_layout()
    return fig


def muscle_forces(table: list[dict], muscle: str):
    """table rows: condition, side, trial_id, mean_force (N). Box plots per side and condition."""
    conds = list(dict.fromkeys(r["condition"] for r in table))
    fig, ax = plt.subplots(figsize=(5, 4))
    for j, side in enumerate(("left", "right")):
        for i, c in enumerate(conds):
            vals = [r["mean_force"] for r in table if r["condition"] == c and r["side"] == side]
            pos = j * (len(conds) + 1) + i
            if vals:
                ax.boxplot([vals], positions=[pos], widths=0.7, patch_artist=True,
                           boxprops={"facecolor": CONDITION_COLOURS[i % 6], "alpha": 0.6})
                ax.scatter(np.full(len(vals), pos), vals, s=8, color="k", zorder=3)
    ax.set_xticks([j * (len(conds) + 1) + (len(conds) - 1) / 2 for j in range(2)], ["left", "right"])
    for i, c in enumerate(conds):
        ax.plot([], [], color=CONDITION_COLOURS[i % 6], lw=6, alpha=0.6, label=c)
    ax.legend(fontsize=8)
    ax.set_ylabel(f"{muscle.replace('_', ' ')} force during standing (N)")
    ax.set_xlim(-1, 2 * (len(conds) + 1) - 1)
    return fig


def emg(simulated: list[dict], reference: list[dict], muscles: list[str]):
    """simulated rows: condition, muscle, rms_activation_pct, share_pct; reference: published rows."""
    conds = list(dict.fromkeys(r["condition"] for r in simulated))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    x = np.arange(len(muscles))
    width = 0.8 / max(1, len(conds) + 1)
    for i, c in enumerate(conds):
        vals = {r["muscle"]: r for r in simulated if r["condition"] == c}
        axes[0].bar(x + i * width, [vals[m]["rms_activation_pct"] if m in vals else np.nan for m in muscles],
                    width, color=CONDITION_COLOURS[i % 6], label=f"simulated, {c}")
        axes[1].bar(x + i * width, [vals[m]["share_pct"] if m in vals else np.nan for m in muscles],
                    width, color=CONDITION_COLOURS[i % 6], label=f"simulated, {c}")
    markers = {"activation_upper_bound": ("v", "quiet standing, upper bound"),
               "activation": ("^", "at a limit of balance")}
    for q, (mk, label) in markers.items():
        rows = [r for r in reference if r["quantity"] == q and r["muscle"] in muscles]
        if rows:
            axes[0].scatter([muscles.index(r["muscle"]) + len(conds) * width for r in rows],
                            [r["value"] for r in rows], marker=mk, color="k", zorder=3,
                            label=f"published: {label}")
    shares = [r for r in reference if r["quantity"] == "share_of_summed_emg" and r["muscle"] in muscles]
    if shares:
        axes[1].bar([muscles.index(r["muscle"]) + len(conds) * width for r in shares], [r["value"] for r in shares],
                    width, color="0.6", yerr=[r["sd"] or 0 for r in shares], label="published (Donath 2015)")
    for ax, ylabel in zip(axes, ("RMS activation (% of maximum; %MVC)", "share of summed activity (%)")):
        ax.set_xticks(x + width * len(conds) / 2, [m.replace("_", "\n") for m in muscles], fontsize=8)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    axes[0].set_title("simulated activation against published quiet-standing EMG", fontsize=9)
    axes[1].set_title("distribution of activity over the lower-leg muscles", fontsize=9)
    fig.tight_layout()
    return fig


def bo_history(rows: list[dict]):
    fig, ax = plt.subplots(figsize=(5, 3.6))
    it = [r["iteration"] + 1 for r in rows]
    ax.plot(it, [r["best_so_far"] for r in rows], "-", color="k", label="best so far")
    labels = {"given": "reference gains", "initial": "quasi-random start", "ei": "log-EI step"}
    for phase, marker in (("given", "D"), ("initial", "s"), ("ei", "o")):
        pts = [(r["iteration"] + 1, r["objective"]) for r in rows if r["phase"] == phase]
        if pts:
            ax.scatter(*zip(*pts), marker=marker, s=18, label=labels[phase])
    for r in rows:
        if r["phase"] == "given":
            ax.axhline(r["objective"], color="0.5", lw=0.8, ls="--")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("iteration")
    ax.set_ylabel("objective: −cumulative cost (mean of trials)")
    ax.legend(fontsize=8)
    return fig


def push_success(rows: list[dict], pairs: list[dict], paired: dict):
    """Left: success rate per condition (rows: condition, trials, stood, rate, ci_low,
    ci_high). Right: each seed's standing time without against with the exoskeleton
    (pairs: the rows given to analysis.paired_outcomes, paired: what it returned)."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8, 3.8))
    x = np.arange(len(rows))
    rate = np.array([r["rate"] for r in rows])
    err = np.array([[r["rate"] - r["ci_low"], r["ci_high"] - r["rate"]] for r in rows]).T
    ax.bar(x, 100 * rate, color=[CONDITION_COLOURS[i % 6] for i in range(len(rows))], alpha=0.8)
    ax.errorbar(x, 100 * rate, yerr=100 * err, fmt="none", color="k", capsize=4)
    ax.set_xticks(x, [f"{r['condition']}\n{r['stood']}/{r['trials']}" for r in rows])
    ax.set_ylabel("stood through the pushes (%), 95 % Wilson CI")
    ax.set_ylim(0, 105)
    off = np.array([r["standing_without"] for r in pairs], float)
    on = np.array([r["standing_with"] for r in pairs], float)
    top = max([1.0, *off, *on]) * 1.05
    bx.plot([0, top], [0, top], color="0.6", lw=0.8, ls="--")
    bx.scatter(off, on, s=18, color=CONDITION_COLOURS[1], zorder=3)
    bx.set_xlim(0, top)
    bx.set_ylim(0, top)
    bx.set_aspect("equal")
    bx.set_xlabel("standing time without (s)")
    bx.set_ylabel("with the exoskeleton (s)")
    bx.set_title(f"{paired['pairs']} seeds: stood only with {paired['only_with']}, only without "
                 f"{paired['only_without']}\nMcNemar p = {paired['mcnemar_p']:.2g}; gain "
                 f"{paired['standing_gain_mean']:+.2f} s [{paired['standing_gain_low']:+.2f}, "
                 f"{paired['standing_gain_high']:+.2f}]", fontsize=8)
    fig.tight_layout()
    return fig


def push_curves(rates: list[dict], fits: list[dict]):
    """One panel per push direction: the share that stood at each level (Wilson 95 % bars)
    against the impulse, per device, with the fitted logistic curve and its 50 % threshold
    (rates: push_curve.level_rates rows; fits: push_curve.fit_curves rows)."""
    directions = sorted({r["direction"] for r in rates})
    fig, axes = plt.subplots(1, len(directions), figsize=(4.2 * len(directions), 3.6), squeeze=False)
    label = {"none": "no device", "optimised": "exoskeleton (tuned)", "fixed": "exoskeleton (given gains)"}
    for ax, direction in zip(axes[0], directions):
        here = [r for r in rates if r["direction"] == direction]
        span = np.linspace(0, 1.1 * max(r["impulse"] for r in here), 200)
        for i, device in enumerate(sorted({r["device"] for r in here})):
            rs = [r for r in here if r["device"] == device]
            x = np.array([r["impulse"] for r in rs]) * (1 + 0.01 * (i - 0.5))  # side by side
            rate = np.array([r["rate"] for r in rs])
            # at a rate of 0 or 1 the Wilson bound can sit 1e-17 on the wrong side of it
            err = np.maximum(np.array([[r["rate"] - r["ci_low"], r["ci_high"] - r["rate"]] for r in rs]).T, 0.0)
            colour = CONDITION_COLOURS[i % 6]
            ax.errorbar(x, 100 * rate, yerr=100 * err, fmt="o", color=colour, capsize=3, label=label[device])
            fit = [f for f in fits if f["direction"] == direction and f["device"] == device]
            if fit and np.isfinite(fit[0]["threshold"]):
                ax.plot(span, 100 * curve(fit[0], span), color=colour, lw=1.2)
                ax.axvline(fit[0]["threshold"], color=colour, lw=0.8, ls=":")
        shift = [f for f in fits if f["direction"] == direction and f["device"] == "shift"]
        title = direction
        if shift and np.isfinite(shift[0]["threshold"]):
            s = shift[0]
            title += (f"\nthreshold shift {s['threshold']:+.1f} N·s [{s['ci_low']:+.1f}, {s['ci_high']:+.1f}], "
                      f"Wald p = {s['p_value']:.2g}" + (", common slope" if s.get("fit") == "common slope" else "")
                      + f"\ndevice terms (slope and shift): likelihood-ratio p = {s['device_terms_p_value']:.2g}")
        ax.set_title(title, fontsize=8)
        ax.set_xlabel("push impulse (N·s)")
        ax.set_ylim(-5, 105)
    axes[0][0].set_ylabel("stood (%), 95 % Wilson CI")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def muscle_activation_bars(table: list[dict], conditions: list[str], muscles: list[str]):
    """table rows: condition, trial_id, name (muscle group), mean activation. Mean ± SE over trials."""
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    x = np.arange(len(muscles))
    width = 0.8 / max(1, len(conditions))
    for i, c in enumerate(conditions):
        means, ses = [], []
        for m in muscles:
            v = np.array([r["mean"] for r in table if r["condition"] == c and r["name"] == m])
            means.append(100 * v.mean() if len(v) else np.nan)
            ses.append(100 * v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0)
        ax.bar(x + i * width, means, width, yerr=ses, capsize=3, color=CONDITION_COLOURS[i % 6], label=c)
    ax.set_xticks(x + width * (len(conditions) - 1) / 2, [m.replace("_", " ") for m in muscles])
    ax.set_ylabel("mean activation before any fall (%)")
    ax.legend(fontsize=8)
    return fig


def standing_durations(rows: list[dict], controllers: list[str], limit: float):
    """rows: controller, standing_time (s) per trial; box and points per controller."""
    fig, ax = plt.subplots(figsize=(1.2 + 1.1 * len(controllers), 3.4))
    rng = np.random.default_rng(0)  # horizontal jitter of the points only
    for i, c in enumerate(controllers):
        t = np.array([r["standing_time"] for r in rows if r["controller"] == c], float)
        if len(t):
            ax.boxplot([t], positions=[i], widths=0.5, showfliers=False)
            ax.scatter(i + rng.uniform(-0.12, 0.12, len(t)), t, s=14, color=CONDITION_COLOURS[i % 6], zorder=3)
    ax.axhline(limit, color="0.6", lw=0.8, ls="--")
    ax.set_xticks(range(len(controllers)), controllers)
    ax.set_ylabel(f"standing duration (s, trials end at {limit:g} s)")
    ax.set_ylim(0, limit * 1.05)
    return fig


def training_curve(curves: dict[str, list[dict]]):
    """The learned baselines' episodes (agent -> rows): return and length against training steps."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(7, 2.8))
    for agent, rows in curves.items():
        steps = [r["timesteps"] for r in rows]
        a.plot(steps, [r["return"] for r in rows], lw=0.8, label=agent)
        b.plot(steps, [r["seconds"] for r in rows], lw=0.8, label=agent)
    a.set_xlabel("training steps")
    a.set_ylabel("episode return (bonus − cost)")
    b.set_xlabel("training steps")
    b.set_ylabel("episode length (s)")
    b.legend(fontsize=7)
    fig.tight_layout()
    return fig


def learning_curve(curve: list[dict], differences: list[dict], references: dict[str, float], against: str):
    """A learned baseline's snapshots (curve: agent, decisions, seed, standing_time), left: the
    median standing time over the evaluation seeds with its interquartile band, and the
    reference controllers' medians (references: name -> median; those far above the curve are
    named at the top instead of drawn); right: each snapshot's mean paired difference from
    `against` with its interval (differences: learning_curve_stats.py's rows), filled where
    Wilcoxon's p < 0.05. The agents' differences are spread by 1 % of the budget a step so that
    every interval shows."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.2))
    top = 2.0 * max(float(r["standing_time"]) for r in curve)
    shift = 0.01 * max(int(r["decisions"]) for r in curve)
    agents = sorted({r["agent"] for r in curve}, reverse=True)
    for i, agent in enumerate(agents):
        colour = CONDITION_COLOURS[i % 6]
        budgets = sorted({int(r["decisions"]) for r in curve if r["agent"] == agent})
        times = [np.array([float(r["standing_time"]) for r in curve
                           if r["agent"] == agent and int(r["decisions"]) == d]) for d in budgets]
        q1, median, q3 = np.array([np.percentile(t, [25, 50, 75]) for t in times]).T
        a.fill_between(budgets, q1, q3, color=colour, alpha=0.2, lw=0)
        a.plot(budgets, median, "o-", color=colour, ms=3, label=f"{agent} (n = {min(map(len, times))} seeds)")
        rows = sorted((r for r in differences if r["agent"] == agent and r["compared"] == against
                       and str(r["decisions"]).isdigit()), key=lambda r: int(r["decisions"]))
        x = np.array([int(r["decisions"]) for r in rows]) + (i - (len(agents) - 1) / 2) * shift
        effect = np.array([float(r["effect"]) for r in rows])
        low, high = np.array([float(r["ci_low"]) for r in rows]), np.array([float(r["ci_high"]) for r in rows])
        b.errorbar(x, effect, yerr=[effect - low, high - effect], color=colour, lw=0.8, capsize=2, ls="none")
        resolved = np.array([float(r["p_value"]) < 0.05 for r in rows], bool)
        b.plot(x[resolved], effect[resolved], "o", color=colour, ms=4, label=agent)
        b.plot(x[~resolved], effect[~resolved], "o", mfc="white", color=colour, ms=4)
    off_scale = []
    for j, (name, median) in enumerate(references.items()):
        if median > top:
            off_scale.append(f"{name} median {median:.3g} s")
        else:
            a.axhline(median, color="0.4", lw=0.8, ls=("--", ":", "-.")[j % 3], label=f"{name} (median)")
    if off_scale:
        a.set_title("off scale: " + ", ".join(off_scale), fontsize=7)
    a.set_xlabel("training decisions")
    a.set_ylabel("standing time (s): median, quartiles")
    a.set_ylim(bottom=0)
    a.legend(fontsize=6)
    b.axhline(0, color="0.4", lw=0.8)
    b.set_xlabel("training decisions")
    b.set_ylabel(f"difference from {against} (s)")
    b.set_title("paired by seed: mean, 95 % interval; filled: Wilcoxon p < 0.05", fontsize=7)
    b.legend(fontsize=6)
    fig.tight_layout()
    return fig


def stabilograms(examples: list[dict]):
    """One row per condition's representative trial (posturography.representative): the centre
    of pressure and the CoM in AP and in ML against time, and the statokinesigram (ML against
    AP), with the trial's sway measures beside it. examples: condition, trial_id, time (n,),
    cop (n, 2), com (n, 2) in mm from their means (AP, ML), and measures (its posturography
    row); a condition without a standing stretch has time of length 0."""
    rows = max(1, len(examples))
    fig, axes = plt.subplots(rows, 4, figsize=(13, 2.6 * rows), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 3, 2, 2]})
    for ax_row, ex in zip(axes, examples):
        t_ax, ml_ax, sk_ax, text_ax = ax_row
        text_ax.axis("off")
        if not len(ex["time"]):
            for ax in (t_ax, ml_ax, sk_ax):
                ax.axis("off")
            text_ax.text(0, 0.5, f"{ex['condition']}: no standing stretch", fontsize=8, va="center")
            continue
        for series, colour, name in ((ex["cop"], "#1f77b4", "CoP"), (ex["com"], "#d62728", "CoM")):
            t_ax.plot(ex["time"], series[:, 0], color=colour, lw=0.8, label=name)
            ml_ax.plot(ex["time"], series[:, 1], color=colour, lw=0.8, label=name)
            sk_ax.plot(series[:, 1], series[:, 0], color=colour, lw=0.6, label=name)
        t_ax.set_ylabel(f"{ex['condition']}\nAP (mm, anterior +)", fontsize=8)
        ml_ax.set_ylabel("ML (mm, left +)", fontsize=8)
        sk_ax.set_xlabel("ML (mm)", fontsize=8)
        sk_ax.set_ylabel("AP (mm)", fontsize=8)
        sk_ax.set_aspect("equal", adjustable="datalim")
        m = ex["measures"]
        lines = [ex["trial_id"], f"{m['seconds']:.2f} s standing"]
        for signal in ("cop", "com"):
            lines.append(f"{signal.upper()}: RMS AP {m[f'{signal}_rms_ap']:.1f}, ML {m[f'{signal}_rms_ml']:.1f} mm")
            lines.append(f"  velocity {m[f'{signal}_mean_velocity']:.1f} mm/s, "
                         f"ellipse {m[f'{signal}_ellipse_area']:.0f} mm², {m[f'{signal}_mean_frequency']:.2f} Hz")
        text_ax.text(0, 0.5, "\n".join(lines), fontsize=7, va="center", family="monospace")
    axes[0][0].legend(fontsize=7, loc="upper right")
    for ax in axes[-1][:2]:
        ax.set_xlabel("time (s)", fontsize=8)
    fig.tight_layout()
    return fig
