"""Study statistics from the records: body-frame CoM, balance region, muscle activity."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from hbc.model import support
from hbc.model.profile import CLINICAL_REGION
from hbc.records import database, muscle_means
from hbc.records.tables import STOOD


def body_axes(forward) -> tuple[np.ndarray, np.ndarray]:
    """Unit anterior and left directions on the ground for a body facing `forward`."""
    f = np.asarray(forward, float)[:2]
    f = f / np.linalg.norm(f)
    return f, np.array([-f[1], f[0]])


def start_polygon(support_points_flat) -> np.ndarray:
    """The initial support polygon (hull of the starting heel and toe positions), (k, 2)."""
    pts = np.asarray(support_points_flat, float).reshape(-1, 3)[:, :2]
    return support.convex_hull(pts)


def to_body_frame(xy: np.ndarray, origin: np.ndarray, forward) -> np.ndarray:
    """World ground positions -> (AP, ML) metres from origin, anterior and left positive."""
    ap, ml = body_axes(forward)
    d = np.asarray(xy, float) - np.asarray(origin, float)
    return np.stack([d @ ap, d @ ml], axis=-1)


def _gaussian_kernel(sigma_bins: float) -> np.ndarray:
    """The balance region's smoothing kernel, normalised, to 3 sigma either side."""
    r = int(np.ceil(3 * sigma_bins))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma_bins) ** 2)
    return k / k.sum()


def _smooth(counts: np.ndarray, sigma_bins: float) -> np.ndarray:
    if sigma_bins <= 0:
        return counts.astype(float)
    k = _gaussian_kernel(sigma_bins)
    out = np.apply_along_axis(np.convolve, 0, counts.astype(float), k, mode="same")
    return np.apply_along_axis(np.convolve, 1, out, k, mode="same")


def grid_edges(points: np.ndarray, bin_size: float, smooth_bins: float = 1.0) -> list[np.ndarray]:
    """The balance region's grid over these points: cells on multiples of bin_size, padded
    beyond the points by more than the smoothing kernel reaches, so that a grid over more
    points holds the same cells and gives the same region."""
    pad = (int(np.ceil(3 * smooth_bins)) + 1) * bin_size
    lo = np.floor(points.min(axis=0) / bin_size) * bin_size - pad
    hi = np.ceil(points.max(axis=0) / bin_size) * bin_size + pad + bin_size / 2
    return [np.arange(lo[i], hi[i], bin_size) for i in range(2)]


def region_areas(counts: np.ndarray, mass: float, bin_size: float, smooth_bins: float = 1.0) -> np.ndarray:
    """The area of highest_density_region() for each of a batch of histograms (b, nx, ny) on
    one grid, at once (the balance-region bootstrap)."""
    from scipy.ndimage import convolve1d

    density = counts.astype(float)
    if smooth_bins > 0:
        k = _gaussian_kernel(smooth_bins)
        density = convolve1d(convolve1d(density, k, axis=1, mode="constant"), k, axis=2, mode="constant")
    flat = density.reshape(len(density), -1)
    flat = flat / flat.sum(axis=1, keepdims=True)
    ordered = -np.sort(-flat, axis=1)
    cum = np.cumsum(ordered, axis=1)
    n_cells = np.minimum((cum < mass).sum(axis=1), flat.shape[1] - 1) + 1
    level = ordered[np.arange(len(flat)), n_cells - 1]
    return (flat >= level[:, None]).sum(axis=1) * bin_size ** 2


def highest_density_region(points: np.ndarray, mass: float = 0.5, bin_size: float = 0.002,
                           smooth_bins: float = 1.0) -> dict:
    """The smallest set of grid cells that holds `mass` of the density, cells taken densest
    first. The density is the histogram smoothed by a Gaussian of `smooth_bins` cells, so
    that the region's edge follows the distribution rather than the noise of single cells.

    Returns the histogram (counts, edges), the smoothed density, the region's cell mask,
    the density level at its edge, the share of points inside, and its area, centroid and
    extent along both axes (in the units of points)."""
    pts = np.asarray(points, float).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError("no points for a balance region")
    edges = grid_edges(pts, bin_size, smooth_bins)
    counts, _, _ = np.histogram2d(pts[:, 0], pts[:, 1], bins=edges)
    density = _smooth(counts, smooth_bins)
    density /= density.sum()
    order = np.argsort(density, axis=None)[::-1]
    cum = np.cumsum(density.ravel()[order])
    n_cells = int(min(np.searchsorted(cum, mass), len(cum) - 1) + 1)
    level = density.ravel()[order][n_cells - 1]
    mask = density >= level
    centres = [0.5 * (e[:-1] + e[1:]) for e in edges]
    ii, jj = np.nonzero(mask)
    w = density[mask]
    return {
        "counts": counts, "density": density, "edges": edges, "mask": mask, "level": float(level),
        "share": float(counts[mask].sum() / counts.sum()),
        "area": float(mask.sum() * bin_size ** 2),
        "centroid": np.array([np.sum(centres[0][ii] * w), np.sum(centres[1][jj] * w)]) / w.sum(),
        "extent": np.array([np.ptp(centres[0][ii]) + bin_size, np.ptp(centres[1][jj]) + bin_size]),
    }


def share_of_sum(values: dict[str, float]) -> dict[str, float]:
    total = sum(values.values())
    return {k: (v / total if total > 0 else np.nan) for k, v in values.items()}


def start_centroids(df) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """trial_id -> (initial support polygon, its centroid) from a start_points column."""
    out = {}
    for tid, pts in df.select("trial_id", "start_points").drop_nulls().unique("trial_id").iter_rows():
        hull = start_polygon(pts)
        out[tid] = (hull, support.centroid(hull))
    return out


def com_paths(df, forward) -> tuple[list[dict], "object"]:
    """CoM paths in mm from the initial support centroid (rows of com_paths.sql)."""
    import polars as pl

    starts = start_centroids(df)
    paths, parts = [], []
    for (tid,), g in df.group_by("trial_id", maintain_order=True):
        hull, c = starts[tid]
        com = to_body_frame(g.select("com_x", "com_y").to_numpy(), c, forward) * 1e3
        row = g.row(0, named=True)
        label = f"{row['condition']} seed {row['seed']}: {row['outcome']}"
        if row["outcome"] == "fell" and row["fall_onset_time"] is not None:
            label += f" (onset {row['fall_onset_time']:.2f} s)"
        paths.append({"label": label, "time": g["time"].to_numpy(), "com": com,
                      "polygon": to_body_frame(hull, c, forward) * 1e3})
        parts.append(pl.DataFrame({"trial_id": tid, "condition": row["condition"], "outcome": row["outcome"],
                                   "time": g["time"], "com_ap_mm": com[:, 0], "com_ml_mm": com[:, 1]}))
    data = pl.concat(parts) if parts else pl.DataFrame(schema={"trial_id": pl.String})
    return paths, data


def standing_com(con, com_sql, start_sql, settle: float, conditions: list[str], forward):
    """The CoM of the standing trials' frames from `settle` on, in mm in each trial's body frame
    (AP, ML from its initial support centroid), computed in DuckDB so that no per-frame
    strings leave it. Returns (trials, k, body): one row per trial (k, trial_id, condition,
    ordered by condition and trial), each frame's trial k and its CoM (frames, 2), frames
    grouped by trial in time order."""
    import polars as pl


    starts_df = database.run_sql_file(con, start_sql, {"conditions": list(conditions)})
    starts = start_centroids(starts_df)
    trials = starts_df.select("condition", "trial_id").unique("trial_id", maintain_order=True)
    trials = trials.filter(pl.col("trial_id").is_in(list(starts)))  # a trial without start points has no frame
    origin = np.array([starts[t][1] for t in trials["trial_id"]], float).reshape(-1, 2)
    trials = trials.with_columns(k=pl.int_range(pl.len(), dtype=pl.Int32), ox=origin[:, 0], oy=origin[:, 1])
    con.register("start_origins", trials.select("k", "trial_id", "ox", "oy").to_arrow())
    ap, ml = body_axes(forward)
    axes = {"ax": float(ap[0]), "ay": float(ap[1]), "lx": float(ml[0]), "ly": float(ml[1])}
    try:
        rows = con.sql(Path(com_sql).read_text(), params={"settle": settle, **axes}).fetchnumpy()
    finally:
        con.unregister("start_origins")
    k = np.asarray(rows["k"], np.int64)
    body = np.stack([np.asarray(rows["ap_mm"], float), np.asarray(rows["ml_mm"], float)], axis=-1)
    return trials.select("k", "trial_id", "condition"), k, body


def trial_runs(trial_of_row) -> list[slice]:
    """The rows of each trial, for rows grouped by trial (as the SQL files order them)."""
    run = np.asarray(trial_of_row)
    if not len(run):
        return []
    edges = np.r_[0, np.flatnonzero(run[1:] != run[:-1]) + 1, len(run)]
    return [slice(a, b) for a, b in zip(edges[:-1], edges[1:])]


def balance_regions(trials, k, body, mass: float, bin_size: float) -> tuple[dict, list[dict]]:
    """Per condition, the highest-density CoM region (mm, AP/ML from each trial's initial
    support centroid) over all frames of standing trials (standing_com's trials, k, body)."""
    regions, rows = {}, []
    condition_of = np.array(trials["condition"].to_list(), dtype=object)
    for cond in dict.fromkeys(condition_of[np.unique(k)].tolist()):
        in_cond = condition_of[k] == cond
        pts = body[in_cond]
        r = highest_density_region(pts, mass, bin_size * 1e3)
        regions[cond] = r
        rows.append({"condition": cond, "trials": int(len(np.unique(k[in_cond]))), "frames": len(pts), "mass": mass,
                     "share_held": r["share"], "area_mm2": r["area"],
                     "centroid_ap_mm": r["centroid"][0], "centroid_ml_mm": r["centroid"][1],
                     "extent_ap_mm": r["extent"][0], "extent_ml_mm": r["extent"][1],
                     "density_level": r["level"], "bin_mm": bin_size * 1e3})
    return regions, rows


def contact_sites(df, forward) -> tuple[dict, list[dict]]:
    """Counts of body parts at the contact event per cause of the fall (quiet standing or
    pushed), and each fall's contact position (mm) and impact (rows of contact_sites.sql)."""
    starts = start_centroids(df)
    counts: dict[str, dict[str, int]] = {}
    positions = []
    for row in df.iter_rows(named=True):
        cause, part = row["perturbation"], row["contact_body_part"]
        site = row.get("contact_site") or CLINICAL_REGION.get(part)  # a record made before sites: by region
        counts.setdefault(cause, {})
        counts[cause][part] = counts[cause].get(part, 0) + 1
        ap, ml = to_body_frame(np.array([row["contact_x"], row["contact_y"]]), starts[row["trial_id"]][1], forward) * 1e3
        positions.append({"condition": row["condition"], "perturbation": cause, "trial_id": row["trial_id"],
                          "body": row["contact_body"], "part": part, "clinical_region": site,
                          "site_fraction": row.get("contact_site_fraction"),
                          "ap": float(ap), "ml": float(ml), "fall_duration": row["fall_duration"],
                          "contact_force": row["contact_force"], "contact_force_bw": row["contact_force_bw"],
                          "impact_velocity_z": row["impact_velocity_z"], "fall_direction": row["fall_direction"]})
    return counts, positions


def emg_summary(rows, groups: dict[str, list[str]]) -> list[dict]:
    """Per condition and muscle group: RMS activation over standing frames (as % of full
    activation, comparable to %MVC), averaged over the group's muscles (both sides) and over
    trials, and its share of the sum. rows: the muscle_means view's, period standing."""
    out = []
    for (cond,), g in rows.group_by("condition", maintain_order=True):
        per_trial = muscle_means.group_means(g, groups, "rms_activation")
        trials = len({r["trial_id"] for r in per_trial})
        rms_by = {name: 100 * float(np.mean([r["mean"] for r in per_trial if r["name"] == name])) for name in groups}
        shares = share_of_sum(rms_by)
        out += [{"condition": cond, "muscle": m, "trials": trials, "rms_activation_pct": v,
                 "share_pct": 100 * shares[m]} for m, v in rms_by.items()]
    return out


def wilson(successes: int, n: int, z: float = 1.959964) -> dict:
    """Success rate with its Wilson score interval (95 % by default)."""
    if n == 0:
        return {"rate": float("nan"), "ci_low": float("nan"), "ci_high": float("nan")}
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return {"rate": p, "ci_low": max(0.0, centre - half), "ci_high": min(1.0, centre + half)}


def exact_mcnemar(only_a: int, only_b: int) -> float:
    """Exact McNemar p-value of paired outcomes from the two discordant counts (1 when none is)."""
    return stats.binomtest(only_a, only_a + only_b, 0.5).pvalue if only_a + only_b else 1.0


def paired_outcomes(pairs: list[dict], level: float = 0.95) -> dict:
    """Paired push test (rows: outcome_without, outcome_with, standing_without, standing_with
    per seed): the four outcome counts, the exact McNemar p-value on the discordant pairs and
    the mean paired difference in standing time (with − without) with its t interval."""
    stood = np.array([[r["outcome_without"] in STOOD, r["outcome_with"] in STOOD] for r in pairs], bool)
    stood = stood.reshape(-1, 2)
    only_with = int((~stood[:, 0] & stood[:, 1]).sum())
    only_without = int((stood[:, 0] & ~stood[:, 1]).sum())
    p = exact_mcnemar(only_with, only_without)
    diff = np.array([r["standing_with"] - r["standing_without"] for r in pairs], float)
    n = len(diff)
    mean = float(diff.mean()) if n else float("nan")
    if n > 1:
        half = stats.t.ppf(0.5 + level / 2, n - 1) * diff.std(ddof=1) / np.sqrt(n)
    else:
        half = float("nan")
    return {"pairs": n, "both_stood": int(stood.all(axis=1).sum()), "only_with": only_with,
            "only_without": only_without, "neither": int((~stood).all(axis=1).sum()),
            "mcnemar_p": float(p), "standing_gain_mean": mean,
            "standing_gain_low": mean - half, "standing_gain_high": mean + half}


def region_grid(regions: dict) -> list[dict]:
    """The balance regions' occupied cells, one row each: AP and ML centre (mm), frames,
    density and whether the cell is inside the region."""
    return [
        {"condition": c, "ap_mm": ap, "ml_mm": ml, "frames": int(r["counts"][a, b]),
         "density": float(r["density"][a, b]), "in_region": bool(r["mask"][a, b])}
        for c, r in regions.items()
        for a, ap in enumerate(0.5 * (r["edges"][0][:-1] + r["edges"][0][1:]))
        for b, ml in enumerate(0.5 * (r["edges"][1][:-1] + r["edges"][1][1:]))
        if r["density"][a, b] > 1e-9
    ]


def success_rates(outcomes: list[dict], first: str) -> list[dict]:
    """Per condition (`first` first): trials, stood, and the Wilson interval of the rate."""
    return [{"condition": r["condition"], "trials": r["trials"], "stood": r["stood"], **wilson(r["stood"], r["trials"])}
            for r in sorted(outcomes, key=lambda r: r["condition"] != first)]
