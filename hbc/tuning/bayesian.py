"""Bayesian optimisation with BoTorch: a Gaussian-process surrogate with observation noise
and log Expected Improvement, a few quasi-random initial points, then steps of one point
(log-EI) or of a batch of q points evaluated together (qLogNoisyExpectedImprovement, for q
trials' worth of cores at once). Points of the caller's own (a reference to beat) can be
evaluated first.

The history is a Parquet table written after every evaluation (atomically), so a run that
stops resumes where it left off; the same seed gives the same points.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Callable

import numpy as np
import pyarrow as pa

from hbc.core.errors import ConfigError
from hbc.records import tables


def _columns(names: list[str]) -> list[str]:
    return ["iteration", "phase", *names, "objective", "best_so_far", "wall_time"]


def read_history(path: str | Path, names: list[str]) -> list[dict]:
    if not Path(path).exists():
        return []
    table = tables.read_table(path)
    missing = [c for c in _columns(names) if c not in table.column_names]
    if missing:
        raise ConfigError(f"history {path} does not match the parameters: no column {missing[0]}")
    return table.select(_columns(names)).to_pylist()


def _write_history(path, rows: list[dict], names: list[str]) -> None:
    schema = pa.schema([("iteration", pa.int64()), ("phase", pa.string()),
                        *[(n, pa.float64()) for n in names],
                        ("objective", pa.float64()), ("best_so_far", pa.float64()), ("wall_time", pa.float64())])
    tables.write_parquet(path, pa.Table.from_pylist(rows, schema=schema))


def _initial_points(d: int, n: int, seed: int) -> np.ndarray:
    from torch.quasirandom import SobolEngine

    return SobolEngine(d, scramble=True, seed=seed).draw(n).double().numpy()


def _next_points(x_unit: np.ndarray, y: np.ndarray, seed: int, q: int = 1) -> np.ndarray:
    """(q, d) points to evaluate next: log-EI for one, qLogNEI for a batch."""
    import torch
    from botorch.acquisition import LogExpectedImprovement, qLogNoisyExpectedImprovement
    from botorch.fit import fit_gpytorch_mll
    from botorch.models import SingleTaskGP
    from botorch.models.transforms.outcome import Standardize
    from botorch.optim import optimize_acqf
    from gpytorch.mlls import ExactMarginalLogLikelihood

    torch.manual_seed(seed)
    X = torch.tensor(x_unit, dtype=torch.double)
    Y = torch.tensor(y, dtype=torch.double).reshape(-1, 1)
    # the likelihood learns the observation noise (trials are noisy draws of the objective)
    gp = SingleTaskGP(X, Y, outcome_transform=Standardize(m=1))
    fit_gpytorch_mll(ExactMarginalLogLikelihood(gp.likelihood, gp))
    if q == 1:
        acq = LogExpectedImprovement(gp, best_f=Y.max())
    else:  # the batch's points jointly, against the noisy incumbent
        acq = qLogNoisyExpectedImprovement(gp, X_baseline=X)
    bounds = torch.stack([torch.zeros(X.shape[1]), torch.ones(X.shape[1])]).double()
    cand, _ = optimize_acqf(acq, bounds=bounds, q=q, num_restarts=8, raw_samples=256)
    return cand.detach().numpy().reshape(q, -1)


def _given_points(given: list[dict], names: list[str], lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The caller's points (dicts of every parameter, inside the box) in unit coordinates."""
    out = []
    for point in given:
        if set(point) != set(names):
            raise ConfigError(f"bad reference point {point}: it must give exactly {', '.join(names)}")
        x = np.array([float(point[n]) for n in names])
        if np.any(x < lo) | np.any(x > hi):
            raise ConfigError(f"bad reference point {point}: outside the optimisation bounds")
        out.append((x - lo) / (hi - lo))
    return np.array(out).reshape(len(out), len(names))


def optimise(objective: Callable[[list[dict]], list[float]], bounds: dict[str, tuple[float, float]],
             iterations: int, initial: int, history: str | Path, seed: int = 0, log=None, given: list[dict] = (),
             batch: int = 1) -> list[dict]:
    """Maximise the objective over the box `bounds` in `iterations` evaluations: first the
    `given` points (phase "given"), then `initial` quasi-random ones, then acquisition steps
    (phase "ei"). objective: a list of points (dicts) -> their values, evaluated together;
    up to `batch` points at a time. Returns the history rows (a batch's rows share its wall
    time)."""
    names = list(bounds)
    lo = np.array([bounds[n][0] for n in names], float)
    hi = np.array([bounds[n][1] for n in names], float)
    if np.any(hi <= lo):
        raise ConfigError("bad optimisation bounds: every upper bound must exceed its lower bound")
    if not 1 <= initial <= iterations - len(given):
        raise ConfigError(f"bad value initial={initial}: must be in [1, iterations={iterations}"
                          + (f" - {len(given)} reference point(s)]" if given else "]"))
    if batch < 1:
        raise ConfigError(f"bad value batch={batch}: must be >= 1")
    rows = read_history(history, names)[:iterations]
    start_points = np.vstack([_given_points(list(given), names, lo, hi), _initial_points(len(names), initial, seed)])
    while len(rows) < iterations:
        n = len(rows)
        q = min(batch, iterations - n)
        start = time.perf_counter()
        if n < len(start_points):
            q = min(q, len(start_points) - n)
            us = start_points[n:n + q]
            phases = ["given" if k < len(given) else "initial" for k in range(n, n + q)]
        else:
            x_done = (np.array([[r[k] for k in names] for r in rows]) - lo) / (hi - lo)
            us, phases = _next_points(x_done, np.array([r["objective"] for r in rows]), seed + n, q), ["ei"] * q
        points = [dict(zip(names, map(float, lo + np.clip(u, 0, 1) * (hi - lo)))) for u in us]
        ys = [float(y) for y in objective(points)]
        wall = time.perf_counter() - start
        for params, y, phase in zip(points, ys, phases):
            best = max([r["objective"] for r in rows] + [y])
            rows.append({"iteration": len(rows), "phase": phase, **params, "objective": y, "best_so_far": best,
                         "wall_time": wall})
            if log is not None:
                log.write(f"BO {len(rows)}/{iterations} ({phase}): objective {y:.4g}, best {best:.4g} "
                          + " ".join(f"{k}={v:.4g}" for k, v in params.items()) + "\n")
                log.flush()
        _write_history(history, rows, names)
    return rows


def best(rows: list[dict], names: list[str]) -> dict[str, float]:
    top = max(rows, key=lambda r: r["objective"])
    return {n: top[n] for n in names}
