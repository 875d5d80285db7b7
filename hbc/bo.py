"""Bayesian optimisation with BoTorch: a Gaussian-process surrogate with observation noise
and log Expected Improvement, a few quasi-random initial points, then sequential steps.
Points of the caller's own (a reference to beat) can be evaluated first.

The history is a Parquet table written after every evaluation (atomically), so a run that
stops resumes where it left off; the same seed gives the same points.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Callable

import numpy as np
import pyarrow as pa

from . import records
from .errors import ConfigError


def _columns(names: list[str]) -> list[str]:
    return ["iteration", "phase", *names, "objective", "best_so_far", "wall_time"]


def read_history(path: str | Path, names: list[str]) -> list[dict]:
    if not Path(path).exists():
        return []
    table = records.read_table(path)
    missing = [c for c in _columns(names) if c not in table.column_names]
    if missing:
        raise ConfigError(f"history {path} does not match the parameters: no column {missing[0]}")
    return table.select(_columns(names)).to_pylist()


def _write_history(path, rows: list[dict], names: list[str]) -> None:
    schema = pa.schema([("iteration", pa.int64()), ("phase", pa.string()),
                        *[(n, pa.float64()) for n in names],
                        ("objective", pa.float64()), ("best_so_far", pa.float64()), ("wall_time", pa.float64())])
    records.write_parquet(path, pa.Table.from_pylist(rows, schema=schema))


def _initial_points(d: int, n: int, seed: int) -> np.ndarray:
    from torch.quasirandom import SobolEngine

    return SobolEngine(d, scramble=True, seed=seed).draw(n).double().numpy()


def _next_point(x_unit: np.ndarray, y: np.ndarray, seed: int) -> np.ndarray:
    import torch
    from botorch.acquisition import LogExpectedImprovement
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
    acq = LogExpectedImprovement(gp, best_f=Y.max())
    bounds = torch.stack([torch.zeros(X.shape[1]), torch.ones(X.shape[1])]).double()
    cand, _ = optimize_acqf(acq, bounds=bounds, q=1, num_restarts=8, raw_samples=256)
    return cand.detach().numpy()[0]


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


def optimise(objective: Callable[[dict], float], bounds: dict[str, tuple[float, float]], iterations: int,
             initial: int, history: str | Path, seed: int = 0, log=None, given: list[dict] = ()) -> list[dict]:
    """Maximise objective(params) over the box `bounds` in `iterations` evaluations: first
    the `given` points (phase "given"), then `initial` quasi-random ones, then log-EI steps.
    Returns the history rows."""
    names = list(bounds)
    lo = np.array([bounds[n][0] for n in names], float)
    hi = np.array([bounds[n][1] for n in names], float)
    if np.any(hi <= lo):
        raise ConfigError("bad optimisation bounds: every upper bound must exceed its lower bound")
    if not 1 <= initial <= iterations - len(given):
        raise ConfigError(f"bad value initial={initial}: must be in [1, iterations={iterations}"
                          + (f" - {len(given)} reference point(s)]" if given else "]"))
    rows = read_history(history, names)[:iterations]
    start_points = np.vstack([_given_points(list(given), names, lo, hi), _initial_points(len(names), initial, seed)])
    while len(rows) < iterations:
        n = len(rows)
        start = time.perf_counter()
        if n < len(start_points):
            u, phase = start_points[n], "given" if n < len(given) else "initial"
        else:
            x_done = (np.array([[r[k] for k in names] for r in rows]) - lo) / (hi - lo)
            u, phase = _next_point(x_done, np.array([r["objective"] for r in rows]), seed + n), "ei"
        x = lo + np.clip(u, 0, 1) * (hi - lo)
        params = dict(zip(names, map(float, x)))
        y = float(objective(params))
        best = max([r["objective"] for r in rows] + [y])
        rows.append({"iteration": n, "phase": phase, **params, "objective": y, "best_so_far": best,
                     "wall_time": time.perf_counter() - start})
        _write_history(history, rows, names)
        if log is not None:
            log.write(f"BO {n + 1}/{iterations} ({phase}): objective {y:.4g}, best {best:.4g} "
                      + " ".join(f"{k}={v:.4g}" for k, v in params.items()) + "\n")
            log.flush()
    return rows


def best(rows: list[dict], names: list[str]) -> dict[str, float]:
    top = max(rows, key=lambda r: r["objective"])
    return {n: top[n] for n in names}
